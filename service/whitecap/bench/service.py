"""A real `whitecap serve` on a free 127.0.0.1 port for the bench's throughput and load runs, and the
WebSocket subscribers (whitecap_client's) that measure it (loopback only, bounded in time)."""

import asyncio
import json
import math
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import httpx

from whitecap.config import OceanConfig
from whitecap.server.process import READY_SECONDS, ServiceProcess


def toml_text(tables: dict[str, dict[str, Any]]) -> str:
    """OceanConfig.as_dict() as TOML (scalars, arrays and one level of sub-tables; None is left out)."""
    lines: list[str] = []

    def table(name: str, values: dict[str, Any]) -> None:
        lines.append(f"[{name}]")
        nested = {k: v for k, v in values.items() if isinstance(v, dict)}
        lines.extend(f"{k} = {json.dumps(v)}" for k, v in values.items() if v is not None and k not in nested)
        for key, sub in nested.items():
            table(f"{name}.{key}", sub)

    for name, values in tables.items():
        table(name, values)
    return "\n".join(lines) + "\n"


@contextmanager
def running_service(config: OceanConfig, folder: Path, device: str | None, *args: str) -> Iterator[ServiceProcess]:
    """`whitecap serve` with this configuration on a free loopback port, stopped on exit."""
    folder.mkdir(parents=True, exist_ok=True)
    config_path = folder / "ocean.toml"
    config_path.write_text(toml_text(config.as_dict()))
    service = ServiceProcess.launch(folder, "--config", str(config_path), *(("--device", device) if device else ()),
                                    *args)
    try:
        yield service
    finally:
        service.stop()


@dataclass
class Reception:
    """What one subscriber received inside the measuring window."""

    frames: int = 0
    latencies: list[float] = field(default_factory=list)  # s: receipt - the frame's time on the shared clock
    errors: list[str] = field(default_factory=list)


class Window:
    """The measuring window every client shares: it opens `warmup` seconds after the last subscriber
    got its first frame (or gave up), lasts `seconds`, and closes when the bench says so."""

    def __init__(self, subscribers: int, warmup: float, seconds: float) -> None:
        self.waiting, self.warmup, self.seconds = subscribers, warmup, seconds
        self.start = self.end = math.inf
        self.all_arrived = asyncio.Event()
        self.closed = asyncio.Event()

    def arrived(self) -> None:
        self.waiting -= 1
        if self.waiting == 0:
            self.start = time.monotonic() + self.warmup
            self.end = self.start + self.seconds
            self.all_arrived.set()

    def counts(self, now: float) -> bool:
        return self.start <= now < self.end


async def clock_offset(client: httpx.AsyncClient) -> float:
    """sim time - local monotonic time, from GET /v1/clock (error about half a loopback round trip)."""
    before = time.monotonic()
    state = (await client.get("/v1/clock")).json()
    after = time.monotonic()
    if state["paused"] or state["rate"] != 1.0:
        raise RuntimeError("frame latency needs the service clock running at rate 1")
    return state["t"] - 0.5 * (before + after)


async def subscribe(url: str, subscription: dict, offset: float, window: Window, reception: Reception,
                    first_frame_timeout: float = READY_SECONDS) -> None:
    """One WebSocket subscriber, reading every message until the window closes; counts the frames that
    arrive inside it, with their latency."""
    from whitecap_client import AsyncStream  # websockets, only where a stream is measured

    first = True
    give_up = time.monotonic() + first_frame_timeout
    try:
        async with AsyncStream(url, timeout=30.0, **subscription) as stream:
            while not window.closed.is_set():
                if first and time.monotonic() > give_up:
                    raise TimeoutError(f"no frame within {first_frame_timeout:.0f} s")
                try:
                    message = await stream.recv_message(timeout=0.25)
                except TimeoutError:
                    continue
                now = time.monotonic()
                if isinstance(message, dict):  # an event; an error event raised
                    continue
                if first:
                    first = False
                    window.arrived()
                elif window.counts(now):
                    reception.frames += 1
                    reception.latencies.append(now + offset - stream.wire.header(message).t)
    except Exception as error:  # a refused or dropped connection is a result, not a crash of the bench
        reception.errors.append(f"{type(error).__name__}: {error}")
        if first:
            window.arrived()
