"""A leader and two followers, real `whitecap serve` processes on loopback: every sea and clock change
of the leader reaches the followers, which then serve the same tiles, ETags, point answers, stream
frames and shared-memory slots; they refuse changes of their own, and they survive their leader."""

import os
import re
import time
from dataclasses import dataclass
from pathlib import Path

import httpx
import numpy as np
import pytest
import yaml
from frames import raw_frames
from helpers import wait_until
from service_process import SEA, ServiceProcess
from whitecap_client import ShmReader, Stream, WhitecapError

from whitecap.bench.displays import point_queries
from whitecap.cli import build_parser
from whitecap.config import ConfigError
from whitecap.server.command import options_from_args
from whitecap.server.follower import follower_config
from whitecap.server.wallclock import check_clock

REPO = Path(__file__).resolve().parents[2]

TOKEN = "leader-token"
CHANGE_SECONDS = 10.0  # a deadline for correctness; whitecap.bench.displays measures the delay (target: 1 s)
START_SECONDS = 30.0  # a follower's first connection, or its reconnection to a restarted leader
TILES = ({"channel": "height"}, {"channel": "normal", "cascade": 1, "dtype": "f16"}, {"channel": "foam", "lod": 1})
POINTS = np.random.default_rng(7).uniform(-500.0, 500.0, (1000, 2)).tolist()


@dataclass
class Displays:
    leader: ServiceProcess
    followers: list[ServiceProcess]
    leader_flags: tuple[str, ...]
    folder: Path
    shm: list[str]

    @property
    def all(self) -> list[ServiceProcess]:
        return [self.leader, *self.followers]


@pytest.fixture(scope="module")
def displays(tmp_path_factory: pytest.TempPathFactory):
    folder = tmp_path_factory.mktemp("follow")
    tag = f"whitecap-follow-{os.getpid()}"
    epoch = repr(time.time())
    flags = (*SEA, "--size", "32", "--cascades", "2", "--patch", "400", "--token", TOKEN,
             "--clock", "wall", "--epoch", epoch)
    leader = ServiceProcess.launch(folder / "leader", *flags, "--shm", f"{tag}-0")
    followers = [ServiceProcess.launch(folder / f"follower{i}", "--follow", leader.url, "--shm", f"{tag}-{i}")
                 for i in (1, 2)]
    setup = Displays(leader, followers, flags, folder, [f"{tag}-{i}" for i in range(3)])
    yield setup
    for service in setup.all:
        service.stop()
    for name in setup.shm:  # a killed leader leaves its ring behind
        Path("/dev/shm", name).unlink(missing_ok=True)


def read(service: ServiceProcess, path: str) -> dict:
    return httpx.get(service.url + path).json()


def follow_state(service: ServiceProcess) -> dict:
    return read(service, "/v1/health")["follow"]


def following(service: ServiceProcess, connections: int = 1) -> bool:
    follow = follow_state(service)
    return follow["state"] == "following" and follow["connections"] >= connections


def same_sea(service: ServiceProcess, sea: dict) -> bool:
    mine = read(service, "/v1/sea")
    return mine["config_id"] == sea["config_id"] and mine["sea"] == sea["sea"]


def ring_t(ring: ShmReader) -> float | None:
    slot = ring.read()
    return None if slot is None else slot.t


def tiles_of(service: ServiceProcess, t: float | None) -> list[tuple[bytes, str | None, str]]:
    with service.client() as client:
        answers = [client.tile_response(p["channel"], t=t, **{k: v for k, v in p.items() if k != "channel"})
                   for p in TILES]
    return [(a.content, a.headers.get("etag"), a.headers["x-whitecap-sea-version"]) for a in answers]


def test_a_sea_change_reaches_every_follower_which_then_serves_the_same_tiles(displays):
    for follower in displays.followers:
        wait_until(lambda: following(follower), START_SECONDS, "the follower connects", lambda: follow_state(follower))
    with displays.leader.client(TOKEN) as leader:
        changed = leader.set_sea({"spectrum": "jonswap", "hs": 2.5, "tp": 9.0, "wind_direction": 20.0})
    changed_at = time.monotonic()
    for follower in displays.followers:
        wait_until(lambda: same_sea(follower, changed), CHANGE_SECONDS, "the sea reaches the follower",
                   lambda: follow_state(follower))
    print(f"\nsea change reached the followers in {(time.monotonic() - changed_at) * 1e3:.0f} ms")
    body = {"t": 12.5, "points": POINTS}
    for follower in displays.followers:
        assert read(follower, "/v1/sea")["version"] == changed["version"]
        assert tiles_of(follower, 12.5) == tiles_of(displays.leader, 12.5)  # bytes, ETags, sea versions
        assert httpx.post(follower.url + "/v1/query", json=body).content == \
            httpx.post(displays.leader.url + "/v1/query", json=body).content


