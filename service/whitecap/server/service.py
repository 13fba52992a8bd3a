"""One running service: the simulation, its shared clock, the live loop and the shared-memory ring."""

import asyncio
import hashlib
import json
import time
from collections.abc import AsyncIterator, Callable
from contextlib import asynccontextmanager
from typing import TypeVar

from whitecap.config import OceanConfig
from whitecap.errors import WhitecapError
from whitecap.ocean import Frame, Ocean
from whitecap.schema import CHANNELS, published, published_wire
from whitecap.sea import SeaState
from whitecap.server.clock import SimClock
from whitecap.server.follower import FollowedClock, Follower
from whitecap.server.loop import LiveLoop
from whitecap.server.options import ServiceOptions
from whitecap.server.ring import RingGeometry, ShmRing
from whitecap.server.simulation import Demand, Simulation
from whitecap.server.wallclock import make_clock

T = TypeVar("T")


class Service:
    def __init__(self, config: OceanConfig, options: ServiceOptions) -> None:
        self.options, self.limits = options, options.limits
        self.sim = Simulation(config, options.backend, options.device)
        self.clock: SimClock = FollowedClock(options.fps) if options.follow else make_clock(options.clock, options.fps)
        self.follower: Follower | None = None
        self.ring: ShmRing | None = None
        self.loop: LiveLoop | None = None
        self.started = time.monotonic()
        self._pending = 0
        self._config_ids: dict[int, str] = {}

    async def open(self) -> None:
        """Opens the engine (on the worker), then the ring, then starts the live loop."""
        await self.sim.open()
        name = self.options.shm_name
        if name is not None:
            geometry = RingGeometry(self.sim.size, self.sim.ocean().patches, self.options.shm_channels,
                                    self.options.shm_slots)
            self.ring = ShmRing(name, geometry)
        self.loop = LiveLoop(self.sim, self.clock, self.limits.max_rate, self.ring,
                             min(self.options.fps, self.limits.max_rate),
                             sea_notice=lambda: {"type": "sea", **self.sea_state()})
        self.loop.start()
        if self.options.follow is not None:
            self.follower = Follower(self, self.options.follow)
            self.follower.start()

    async def close(self) -> None:
        if self.follower is not None:
            await self.follower.stop()
        if self.loop is not None:
            await self.loop.stop()
        if self.ring is not None:
            await self.sim.call(self.ring.close)
            self.ring = None
        await self.sim.close()

    @property
    def config(self) -> OceanConfig:
        return self.sim.config

    def live(self) -> LiveLoop:
        if self.loop is None:
            raise RuntimeError("the service is not open")
        return self.loop

    def config_id(self, version: int | None = None) -> str:
        """A hash of everything that decides a frame's bits: the config and the engine."""
        version = self.sim.sea_version if version is None else version
        if version not in self._config_ids:
            key = {"config": self.sim.configs[version].as_dict(), "engine": self.sim.engine_identity()}
            self._config_ids = {v: i for v, i in self._config_ids.items() if v in self.sim.configs}
            self._config_ids[version] = hashlib.sha256(json.dumps(key, sort_keys=True).encode()).hexdigest()[:16]
        return self._config_ids[version]

    @asynccontextmanager
    async def _admitted(self) -> AsyncIterator[None]:
        if self._pending >= self.limits.max_pending:
            raise WhitecapError(None, f"{self._pending} computations are already waiting (limit "
                                      f"{self.limits.max_pending}, --max-pending); retry shortly", 429)
        self._pending += 1
        try:
            yield
        finally:
            self._pending -= 1

    async def with_frame(self, t: float | None, demand: Demand, use: Callable[[Frame], T]) -> T:
        """use(frame) off the event loop for the frame at an explicit t (deterministic, the archive
        ocean's) or now (the live loop's): at a t on the archive lane, in the same call that finds the
        frame (one thread hop, not two); now on a worker thread once the live loop has it."""
        async with self._admitted():
            if t is None:
                frame = await self.live().frame_now(demand)
                return await asyncio.to_thread(use, frame)
            return await self.sim.call_archive(lambda: use(self.sim.compute_at(t, demand)))

    async def replace_sea(self, sea: SeaState, version: int | None = None,
                          built: tuple[Ocean, Ocean] | None = None) -> None:
        """Subscribers hear of the sea twice: `sea_building` as its oceans start to build (so that
        followers build theirs meanwhile), then `sea` once it is in place."""
        self.live().broadcast({"type": "sea_building", "sea": sea.model_dump(mode="json")})
        await self.sim.replace_sea(sea, version, built)
        self.live().announce_sea()

    def announce_clock(self) -> None:
        """Every subscriber (a follower among them) learns of a clock change as a `clock` event."""
        self.live().broadcast({"type": "clock", **self.clock_state()})

    def sea_state(self) -> dict:
        return {"version": self.sim.sea_version, "config_id": self.config_id(),
                "sea": self.config.sea.model_dump(mode="json"), "report": self.sim.ocean().report().as_dict()}

    def clock_state(self) -> dict:
        state = self.clock.state()
        latest = self.live().latest
        return {"t": state.t, "paused": state.paused, "rate": state.rate, "version": state.version,
                "frame": None if latest is None else latest.index, "frame_t": None if latest is None else latest.t,
                **self.clock.describe(), **self._following()}

    def _following(self) -> dict:
        return {} if self.follower is None else {"follow": self.follower.report()}

    def device_label(self) -> str:
        return self.sim.ocean().backend.identity()

    def devices(self) -> list[str]:
        """The devices the service's backend could use (OpenCL's are listed only with that backend)."""
        if self.options.backend != "opencl":
            return [self.device_label()]
        from whitecap.runtime import device_line, list_devices

        return [device_line(d, probe=False) for d in list_devices()]  # on the event loop: no build here

    def info(self) -> dict:
        ocean = self.sim.ocean()
        backend = ocean.backend
        return {
            "whitecap": self.sim.engine_identity()["whitecap"],
            "backend": backend.name,
            "device": self.device_label(),
            "devices": self.devices(),
            "config": self.config.as_dict(),
            "config_id": self.config_id(),
            "sea_version": self.sim.sea_version,
            "report": ocean.report().as_dict(),
            "cascades": [{"index": c.index, "patch": c.patch, "size": c.size, "spacing": c.spacing,
                          "band": list(c.band)} for c in ocean.plan.cascades],
            "channels": dict(CHANNELS),
            "outputs": published(),
            "wire": published_wire(),
            "limits": self.limits.model_dump(),
            "auth": self.options.token is not None,
            "shm": None if self.ring is None else {
                "name": self.ring.name, "slots": self.ring.geometry.slots, "channels": self.ring.geometry.channels,
                "bytes": self.ring.geometry.total_bytes, "rate": self.live().ring_rate},
        }

    def health(self) -> dict:
        loop = self.live()
        latest, state = loop.latest, loop.health()
        return {"status": state.pop("status"), "t": self.clock.now(), "frame": None if latest is None else latest.index,
                "uptime": round(time.monotonic() - self.started, 3), "subscribers": len(loop.subscribers),
                "loop": state, **self._following()}

    def stats(self) -> dict:
        return {**self.live().stats(), "compute": {**self.sim.stats, "outputs": dict(self.sim.computed)},
                "pending": self._pending, **self._following()}
