"""python -m whitecap.bench.probe URL PERIOD: GET URL/v1/health every PERIOD seconds until standard input
closes, then print {"latencies": [s, ...], "failures": [...]} as one JSON line. A process of its own, so
that a load's clients (and their GIL) cannot delay the probe: what it measures is the service."""

import json
import sys
import threading
import time

import httpx


def probe(url: str, period: float, stop: threading.Event) -> dict:
    latencies: list[float] = []
    failures: list[str] = []
    with httpx.Client(base_url=url, timeout=5.0) as client:
        while not stop.is_set():
            start = time.perf_counter()
            try:
                status = client.get("/v1/health").status_code
                if status != 200:
                    failures.append(f"health answered {status}")
            except httpx.HTTPError as error:
                failures.append(f"health: {type(error).__name__}")
            latencies.append(time.perf_counter() - start)
            stop.wait(period)
    return {"latencies": latencies, "failures": failures}


def main(argv: list[str] | None = None) -> int:
    url, period = (argv if argv is not None else sys.argv[1:])[:2]
    stop = threading.Event()
    threading.Thread(target=lambda: (sys.stdin.read(), stop.set()), daemon=True).start()
    print(json.dumps(probe(url, float(period), stop)), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
