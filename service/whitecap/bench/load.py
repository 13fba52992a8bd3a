"""whitecap bench --load: a bounded loopback load on a real `whitecap serve`: WebSocket subscribers for a
fixed time, concurrent tile fetches, and a health probe (whitecap.bench.probe) in its own process that must
stay under a limit."""

import asyncio
import itertools
import json
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

import httpx
import numpy as np

from whitecap.bench.references import config_at
from whitecap.bench.service import Reception, Window, clock_offset, running_service, subscribe
from whitecap.bench.table import Table, ms
from whitecap.config import OceanConfig
from whitecap.server.process import ServiceProcess
from whitecap.settings import OUTPUTS


@dataclass(frozen=True)
class LoadSettings:
    subscribers: int = 64
    seconds: float = 60.0
    warmup: float = 2.0  # after every subscriber has its first frame
    tile_clients: int = 4  # concurrent tile fetch loops, cycling through the outputs
    size: int = 256
    rate: float = 30.0  # Hz each subscriber asks for
    channels: tuple[str, ...] = ("height", "normal")
    lod: int = 1
    dtype: str = "f16"
    health_period: float = 0.05  # s between health probes
    health_limit_ms: float = 100.0

    def subscription(self) -> dict:
        return {"channels": list(self.channels), "rate": self.rate, "lod": self.lod, "dtype": self.dtype}

    def service_args(self) -> tuple[str, ...]:
        return ("--max-subscribers", str(max(self.subscribers, 16)), "--max-rate", str(max(self.rate, 60.0)))


def percentile(values: list[float], q: float) -> float:
    return float(np.percentile(values, q)) if values else float("nan")


