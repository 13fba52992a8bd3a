"""Several displays (not a test): how fast a leader's changes reach its followers, and point queries for
a physics host on a leader and on a follower.

    python tests/server/bench_follow.py [--device 0:0] [--size 512] [--cascades 3] [--changes 5] [--queries 200]

A leader (wall clock) and two followers, each `whitecap serve` in its own process on a loopback port.
Targets: a change reaches every follower within 1 s; 1 000 points per query within 5 ms p50, warm.
"""

import argparse
import time
from pathlib import Path
from tempfile import TemporaryDirectory

import httpx
import numpy as np
from bench_service import percentiles
from service_process import ServiceProcess

SEAS = ({"spectrum": "jonswap", "hs": 2.0 + 0.25 * i, "tp": 8.0 + 0.5 * i} for i in range(1000))
POINTS = 1000


def arrival(http: httpx.Client, version: int) -> float:
    """The moment (monotonic) the follower at http shows the sea version."""
    while http.get("/v1/sea").json()["version"] < version:
        pass
    return time.monotonic()


def clock_arrival(http: httpx.Client, t: float) -> float:
    while http.get("/v1/clock").json()["t"] != t:
        pass
    return time.monotonic()


def propagation(leader: httpx.Client, followers: list[httpx.Client], changes: int) -> None:
    after_leader, after_request, clock = [], [], []
    for i in range(changes):
        sent = time.monotonic()
        changed = leader.put("/v1/sea", json=next(SEAS)).json()
        answered = time.monotonic()
        arrived = [arrival(f, changed["version"]) for f in followers]
        after_request.append(max(arrived) - sent)
        after_leader.append(max(arrived) - answered)
        sent = time.monotonic()
        leader.put("/v1/clock", json={"t": 100.0 + i, "paused": True})
        clock.append(max(clock_arrival(f, 100.0 + i) for f in followers) - sent)
    print(f"sea change at every follower, after the leader's answer: {percentiles(after_leader)}")
    print(f"sea change at every follower, after the request (the leader's own change included): "
          f"{percentiles(after_request)}")
    print(f"clock change at every follower, after the request: {percentiles(clock)}")


def query_latency(leader: httpx.Client, follower: httpx.Client, count: int) -> None:
    points = np.random.default_rng(1).uniform(-2000.0, 2000.0, (POINTS, 2)).tolist()
    leader.put("/v1/clock", json={"paused": False})
    cases = (("same t (warm)", lambda i: {"t": 12.5}), ("new t each", lambda i: {"t": 20.0 + i / 30}),
             ("now (live frame)", lambda i: {}))
    for name, http in (("leader", leader), ("follower", follower)):
        for label, when in cases:
            http.post("/v1/query", json={"points": points, **when(-1)})  # warm
            times = []
            for i in range(count):
                start = time.perf_counter()
                assert http.post("/v1/query", json={"points": points, **when(i)}).status_code == 200
                times.append(time.perf_counter() - start)
            print(f"{POINTS} points, {name}, {label}: {percentiles(times)}")
    same = leader.post("/v1/query", json={"t": 12.5, "points": points}).content == \
        follower.post("/v1/query", json={"t": 12.5, "points": points}).content
    print(f"leader and follower answer {POINTS} points at t = 12.5 with the same bytes: {same}")


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--device", default="0:0")
    parser.add_argument("--size", type=int, default=512)
    parser.add_argument("--cascades", type=int, default=3)
    parser.add_argument("--changes", type=int, default=5)
    parser.add_argument("--queries", type=int, default=200)
    args = parser.parse_args()
    ocean = ("--size", str(args.size), "--cascades", str(args.cascades))
    with TemporaryDirectory() as folder:
        leader = ServiceProcess.start(Path(folder, "leader"), args.device, *ocean, "--clock", "wall",
                                      "--epoch", repr(time.time()))
        followers = [ServiceProcess.launch(Path(folder, f"follower{i}"), "--device", args.device,
                                           "--follow", leader.url) for i in (1, 2)]
        clients = [httpx.Client(base_url=s.url, timeout=60) for s in (leader, *followers)]
        try:
            for follower in clients[1:]:
                while follower.get("/v1/health").json()["follow"]["state"] != "following":
                    pass
            print(f"leader and 2 followers, N={args.size}, {args.cascades} cascades, device {args.device}")
            propagation(clients[0], clients[1:], args.changes)
            query_latency(clients[0], clients[1], args.queries)
        finally:
            for client in clients:
                client.close()
            for service in (leader, *followers):
                service.stop()


if __name__ == "__main__":
    main()
