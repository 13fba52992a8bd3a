"""Several displays: K subscribers of one service's WebSocket stream, each a process of its own
(whitecap.bench.subscriber, decoding with whitecap_client), beside the bound the loopback socket itself
sets for K readers of messages of the same size, the service's CPU and the clients' apart; and a leader
with two followers: how long a sea change takes to reach them, and point queries on each.

    python -m whitecap.bench.displays [--device 0:0] [--subscribers 1,8,32] [--seconds 5] [--changes 5]
"""

import argparse
import asyncio
import http.client
import json
import os
import socket
import statistics
import subprocess
import sys
import tempfile
import time
import urllib.parse
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path

import httpx
import numpy as np
import orjson

from whitecap.bench.latency import Latency, latency_table
from whitecap.bench.references import config_at
from whitecap.bench.service import running_service
from whitecap.bench.subscriber import CHANNELS, LENGTH
from whitecap.bench.table import ms
from whitecap.bench.throughput import Throughput, throughput_table
from whitecap.config import OceanConfig
from whitecap.schema import CHANNELS as COMPONENTS
from whitecap.server.process import ServiceProcess

SIZE = 512
SUBSCRIBERS = (1, 8, 32)
FOLLOW_CASCADES = 3
FOLLOWERS = 2
POINTS = 1000
RATE = 60.0  # Hz each display asks for, and the service's tick rate
CONNECT_S = 120.0  # for every display to connect (32 Python processes on two busy cores take a while)


def message_bytes(size: int) -> int:
    """A stream frame of the displays' view at lod 0, f16: what each display is sent per tick."""
    return size * size * sum(COMPONENTS[name] for name in CHANNELS) * 2


def cpu_seconds(pid: int) -> float:
    """User + system CPU of a process so far, from /proc."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


@contextmanager
def displays(*args: str, count: int) -> Iterator[list[subprocess.Popen]]:
    procs = [subprocess.Popen([sys.executable, "-m", "whitecap.bench.subscriber", *args], stdin=subprocess.PIPE,
                              stdout=subprocess.PIPE, text=True) for _ in range(count)]
    try:
        yield procs
    finally:
        for proc in procs:
            if proc.poll() is None:
                proc.kill()
            proc.wait()


def start_window(procs: list[subprocess.Popen], lead: float = 1.0) -> float:
    start = time.time() + lead
    for proc in procs:
        assert proc.stdin is not None
        proc.stdin.write(f"{start!r}\n")
        proc.stdin.close()
    return start


def results(procs: list[subprocess.Popen]) -> list[dict]:
    """Each display's JSON line (after its `ready`); a display that failed says why."""
    found = []
    for proc in procs:
        assert proc.stdout is not None
        lines = [line for line in proc.stdout.read().splitlines() if line.strip() and line != "ready"]
        found.append(json.loads(lines[-1]) if lines else {"error": f"exited with {proc.wait()} and said nothing"})
    failed = [r["error"] for r in found if "error" in r]
    if failed:
        raise RuntimeError(f"{len(failed)} of {len(found)} displays failed, e.g. {failed[0]}")
    return found


def ready(procs: list[subprocess.Popen]) -> None:
    """Until every display has its first message in (each says `ready`)."""
    for proc in procs:
        assert proc.stdout is not None
        line = proc.stdout.readline().strip()
        if line != "ready":
            raise RuntimeError(f"a display stopped before its first frame: {line or 'no word'}")


def until(condition: Callable[[], bool], what: str) -> None:
    deadline = time.monotonic() + CONNECT_S
    while not condition():
        if time.monotonic() > deadline:
            raise TimeoutError(f"{what} within {CONNECT_S:.0f} s")
        time.sleep(0.05)  # polling a service's own answer: nothing else tells when it changes


def fan_out(service: ServiceProcess, device: str, epoch: float, count: int, seconds: float) -> Throughput:
    what = f"stream {SIZE}², {count} subscriber process{'es' if count > 1 else ''}, f16 height + displacement + normal"
    with displays("stream", service.ws_url, str(seconds), repr(epoch), str(RATE), count=count) as procs, \
            httpx.Client(base_url=service.url, timeout=30) as http:
        ready(procs)
        start = start_window(procs)
        time.sleep(max(0.0, start - time.time()))
        before, first = cpu_seconds(service.process.pid), http.get("/v1/stats").json()["next_frame"]
        time.sleep(seconds)
        server_cpu = (cpu_seconds(service.process.pid) - before) / seconds
        ticks = (http.get("/v1/stats").json()["next_frame"] - first) / seconds
        found = results(procs)
    rates = [r["rate"] for r in found]
    latencies = [x for r in found for x in r["latencies"]]
    if not latencies:
        return Throughput(what, device, None, "no frame arrived within the window")
    latency = statistics.median(latencies)
    return Throughput(what, device, min(rates),
                      f"slowest display; median {statistics.median(rates):.1f}; service {ticks:.1f} ticks/s; "
                      f"latency p50 {1e3 * latency:.0f} ms ({latency * ticks:.1f} ticks); CPU: service "
                      f"{server_cpu:.2f}, clients {sum(r['cpu'] for r in found):.2f} cores",
                      latency_ticks=latency * ticks)


