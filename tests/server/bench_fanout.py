"""Fan-out (not a test): K WebSocket subscribers, each in its own process, all asking for the same view
(512², f16, height + displacement + normal, 60 Hz), with the CPU of the clients and of the service
reported apart.

    python tests/server/bench_fanout.py [--device 0:0] [--size 512] [--subscribers 1,8,32] [--seconds 10]

The service runs the wall clock with t0 = 0, so a frame's latency is UTC at receipt - epoch - t.
Target: 8 subscribers each at >= 30 frames/s with a latency p50 of at most 2 ticks.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path
from tempfile import TemporaryDirectory

import httpx
from service_process import ServiceProcess

RATE = 60.0
SUBSCRIBER = """
import json, time
from whitecap_client import Stream
with Stream({url!r}, ["height", "displacement", "normal"], dtype="f16", rate={rate}) as stream:
    while time.time() < {start!r}:  # every client measures the same window
        next(stream.frames(1))
    cpu, latencies, frames = time.process_time(), [], 0
    while time.time() < {start!r} + {seconds}:
        frame = next(stream.frames(1))
        latencies.append(time.time() - {epoch!r} - frame.t)
        frames += 1
    print(json.dumps({{"rate": frames / {seconds}, "latencies": latencies, "cpu": (time.process_time() - cpu) / {seconds}}}))
"""


def cpu_seconds(pid: int) -> float:
    """User + system CPU of a process so far, from /proc."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def fan_out(service: ServiceProcess, epoch: float, subscribers: int, seconds: float) -> str:
    start = time.time() + 3.0 + 0.3 * subscribers  # time for the clients to start and subscribe
    code = SUBSCRIBER.format(url=service.ws_url, rate=RATE,
                             seconds=seconds, epoch=epoch, start=start)
    procs = [subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
             for _ in range(subscribers)]
    with httpx.Client(base_url=service.url) as http:
        time.sleep(max(0.0, start - time.time()))  # the clients' window, measured on the service too
        before, first = cpu_seconds(service.process.pid), http.get("/v1/stats").json()["next_frame"]
        time.sleep(seconds)
        server_cpu = (cpu_seconds(service.process.pid) - before) / seconds
        ticks = (http.get("/v1/stats").json()["next_frame"] - first) / seconds
    results = [json.loads(p.communicate()[0]) for p in procs]
    rates = [r["rate"] for r in results]
    latencies = [x for r in results for x in r["latencies"]]
    if not latencies:
        return f"| {subscribers} | {ticks:.1f} | no frames within the window: the clients started too late | | | |"
    latency = statistics.median(latencies)
    return (f"| {subscribers} | {ticks:.1f} | {min(rates):.1f} / {statistics.median(rates):.1f} | "
            f"{1e3 * latency:.0f} ({latency * ticks:.1f} ticks) | {server_cpu:.2f} | "
            f"{sum(r['cpu'] for r in results):.2f} |")


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--device", default="0:0")
    parser.add_argument("--size", type=int, default=512)
    parser.add_argument("--subscribers", default="1,8,32")
    parser.add_argument("--seconds", type=float, default=10.0)
    args = parser.parse_args()
    counts = [int(k) for k in args.subscribers.split(",")]
    epoch = time.time()
    with TemporaryDirectory() as folder:
        service = ServiceProcess.start(Path(folder), args.device, "--size", str(args.size), "--max-rate", str(RATE),
                                       "--max-subscribers", str(max(counts)), "--clock", "wall",
                                       "--epoch", repr(epoch), "--fps", str(RATE))
        try:
            print(f"N={args.size}, f16 height + displacement + normal, {RATE:g} Hz asked, {os.cpu_count()} cores")
            print("| subscribers | service ticks/s | frames/s per subscriber (min / median) | latency p50, ms "
                  "| service CPU, cores | clients' CPU, cores |")
            print("| ---: | ---: | ---: | ---: | ---: | ---: |")
            for count in counts:
                print(fan_out(service, epoch, count, args.seconds), flush=True)
        finally:
            service.stop()


if __name__ == "__main__":
    main()