class HealthProbe:
    """whitecap.bench.probe in a child process for the duration of a with block."""

    def __init__(self, url: str, period: float) -> None:
        self._command = [sys.executable, "-m", "whitecap.bench.probe", url, str(period)]
        self._process: subprocess.Popen | None = None
        self.latencies: list[float] = []
        self.failures: list[str] = []

    def __enter__(self) -> "HealthProbe":
        self._process = subprocess.Popen(self._command, stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
        return self

    def __exit__(self, *exc: object) -> None:
        assert self._process is not None
        try:
            out, _ = self._process.communicate(timeout=30)  # closing stdin stops the probe
            found = json.loads(out)
            self.latencies, self.failures = found["latencies"], found["failures"]
        except (subprocess.TimeoutExpired, json.JSONDecodeError) as error:
            self._process.kill()
            self._process.wait()
            self.failures.append(f"the health probe sent no results ({type(error).__name__})")


@dataclass
class TileStats:
    latencies: list[float] = field(default_factory=list)
    statuses: dict[int, int] = field(default_factory=dict)
    failures: list[str] = field(default_factory=list)


async def fetch_tiles(client: httpx.AsyncClient, window: Window, stats: TileStats, start: int) -> None:
    for channel in itertools.islice(itertools.cycle(OUTPUTS), start, None):
        if window.closed.is_set():
            return
        began = time.monotonic()
        try:
            response = await client.get(f"/v1/tiles/{channel}", params={"format": "raw"})
            stats.statuses[response.status_code] = stats.statuses.get(response.status_code, 0) + 1
        except httpx.HTTPError as error:
            stats.failures.append(f"{type(error).__name__}: {error}")
            continue
        if window.counts(began):
            stats.latencies.append(time.monotonic() - began)


@dataclass(frozen=True)
class LoadReport:
    settings: LoadSettings
    frames: tuple[int, ...]  # per subscriber, inside the window
    frame_latency_ms: tuple[float, float]  # p50, p99: receipt - the frame's time on the shared clock
    dropped: int  # frames the service replaced in a subscriber's mailbox before it could send them
    loop_errors: int  # failed ticks of the service's live loop
    tiles: int
    tile_latency_ms: tuple[float, float]
    tile_statuses: dict[int, int]
    health_ms: tuple[float, float, float]  # p50, p99, max
    problems: tuple[str, ...]  # subscriber, tile and health failures

    @property
    def fps(self) -> tuple[float, float]:
        """(slowest, mean) frames per second per subscriber."""
        rates = [n / self.settings.seconds for n in self.frames] or [0.0]
        return min(rates), statistics.fmean(rates)

    def verdicts(self) -> list[str]:
        """What failed: empty when the service stayed responsive and correct throughout."""
        s, failed = self.settings, list(self.problems)
        if self.health_ms[2] >= s.health_limit_ms:
            failed.append(f"health took up to {self.health_ms[2]:.0f} ms (limit {s.health_limit_ms:.0f} ms)")
        if any(status >= 500 for status in self.tile_statuses):
            failed.append(f"tile responses >= 500: {self.tile_statuses}")
        if self.loop_errors:
            failed.append(f"{self.loop_errors} live-loop ticks failed")
        if not self.frames or min(self.frames) == 0:
            failed.append("a subscriber received no frame in the window")
        return failed

    def table(self) -> Table:
        s = self.settings
        slowest, mean = self.fps
        rows = (
            ("subscribers", f"{s.subscribers} × {'+'.join(s.channels)} {s.dtype} lod {s.lod} at {s.rate:g} Hz, "
                            f"N={s.size}"),
            ("window", f"{s.seconds:g} s after {s.warmup:g} s of warm-up"),
            ("frames per subscriber", f"{slowest:.1f} fps slowest, {mean:.1f} fps mean"),
            ("frame latency p50 / p99", f"{ms(self.frame_latency_ms[0])} / {ms(self.frame_latency_ms[1])} ms"),
            ("dropped frames (service-side)", str(self.dropped)),
            ("tile fetches", f"{self.tiles} by {s.tile_clients} clients, statuses {self.tile_statuses}"),
            ("tile latency p50 / p99", f"{ms(self.tile_latency_ms[0])} / {ms(self.tile_latency_ms[1])} ms"),
            ("health p50 / p99 / max",
             " / ".join(ms(v) for v in self.health_ms) + f" ms (limit {s.health_limit_ms:g})"),
            ("verdict", "; ".join(self.verdicts()) or "ok"),
        )
        return Table("Service load (loopback)", ("", "measured"), rows)


async def _drive(service: ServiceProcess, settings: LoadSettings,
                 probe: HealthProbe) -> tuple[list[Reception], TileStats, dict]:
    """The load; health is probed from the moment every subscriber has its first frame (a service
    building its first 512² frame is starting, not stalled) until the window closes."""
    async with httpx.AsyncClient(base_url=service.url, timeout=30.0) as client:
        offset = await clock_offset(client)
        window = Window(settings.subscribers, settings.warmup, settings.seconds)
        receptions = [Reception() for _ in range(settings.subscribers)]
        tiles = TileStats()
        tasks = [asyncio.create_task(subscribe(service.ws_url, settings.subscription(), offset, window, r))
                 for r in receptions]
        tasks += [asyncio.create_task(fetch_tiles(client, window, tiles, i)) for i in range(settings.tile_clients)]
        try:
            await window.all_arrived.wait()
            with probe:
                await asyncio.sleep(max(window.end - time.monotonic(), 0.0))
                stats = (await client.get("/v1/stats")).json()  # before anyone disconnects
        finally:
            window.closed.set()
            await asyncio.gather(*tasks)
    return receptions, tiles, stats


def run_load(config: OceanConfig, device: str | None, settings: LoadSettings = LoadSettings()) -> LoadReport:
    service_config = config_at(config, settings.size, config.ocean.cascades)
    with tempfile.TemporaryDirectory(prefix="whitecap-bench-load-") as folder:
        with running_service(service_config, Path(folder), device, *settings.service_args()) as service:
            probe = HealthProbe(service.url, settings.health_period)
            receptions, tiles, stats = asyncio.run(_drive(service, settings, probe))
    latencies = [x for r in receptions for x in r.latencies]
    health = probe.latencies
    problems = [e for r in receptions for e in r.errors] + tiles.failures + probe.failures
    return LoadReport(
        settings, tuple(r.frames for r in receptions),
        (percentile(latencies, 50) * 1e3, percentile(latencies, 99) * 1e3),
        sum(s["dropped"] for s in stats.get("subscribers", [])), int(stats.get("errors", 0)),
        sum(tiles.statuses.values()), (percentile(tiles.latencies, 50) * 1e3, percentile(tiles.latencies, 99) * 1e3),
        dict(tiles.statuses),
        (percentile(health, 50) * 1e3, percentile(health, 99) * 1e3, max(health, default=float("nan")) * 1e3),
        tuple(dict.fromkeys(problems)),  # each problem once, in order
    )