async def _send_in_step(writers: list[asyncio.StreamWriter], message: bytes, end: float) -> None:
    """Each message to every reader before the next, as the service's stream sends each frame to all
    its subscribers: the slowest reader paces the rest, so every reader's rate is the fair share of
    what the socket carries (a sender per reader, each as fast as its own socket took it, starved some
    readers of 32 while others took ten times as many). A reader that goes leaves the rest."""
    head = LENGTH.pack(len(message))
    live = list(writers)
    while live and time.time() < end:
        for writer in live:
            writer.write(head)
            writer.write(message)
        drained = await asyncio.gather(*(w.drain() for w in live), return_exceptions=True)
        live = [w for w, done in zip(live, drained) if not isinstance(done, ConnectionError)]
    for writer in writers:
        writer.close()


async def _serve_messages(listener: socket.socket, procs: list[subprocess.Popen], message: bytes,
                          seconds: float) -> None:
    """A sender on an event loop, as the service's is: each reader gets the same buffer. The window
    opens once every reader is connected and has its first message in (each says so), so that none is
    still starting inside it."""
    writers: list[asyncio.StreamWriter] = []
    connected = asyncio.Event()

    async def accept(_: asyncio.StreamReader, writer: asyncio.StreamWriter) -> None:
        writers.append(writer)
        if len(writers) == len(procs):
            connected.set()

    server = await asyncio.start_server(accept, sock=listener)
    await asyncio.wait_for(connected.wait(), CONNECT_S)
    end = time.time() + 2 * CONNECT_S + seconds  # a bound only: the sender stops when its readers go
    sender = asyncio.ensure_future(_send_in_step(writers, message, end))
    await asyncio.wait_for(asyncio.to_thread(ready, procs), CONNECT_S)
    start_window(procs)
    await sender
    server.close()


def socket_bound(count: int, seconds: float, size: int = SIZE) -> Throughput:
    message = bytes(message_bytes(size))
    what = f"loopback socket, {count} reader process{'es' if count > 1 else ''}, {len(message) / 1e6:.2f} MB messages"
    listener = socket.create_server(("127.0.0.1", 0))
    port = listener.getsockname()[1]
    with displays("socket", str(port), str(seconds), count=count) as procs:
        before = cpu_seconds(os.getpid())
        asyncio.run(_serve_messages(listener, procs, message, seconds))
        sender_cpu = (cpu_seconds(os.getpid()) - before) / seconds
        found = results(procs)
    rates = [r["rate"] for r in found]
    return Throughput(what, "cpu", min(rates),
                      f"slowest reader; median {statistics.median(rates):.1f}; each message to every reader "
                      f"in step, no compute; CPU: sender {sender_cpu:.2f}, readers "
                      f"{sum(r['cpu'] for r in found):.2f} cores")


def measure_displays(config: OceanConfig, device: str, counts: tuple[int, ...] = SUBSCRIBERS,
                     seconds: float = 5.0, progress: Callable[[str], None] = lambda line: None) -> list[Throughput]:
    """A row per count for the stream, each followed by the loopback socket's bound for that count."""
    service_config = config_at(config, SIZE, 1)
    epoch = time.time()
    rows = []
    with tempfile.TemporaryDirectory(prefix="whitecap-bench-displays-") as folder, \
            running_service(service_config, Path(folder), device, "--clock", "wall", "--epoch", repr(epoch),
                            "--fps", str(RATE), "--max-rate", str(RATE),
                            "--max-subscribers", str(max(counts))) as service:
        for count in counts:
            progress(f"stream to {count} subscriber processes on {device}")
            rows.append(fan_out(service, device, epoch, count, seconds))
            progress(f"the loopback socket's bound for {count} readers")
            rows.append(socket_bound(count, seconds))
    return rows


def _seas() -> Iterator[dict]:
    for i in range(10_000):
        yield {"spectrum": "jonswap", "hs": 2.0 + 0.01 * i, "tp": 8.0 + 0.005 * i}


def _shows(http: httpx.Client, version: int) -> None:
    """Until the service at http serves this sea version."""
    until(lambda: http.get("/v1/sea").json()["version"] >= version, f"sea version {version}")


