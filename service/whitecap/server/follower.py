"""A follower: a service that mirrors its leader's sea state and clock over the leader's public
protocol (GET /v1/info and /v1/clock, then the WebSocket stream's `sea` and `clock` events), so that
it serves the same tiles, stream frames and ring as the leader for the same t and sea version.

The follower's clock is a wall clock on the leader's anchor (t0, epoch, rate, paused): once anchored
it needs no traffic to stay in step. When the leader goes away the follower keeps running on the
last state it had and reconnects with a growing backoff; /v1/health and /v1/stats say so."""

import argparse
import asyncio
import json
import logging
import math
import time
from typing import TYPE_CHECKING, Any

import httpx
from fastapi import Request
from websockets.asyncio.client import connect

from whitecap.config import TABLES, ConfigError, OceanConfig
from whitecap.errors import WhitecapError
from whitecap.sea import SeaState
from whitecap.server.wallclock import WallClock
from whitecap.settings import OceanSettings

if TYPE_CHECKING:
    from whitecap.ocean import Ocean
    from whitecap.server.service import Service

log = logging.getLogger("whitecap.server")
BACKOFF_S = (0.1, 2.0)  # first and longest wait between reconnection attempts
CONNECT_TIMEOUT_S = 5.0
PING_S = 5.0  # a ping this often; a leader that leaves one unanswered for twice as long is gone
LEADER_WAIT_S = 120.0  # `serve --follow` waits this long at start for the leader's configuration


class FollowedClock(WallClock):
    """A wall clock whose anchor comes from the leader."""

    mode = "follow"

    def __init__(self, fps: float) -> None:
        super().__init__(time.time(), 0.0, 1.0, paused=True, fps=fps)


def stream_url(url: str) -> str:
    return "ws" + url.rstrip("/").removeprefix("http") + "/v1/stream"


def follower_config(args: argparse.Namespace, url: str) -> OceanConfig:
    """A follower computes its leader's ocean: it takes no sea or ocean settings of its own."""
    given = [dest.replace("__", ".") for dest, value in vars(args).items()
             if value is not None and dest.partition("__")[0] in TABLES and "__" in dest]
    if given or args.config is not None:
        raise ConfigError(f"follow: a follower takes its sea and ocean from its leader; leave out "
                          f"{', '.join(given) or '--config'}")
    return leader_config(url)


def leader_config(url: str, wait_s: float = LEADER_WAIT_S) -> OceanConfig:
    """The leader's whole configuration (sea and ocean), waiting for the leader to answer."""
    deadline, delay = time.monotonic() + wait_s, BACKOFF_S[0]
    while True:
        try:
            response = httpx.get(url.rstrip("/") + "/v1/info", timeout=CONNECT_TIMEOUT_S)
            response.raise_for_status()
            return config_of(response.json())
        except (httpx.HTTPError, ValueError, KeyError) as error:
            if time.monotonic() + delay > deadline:
                raise ConfigError(f"follow: the leader {url} gave no configuration within {wait_s:.0f} s ({error})")
        time.sleep(delay)  # a retry interval: nothing else can tell when the leader is up
        delay = min(2 * delay, BACKOFF_S[1])


def config_of(info: dict[str, Any]) -> OceanConfig:
    config = info["config"]
    return OceanConfig(SeaState.model_validate(config["sea"]), OceanSettings.model_validate(config["ocean"]))


def leader_only(request: Request) -> None:
    """A follower takes its sea and clock from its leader: changes go to the leader."""
    follower = request.app.state.service.follower
    if follower is not None:
        raise WhitecapError(None, f"this service follows the leader {follower.url}: send changes there", 409)


