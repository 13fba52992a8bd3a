"""Time is bounded by T_MAX everywhere the service takes one (tiles, queries, the clock, the stream):
beyond it a 422 names the bound; at it the engine still agrees with the float64 reference; the clock
running into it holds there and the live loop keeps ticking."""

import json
import math

import httpx
import numpy as np
import pytest

from whitecap.config import load_config
from whitecap.limits import T_MAX
from whitecap.ocean import Ocean
from whitecap.sea.dispersion import omega

from helpers import wait_until
from service_attacks import frames_within, next_frame, serving, subscribed

pytestmark = pytest.mark.stress
BEYOND = (1e308, -1e308, 1e19, 4e16, T_MAX * (1 + 1e-12), -T_MAX * (1 + 1e-12))


def strict_json(text: str) -> object:
    def refuse(constant: str) -> None:
        raise AssertionError(f"{constant} is not JSON")

    return json.loads(text, parse_constant=refuse)


def test_t_max_keeps_the_fastest_allowed_wave_below_the_exact_phase_reduction():
    corner = math.sqrt(2.0) * math.pi * 4096 / 0.01  # the largest N on the smallest patch
    turns = float(omega(np.array(corner), None, capillary=True)) * T_MAX / (2.0 * math.pi)
    assert turns < 2.0**52 / 1.25, turns / 2.0**52


@pytest.mark.parametrize("patch, capillary", [(1000.0, False), (0.01, True)])
def test_at_the_bound_the_engine_matches_the_float64_reference(device, patch, capillary):
    base = load_config(None).sea
    sea = base.model_copy(update={"capillary": capillary})
    with Ocean(sea, size=64, patch=patch, backend="opencl", device=device) as engine, \
            Ocean(sea, size=64, patch=patch, backend="reference") as reference:
        for t in (T_MAX, -T_MAX):
            got = engine.frame(t, "height").height
            want = reference.frame(t, "height").height
            assert np.isfinite(got).all()
            assert np.abs(got - want).max() <= 2e-6 * np.abs(want).max(), (t, np.abs(got - want).max())


def test_times_beyond_the_bound_are_422_naming_it_and_the_bound_itself_is_served(tmp_path, device):
    with serving(tmp_path, device, "--size", "32") as service, httpx.Client(base_url=service.url) as http:
        for t in BEYOND:
            for channel in ("height", "foam"):
                answer = http.get(f"/v1/tiles/{channel}", params={"t": repr(t)})
                assert answer.status_code == 422 and answer.json()["field"] == "query.t", answer.text
                assert "1000000000" in answer.json()["error"]
            answer = http.post("/v1/query", json={"t": t, "points": [[0.0, 0.0]]})
            assert answer.status_code == 422 and answer.json()["field"] == "body.t", answer.text
            answer = http.put("/v1/clock", json={"t": t})
            assert answer.status_code == 422 and answer.json()["field"] == "body.t", answer.text
        for t in (T_MAX, -T_MAX):
            tile = http.get("/v1/tiles/height", params={"t": repr(t)})
            assert tile.status_code == 200 and np.isfinite(np.frombuffer(tile.content, "<f4")).all()
            foam = http.get("/v1/tiles/foam", params={"t": repr(t)})
            assert foam.status_code == 200 and np.isfinite(np.frombuffer(foam.content, "<f4")).all()
            body = strict_json(http.post("/v1/query", json={"t": t, "points": [[1.0, 2.0]]}).text)
            assert all(math.isfinite(h) for h in body["height"])  # type: ignore[index]
        assert abs(http.get("/v1/clock").json()["t"]) < 1e3  # nothing above moved the clock
        assert "Traceback" not in service.log_text()


def test_the_clock_running_into_the_bound_holds_there_and_the_loop_keeps_ticking(tmp_path, device):
    with serving(tmp_path, device, "--size", "32") as service, httpx.Client(base_url=service.url) as http:
        with subscribed(service, channels=["height", "foam"], rate=20) as ws:
            next_frame(ws)
            assert http.put("/v1/clock", json={"t": T_MAX - 0.5, "rate": 4}).status_code == 200
            wait_until(lambda: http.get("/v1/clock").json()["t"] == T_MAX, 10, "the clock at the bound")
            arrivals = frames_within(ws, 1.5)
        health = http.get("/v1/health").json()
        tile = http.get("/v1/tiles/foam")
        body = strict_json(http.post("/v1/query", json={"points": [[0.0, 0.0]]}).text)
    assert len(arrivals) >= 3 and health["status"] == "ok" and health["loop"]["errors"] == 0, health
    assert tile.status_code == 200 and tile.headers["X-Whitecap-T"] == repr(T_MAX)
    assert np.isfinite(np.frombuffer(tile.content, "<f4")).all() and body["t"] == T_MAX  # type: ignore[index]