def sea_changes(leader: httpx.Client, followers: list[httpx.Client], changes: int, device: str) -> list[Latency]:
    seas = _seas()
    whole, after_leader, clock = [], [], []
    for i in range(changes):
        sent = time.monotonic()
        version = leader.put("/v1/sea", json=next(seas)).json()["version"]
        answered = time.monotonic()
        for follower in followers:
            _shows(follower, version)
        whole.append(time.monotonic() - sent)
        after_leader.append(time.monotonic() - answered)
        sent = time.monotonic()
        t = 100.0 + i
        leader.put("/v1/clock", json={"t": t, "paused": True})
        for follower in followers:
            until(lambda follower=follower: follower.get("/v1/clock").json()["t"] == t, f"clock t = {t}")
        clock.append(time.monotonic() - sent)
    where = f"{SIZE}², {FOLLOW_CASCADES} cascades, {len(followers)} followers"
    return [Latency(f"sea change at every follower ({where})", device, tuple(whole),
                    f"after the leader's answer: p50 {ms(1e3 * float(np.median(after_leader)))} ms"),
            Latency(f"clock change at every follower ({where})", device, tuple(clock))]


def point_queries(services: dict[str, str], count: int, device: str) -> list[Latency]:
    """1 000 points per request on a warm service: at a repeated t (its frame cached), and now. Each
    request is encoded as it is sent, as a physics host's would be (orjson: the json module alone took
    a millisecond of the round trip), over one kept-alive connection of the standard library's
    http.client, the leanest client there is here (httpx added 0.7 ms reading the 200 kB answer); every
    service after the first is compared with it, byte for byte."""
    points = np.random.default_rng(1).uniform(-2000.0, 2000.0, (POINTS, 2)).tolist()
    rows, first = [], {}
    for name, url in services.items():
        with _kept_alive(url) as post:
            for label, when in (("a repeated t", {"t": 12.5}), ("now", {})):
                body = {"points": points, **when}
                answer = post("/v1/query", body)  # warm
                first.setdefault(label, answer)
                times = []
                for _ in range(count):
                    start = time.perf_counter()
                    post("/v1/query", body)
                    times.append(time.perf_counter() - start)
                agrees = None if label == "now" or not rows else answer == first[label]
                detail = "" if agrees is None else f"the same bytes as the leader's: {'yes' if agrees else 'NO'}"
                rows.append(Latency(f"point query, {POINTS} points, {name}, {label}", device, tuple(times), detail,
                                    agrees))
    return rows


@contextmanager
def _kept_alive(url: str) -> Iterator[Callable[[str, dict], bytes]]:
    """post(path, body) -> the answer's bytes, over one connection to the service at url."""
    parts = urllib.parse.urlsplit(url)
    connection = http.client.HTTPConnection(parts.hostname, parts.port, timeout=60)

    def post(path: str, body: dict) -> bytes:
        connection.request("POST", path, body=orjson.dumps(body), headers={"content-type": "application/json"})
        response = connection.getresponse()
        content = response.read()
        if response.status != 200:
            raise RuntimeError(f"POST {url}{path}: {response.status} {content[:200]!r}")
        return content

    try:
        yield post
    finally:
        connection.close()


def measure_following(config: OceanConfig, device: str, changes: int = 5, queries: int = 100,
                      progress: Callable[[str], None] = lambda line: None) -> list[Latency]:
    leader_config = config_at(config, SIZE, FOLLOW_CASCADES)
    with tempfile.TemporaryDirectory(prefix="whitecap-bench-follow-") as folder, \
            running_service(leader_config, Path(folder, "leader"), device, "--clock", "wall",
                            "--epoch", repr(time.time())) as leader:
        followers = [ServiceProcess.launch(Path(folder, f"follower{i}"), "--device", device, "--follow", leader.url)
                     for i in range(FOLLOWERS)]
        clients = [httpx.Client(base_url=s.url, timeout=60) for s in (leader, *followers)]
        try:
            for follower in clients[1:]:
                until(lambda f=follower: f.get("/v1/health").json()["follow"]["state"] == "following",
                      "a follower following")
            progress(f"sea and clock changes through {FOLLOWERS} followers on {device}")
            rows = sea_changes(clients[0], clients[1:], changes, device)
            progress(f"point queries on the leader and a follower on {device}")
            clients[0].put("/v1/clock", json={"paused": False})
            return rows + point_queries({"leader": leader.url, "follower": followers[0].url}, queries, device)
        finally:
            for client in clients:
                client.close()
            for follower in followers:
                follower.stop()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--device", default="0:0")
    parser.add_argument("--subscribers", default=",".join(map(str, SUBSCRIBERS)))
    parser.add_argument("--seconds", type=float, default=5.0)
    parser.add_argument("--changes", type=int, default=5)
    parser.add_argument("--queries", type=int, default=100)
    args = parser.parse_args()
    from whitecap.config import load_config

    def progress(line: str) -> None:
        print(f"bench: {line}", file=sys.stderr, flush=True)

    config = load_config(None, {})
    counts = tuple(int(k) for k in args.subscribers.split(",") if k)
    if args.changes or args.queries:
        print(latency_table(measure_following(config, args.device, args.changes, args.queries, progress)).terminal())
    if counts:
        print(throughput_table(measure_displays(config, args.device, counts, args.seconds, progress)).terminal())


if __name__ == "__main__":
    main()