def test_the_bench_times_point_queries_on_a_leader_and_a_follower_and_compares_their_bytes(displays):
    for follower in displays.followers:
        wait_until(lambda: following(follower), START_SECONDS, "the follower connects", lambda: follow_state(follower))
    rows = point_queries({"leader": displays.leader.url, "follower": displays.followers[0].url}, 3, "cpu")
    assert [r.what.split(", ")[2:] for r in rows] == [["leader", "a repeated t"], ["leader", "now"],
                                                      ["follower", "a repeated t"], ["follower", "now"]]
    assert all(len(r.seconds) == 3 and min(r.seconds) > 0 for r in rows)
    assert rows[2].agrees is True and "the same bytes as the leader's: yes" in rows[2].detail


def test_a_follower_sends_changes_to_its_leader(displays):
    with displays.followers[0].client(TOKEN) as follower:
        for change in (lambda: follower.set_sea({"spectrum": "jonswap", "hs": 1.0, "tp": 6.0}),
                       lambda: follower.set_clock(paused=True)):
            with pytest.raises(WhitecapError) as refused:
                change()
            assert refused.value.status == 409 and displays.leader.url in refused.value.message


def test_a_clock_change_reaches_every_follower_and_live_frames_match(displays):
    with displays.leader.client(TOKEN) as leader:
        leader.set_clock(t=777.7, paused=True)
    for follower in displays.followers:
        wait_until(lambda: read(follower, "/v1/clock")["t"] == 777.7, CHANGE_SECONDS, "the clock reaches the follower",
                   lambda: read(follower, "/v1/clock"))
        assert read(follower, "/v1/clock")["paused"] is True
    assert len({tuple(tiles_of(s, None)) for s in displays.all}) == 1  # "now": the same live frame
    streams = [Stream(s.ws_url, ["height", "displacement", "normal"], dtype="f16", rate=10) for s in displays.all]
    try:
        firsts = [next(iter(raw_frames(stream, 1).items())) for stream in streams]
    finally:
        for stream in streams:
            stream.close()
    assert firsts[0][0] == int(777.7 * 30) and all(first == firsts[0] for first in firsts)
    slots = []
    for name in displays.shm:
        with ShmReader(name) as ring:
            wait_until(lambda: ring_t(ring) == 777.7, CHANGE_SECONDS, "the ring holds the paused frame")
            slot = ring.read()
            slots.append((slot.frame, slot.t, slot.sea_version, slot.payload))
    assert all(slot == slots[0] for slot in slots)


def test_followers_outlive_their_leader_and_pick_up_a_restarted_one(displays):
    before = tiles_of(displays.followers[0], 12.5)
    versions = [read(follower, "/v1/sea")["version"] for follower in displays.followers]
    displays.leader.process.kill()
    displays.leader.process.wait()
    for follower in displays.followers:
        wait_until(lambda: follow_state(follower)["state"] == "reconnecting", START_SECONDS,
                   "the follower notices its leader is gone", lambda: follow_state(follower))
        assert read(follower, "/v1/health")["status"] == "ok"  # and keeps serving the last state
        assert read(follower, "/v1/stats")["follow"]["last_error"] is not None
    assert tiles_of(displays.followers[0], 12.5) == before
    displays.leader = ServiceProcess.launch(displays.folder / "leader-again", *displays.leader_flags,
                                            port=displays.leader.port)
    restarted = read(displays.leader, "/v1/sea")
    for follower in displays.followers:
        wait_until(lambda: following(follower, connections=2) and same_sea(follower, restarted), START_SECONDS,
                   "the follower takes up the restarted leader", lambda: follow_state(follower))
    with displays.leader.client(TOKEN) as leader:
        changed = leader.set_sea({"spectrum": "jonswap", "wind_speed": 14.0, "fetch": 2e5})
    for follower, version in zip(displays.followers, versions):
        wait_until(lambda: same_sea(follower, changed), CHANGE_SECONDS, "a change of the restarted leader arrives",
                   lambda: follow_state(follower))
        assert read(follower, "/v1/sea")["version"] > version  # its own count keeps rising, the leader's restarted
        assert [tile[:2] for tile in tiles_of(follower, 12.5)] == [tile[:2] for tile in tiles_of(displays.leader, 12.5)]


def test_the_compose_file_runs_a_leader_on_the_wall_clock_and_two_followers_of_it():
    compose = yaml.safe_load((REPO / "docker" / "compose.followers.yaml").read_text())["services"]
    serve = build_parser("serve")
    commands = {name: [re.sub(r"\$\{\w+:-(.*?)\}", r"\1", part) for part in service["command"]]  # compose's defaults
                for name, service in compose.items()}
    assert all(command[:2] == ["whitecap", "serve"] for command in commands.values())
    leader = options_from_args(serve.parse_args(commands.pop("leader")[1:]))
    assert leader.clock.mode == "wall" and "leader" in leader.allowed_hosts
    check_clock(leader.clock, leader.limits.max_clock_rate)  # the default epoch is in range
    rings = set()
    for name, command in commands.items():
        follower = options_from_args(serve.parse_args(command[1:]))
        assert follower.follow == f"http://leader:{leader.port}" and follower.shm is not None
        assert compose[name]["depends_on"]["leader"]["condition"] == "service_healthy"
        rings.add(follower.shm)
        with pytest.raises(ConfigError, match="from its leader"):  # a follower computes the leader's ocean
            follower_config(serve.parse_args([*command[1:], "--size", "64"]), follower.follow)
    assert len(rings) == len(commands) == 2
