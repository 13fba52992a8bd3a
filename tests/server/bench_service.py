"""Service benchmarks (not a test): tile latency, stream frames/s with 1 and 8 subscribers, shm read cost.

    python tests/server/bench_service.py [--device 0:0] [--seconds 10]

Every service runs in its own process on a free loopback port; every subscriber and reader in its own
process too, so that the numbers include the real parsing and copying each client does.
"""

import argparse
import json
import statistics
import subprocess
import sys
import time
import uuid
from pathlib import Path
from tempfile import TemporaryDirectory

import httpx
from service_process import ServiceProcess
from whitecap_client import ShmReader

REPO = Path(__file__).resolve().parents[2]


def percentiles(seconds: list[float]) -> str:
    ms = sorted(1e3 * s for s in seconds)
    return f"p50 {statistics.median(ms):.1f} ms, p99 {ms[min(len(ms) - 1, int(0.99 * len(ms)))]:.1f} ms (n={len(ms)})"


def tile_latency(folder: Path, device: str, size: int, count: int) -> None:
    service = ServiceProcess.start(folder / f"tiles{size}", device, "--size", str(size))
    try:
        with httpx.Client(base_url=service.url, timeout=60) as http:
            http.get("/v1/tiles/height", params={"t": 0.0})
            cases = (("height raw f32, new t each", "height", lambda i: {"t": 1.0 + i / 30}),
                     ("height raw f32, same t (cached)", "height", lambda i: {"t": 1.0}),
                     ("displacement exr f16, new t each", "displacement",
                      lambda i: {"t": 50.0 + i / 30, "format": "exr", "dtype": "f16"}),
                     ("height now (live frame)", "height", lambda i: {}))
            for label, channel, params in cases:
                times = []
                for i in range(count):
                    start = time.perf_counter()
                    assert http.get(f"/v1/tiles/{channel}", params=params(i)).status_code == 200
                    times.append(time.perf_counter() - start)
                print(f"N={size} {label}: {percentiles(times)}")
    finally:
        service.stop()


SUBSCRIBER = """
import json, time
from whitecap_client import Stream
with Stream({url!r}, ["displacement", "normal"], rate={rate}) as stream:
    list(stream.frames(3))
    start, frames = time.monotonic(), []
    while time.monotonic() - start < {seconds}:
        frames.append(next(stream.frames(1)).frame)
    print(json.dumps({{"frames": len(frames), "seconds": time.monotonic() - start,
                       "skipped": frames[-1] - frames[0] + 1 - len(frames)}}))
"""


def stream_rate(folder: Path, device: str, size: int, subscribers: int, seconds: float) -> None:
    """Subscribers run `seconds`; the service's own rate is read over the middle half of that."""
    service = ServiceProcess.start(folder / f"stream{subscribers}", device, "--size", str(size), "--max-rate", "60")
    try:
        code = SUBSCRIBER.format(url=service.ws_url, rate=60,
                                 seconds=seconds)
        procs = [subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
                 for _ in range(subscribers)]
        with httpx.Client(base_url=service.url) as http:
            while len(http.get("/v1/stats").json()["subscribers"]) < subscribers:
                time.sleep(0.05)
            time.sleep(seconds / 4)
            first, start = http.get("/v1/stats").json()["next_frame"], time.monotonic()
            time.sleep(seconds / 2)
            computed = (http.get("/v1/stats").json()["next_frame"] - first) / (time.monotonic() - start)
        results = [json.loads(p.communicate(timeout=seconds + 120)[0]) for p in procs]
        per_client = [r["frames"] / r["seconds"] for r in results]
        print(f"N={size} displacement+normal f32 asked at 60 Hz, {subscribers} subscriber process(es): the service "
              f"computed {computed:.1f} frames/s; each client received {min(per_client):.1f}..{max(per_client):.1f} "
              f"frames/s, {sum(r['skipped'] for r in results)} frames dropped in total")
    finally:
        service.stop()


def shm_cost(folder: Path, device: str, size: int, reads: int) -> None:
    name = f"whitecap-bench-{uuid.uuid4().hex[:8]}"
    service = ServiceProcess.start(folder / "shm", device, "--size", str(size), "--shm", name, "--fps", "30")
    binary = folder / "whitecap_shm_example"
    subprocess.run(["gcc", "-O2", "-std=c11", "-D_POSIX_C_SOURCE=200809L", "-o", str(binary),
                    str(REPO / "clients" / "c" / "example.c"), "-lrt"], check=True)
    try:
        with ShmReader(name) as ring:
            ring.wait(timeout=60)
            payload = ring.slot_bytes - 64
            start = time.perf_counter()
            for _ in range(reads):
                ring.read()
            python_us = 1e6 * (time.perf_counter() - start) / reads
            frame = ring.read()
            start = time.perf_counter()
            for _ in range(20):
                frame.verify()
            crc_us = 1e6 * (time.perf_counter() - start) / 20
        out = subprocess.run([str(binary), name, "--stress", str(reads)], capture_output=True, text=True).stdout
        c_stats = dict(zip(*[iter(out.splitlines()[-1].split())] * 2))
        print(f"shm N={size}, height+displacement+normal+foam, 1 cascade, {payload / 2**20:.2f} MiB per frame: "
              f"Python ShmReader.read {python_us:.0f} us/frame (+ zlib crc32 check {crc_us:.0f} us); "
              f"C wc_shm_read {float(c_stats['us_per_read']):.0f} us/frame (+ wc_shm_crc32 check "
              f"{float(c_stats['us_per_crc']):.0f} us)")
    finally:
        service.stop()


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--device", default="0:0")
    parser.add_argument("--seconds", type=float, default=10.0)
    parser.add_argument("--tiles", type=int, default=100)
    args = parser.parse_args()
    with TemporaryDirectory() as tmp:
        folder = Path(tmp)
        for size in (256, 512):
            tile_latency(folder, args.device, size, args.tiles)
        for subscribers in (1, 8):
            stream_rate(folder, args.device, 256, subscribers, args.seconds)
        shm_cost(folder, args.device, 256, 500)


if __name__ == "__main__":
    main()
