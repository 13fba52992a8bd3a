"""Programs the shm tests run in their own processes, printing one JSON line each.

    python shm_programs.py read NAME FRAMES       Python reader: FRAMES new frames of a running service
    python shm_programs.py stress NAME READS      READS reads of the newest frame, each checked
    python shm_programs.py write NAME SECONDS     a fast writer of synthetic frames (every value = frame index)
                                                  until SIGTERM or SECONDS
"""

import json
import signal
import sys
import time

import numpy as np
from whitecap_client import ShmReader

STRESS_SIZE = 32
STRESS_CHANNELS = ("height", "displacement", "normal")


def read(name: str, frames: int) -> dict:
    with ShmReader(name) as ring:
        seen, last = [], -1
        for _ in range(frames):
            frame = ring.wait(last, timeout=30.0)
            seen.append({"frame": frame.frame, "t": frame.t, "ok": frame.verify(), "retries": frame.retries})
            last = frame.frame
        return {"size": ring.size, "cascades": ring.cascade_count, "patches": ring.patches,
                "channels": sorted({(n, c) for n, c, *_ in ring.entries}), "frames": seen,
                "last_height": frame.arrays["height", 0].tolist()}


def stress(name: str, reads: int) -> dict:
    torn = retries = 0
    distinct: set[int] = set()
    with ShmReader(name) as ring:
        ring.wait(timeout=30.0)
        start = time.perf_counter()
        for _ in range(reads):
            frame = ring.read()
            assert frame is not None
            retries += frame.retries
            values = np.frombuffer(frame.payload, "<f4")
            expected = np.float32(frame.frame % (1 << 24))
            if not frame.verify() or not all(np.all(a == expected) for a in frame.arrays.values()) or \
                    not np.all(values[values != 0] == expected):
                torn += 1
            distinct.add(frame.frame)
        seconds = time.perf_counter() - start
    return {"reads": reads, "torn": torn, "retries": retries, "distinct": len(distinct),
            "us_per_read": 1e6 * seconds / reads}


def write(name: str, seconds: float) -> dict:
    from whitecap.server.ring import RingGeometry, ShmRing

    ring = ShmRing(name, RingGeometry(STRESS_SIZE, (100.0,), STRESS_CHANNELS, slots=2))
    shapes = {"height": (STRESS_SIZE, STRESS_SIZE), "displacement": (STRESS_SIZE, STRESS_SIZE, 3),
              "normal": (STRESS_SIZE, STRESS_SIZE, 3)}
    stopped: list[int] = []
    signal.signal(signal.SIGTERM, lambda number, _: stopped.append(number))
    print(json.dumps({"ready": True}), flush=True)
    deadline, index = time.monotonic() + seconds, 0
    try:
        while time.monotonic() < deadline and not stopped:
            value = np.float32(index % (1 << 24))
            ring.publish(index, index / 60.0, 0, {(0, c): np.full(shapes[c], value, np.float32) for c in shapes})
            index += 1
    finally:
        ring.close()
    return {"written": index}


if __name__ == "__main__":
    mode, ring_name, amount = sys.argv[1], sys.argv[2], sys.argv[3]
    programs = {"read": lambda: read(ring_name, int(amount)), "stress": lambda: stress(ring_name, int(amount)),
                "write": lambda: write(ring_name, float(amount))}
    print(json.dumps(programs[mode]()), flush=True)