class Follower:
    def __init__(self, service: "Service", url: str) -> None:
        self.service, self.url = service, url.rstrip("/")
        self.state = "connecting"  # connecting, following, reconnecting
        self.base = 0  # our sea version = the leader's + base; grows when a restarted leader counts anew
        self.leader_sea_version: int | None = None
        self.leader_clock_version: int | None = None
        self.leader_config_id: str | None = None
        self.connections = 0
        self.changes = {"sea": 0, "clock": 0}
        self.since = time.monotonic()  # of the current state
        self.last_error: tuple[float, str] | None = None
        self.last_change: dict[str, Any] | None = None
        self._task: asyncio.Task | None = None
        self._building: tuple[SeaState, asyncio.Task] | None = None  # oceans of the leader's next sea

    def start(self) -> None:
        self._task = asyncio.create_task(self._run(), name="whitecap-follower")

    async def stop(self) -> None:
        if self._task is not None:
            self._task.cancel()
            await asyncio.gather(self._task, return_exceptions=True)
        await self._drop_building()

    async def _run(self) -> None:
        delay = BACKOFF_S[0]
        while True:
            try:
                await self._session()
                reason = "the leader closed the stream"
            except asyncio.CancelledError:
                raise
            except Exception as error:  # the leader is gone or said something we cannot take: retry
                reason = f"{type(error).__name__}: {error}"[:300]
            if self.state == "following":
                delay = BACKOFF_S[0]
            self._set_state("reconnecting")
            self.last_error = (time.monotonic(), reason)
            log.warning("following %s: %s; retrying in %.1f s", self.url, reason, delay)
            await asyncio.sleep(delay)  # backoff between attempts
            delay = min(2 * delay, BACKOFF_S[1])

    async def _session(self) -> None:
        async with connect(stream_url(self.url), max_size=None, compression=None, open_timeout=CONNECT_TIMEOUT_S,
                           ping_interval=PING_S, ping_timeout=2 * PING_S) as ws:
            hello = json.loads(await ws.recv())
            # The cheapest subscription there is: one sample of one channel every 1000 s; what it is
            # for is the sea and clock events that every subscriber receives, in order.
            lod = int(math.log2(hello["size"]))
            await ws.send(json.dumps({"type": "subscribe", "channels": ["height"], "cascades": [0], "lod": lod,
                                      "dtype": "f16", "rate": 1.0e-3}))
            async with httpx.AsyncClient(base_url=self.url, timeout=CONNECT_TIMEOUT_S) as http:
                info, clock = await asyncio.gather(http.get("/v1/info"), http.get("/v1/clock"))
            info.raise_for_status()
            clock.raise_for_status()
            await self._take_snapshot(info.json(), clock.json())
            self.connections += 1
            self._set_state("following")
            async for message in ws:
                if isinstance(message, str):
                    await self._on_event(json.loads(message))

    def _set_state(self, state: str) -> None:
        if state != self.state:
            self.state, self.since = state, time.monotonic()

    async def _take_snapshot(self, info: dict[str, Any], clock: dict[str, Any]) -> None:
        """The leader as it is now: after a reconnection its versions may have started again."""
        leader = config_of(info)
        if leader.ocean != self.service.config.ocean:
            raise ConfigError(f"follow: the leader's ocean settings differ from this follower's "
                              f"({leader.ocean.model_dump(mode='json')}); restart the follower to take them")
        ours = self.service.sim.sea_version
        version = info["sea_version"]
        if version + self.base <= ours:  # a restarted leader: keep our count rising
            self.base = ours - version + (leader.sea != self.service.config.sea)
        self.leader_sea_version = None
        await self._apply_sea(version, leader.sea, info["config_id"])
        self.leader_clock_version = None
        self._apply_clock(clock)

    async def _on_event(self, event: dict[str, Any]) -> None:
        kind = event.get("type")
        if kind == "sea_building":
            await self._drop_building()
            sea = SeaState.model_validate(event["sea"])
            self._building = (sea, asyncio.create_task(self.service.sim.build_sea(sea)))
        elif kind == "sea":
            await self._apply_sea(event["version"], SeaState.model_validate(event["sea"]), event["config_id"])
        elif kind == "clock":
            self._apply_clock(event)
        elif kind == "error":
            raise ConnectionError(f"the leader refused the subscription: {event.get('error')}")

    async def _apply_sea(self, version: int, sea: SeaState, config_id: str) -> None:
        if self.leader_sea_version is not None and version <= self.leader_sea_version:
            await self._drop_building()  # an old notice (the snapshot had it), and its oceans built twice
            return
        self.leader_sea_version, self.leader_config_id = version, config_id
        ours = version + self.base
        if ours > self.service.sim.sea_version:
            await self.service.replace_sea(sea, version=ours, built=await self._built_for(sea))
            self._changed("sea", ours)

    async def _built_for(self, sea: SeaState) -> "tuple[Ocean, Ocean] | None":
        """The oceans built since the leader began this sea, if they are this sea's and were built."""
        if self._building is None or self._building[0] != sea:
            await self._drop_building()
            return None
        task = self._building[1]
        self._building = None
        try:
            return await task
        except WhitecapError:
            return None  # the engine refused it here: building again gives the error its place

    async def _drop_building(self) -> None:
        if self._building is not None:
            task, self._building = self._building[1], None
            built = (await asyncio.gather(task, return_exceptions=True))[0]
            if isinstance(built, tuple):
                await self.service.sim.discard(built)

    def _apply_clock(self, clock: dict[str, Any]) -> None:
        version = clock["version"]
        if self.leader_clock_version is not None and version <= self.leader_clock_version:
            return
        self.leader_clock_version = version
        followed = self.service.clock
        assert isinstance(followed, FollowedClock)
        followed.fps = clock.get("fps") or followed.fps
        followed.anchor(clock["t0"], clock["epoch"], clock["rate"], clock["paused"])
        self.service.announce_clock()
        self._changed("clock", followed.version)

    def _changed(self, what: str, version: int) -> None:
        self.changes[what] += 1
        self.last_change = {"what": what, "version": version, "at_utc": time.time()}

    def report(self) -> dict[str, Any]:
        """What /v1/health and /v1/stats say of the leader."""
        now = time.monotonic()
        return {
            "leader": self.url, "state": self.state, "for": round(now - self.since, 3),
            "connections": self.connections, "leader_sea_version": self.leader_sea_version,
            "leader_clock_version": self.leader_clock_version, "leader_config_id": self.leader_config_id,
            "sea_version_offset": self.base, "changes": dict(self.changes), "last_change": self.last_change,
            "last_error": None if self.last_error is None else {
                "age": round(now - self.last_error[0], 3), "error": self.last_error[1]},
        }
