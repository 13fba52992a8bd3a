"""Archive work does not starve the live stream: with four clients fetching foam tiles at fresh times,
a 30 Hz subscriber keeps at least 90 % of its rate (it fell to 12 fps when both shared one thread)."""

import itertools
import threading

import httpx
import pytest

from helpers import wait_until
from service_attacks import frames_within, next_frame, serving, subscribed

pytestmark = [pytest.mark.stress, pytest.mark.alone]  # a rate measured: not beside another test
RATE = 30.0
SECONDS = 4.0
CLIENTS = 4


def test_foam_tiles_at_fresh_times_leave_the_stream_its_rate(tmp_path, device):
    with serving(tmp_path, device, "--size", "128") as service:
        fresh = itertools.count(1)
        stop = threading.Event()
        fetched: list[int] = []

        def fetch() -> None:
            with httpx.Client(base_url=service.url, timeout=60) as http:
                while not stop.is_set():
                    answer = http.get("/v1/tiles/foam", params={"t": 17.0 * next(fresh)})
                    fetched.append(answer.status_code)

        with subscribed(service, rate=RATE) as ws:
            next_frame(ws)
            frames_within(ws, 1.0)  # warm
            clients = [threading.Thread(target=fetch) for _ in range(CLIENTS)]
            for client in clients:
                client.start()
            try:
                wait_until(lambda: len(fetched) >= CLIENTS, 60, "the archive under load")
                before = len(fetched)
                arrivals = frames_within(ws, SECONDS)
                under_load = len(fetched) - before
            finally:
                stop.set()
                for client in clients:
                    client.join(60)
    gaps = [b - a for a, b in zip(arrivals, arrivals[1:])]
    assert set(fetched) == {200} and under_load >= CLIENTS  # the archive kept working meanwhile
    assert len(arrivals) >= 0.9 * RATE * SECONDS, (len(arrivals), max(gaps, default=None), under_load)
