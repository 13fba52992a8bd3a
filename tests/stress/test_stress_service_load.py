"""The load script at CI size (the full one is `whitecap bench --load`: 64 subscribers for 60 s):
WebSocket subscribers and tile fetches on a real loopback service. The 100 ms health goal is the
benchmark's verdict; here every subscriber, tile and health check must be answered correctly."""

import math

import pytest

from whitecap.bench.load import LoadSettings, run_load
from whitecap.config import load_config

from stress_scale import scaled, stress_scale

pytestmark = pytest.mark.stress

SETTINGS = LoadSettings(subscribers=scaled(8), seconds=5.0 * stress_scale(), warmup=1.0, tile_clients=2, size=64)


def test_service_stays_responsive_under_load():
    report = run_load(load_config(None), None, SETTINGS)
    assert [v for v in report.verdicts() if not v.startswith("health took")] == [], report.table().terminal()
    assert len(report.frames) == SETTINGS.subscribers and min(report.frames) > 0
    assert report.tiles > 0 and set(report.tile_statuses) == {200}
    assert all(math.isfinite(v) for v in (*report.frame_latency_ms, *report.health_ms))
