"""Stream rates cannot stall the live loop: a tiny, zero or mistyped rate is refused; the slowest
allowed subscriber neither delays its own first frame nor anyone else's, nor "now" tiles."""

import json

import httpx
import pytest
from websockets.exceptions import ConnectionClosed

from whitecap.server.stream import MIN_RATE

from service_attacks import frames_within, next_frame, serving, subscribed

pytestmark = [pytest.mark.stress, pytest.mark.alone]  # rates measured: not beside another test
SIZE = ("--size", "32")


@pytest.fixture
def service_on(tmp_path, device):
    with serving(tmp_path, device, *SIZE, "--max-pending", "4") as running:
        yield running


def refusal(service, rate: object) -> tuple[dict, int]:
    with subscribed(service, rate=rate) as ws:
        error = json.loads(ws.recv(10))
        with pytest.raises(ConnectionClosed) as closed:
            ws.recv(10)
    return error, closed.value.rcvd.code


def test_a_rate_outside_the_range_or_not_a_number_is_refused(service_on):
    for rate in (1e-300, 0, -1, MIN_RATE / 2, False, "30", None, 1e6):
        error, code = refusal(service_on, rate)
        assert error["type"] == "error" and error["field"] == "message.rate" and code == 4422, (rate, error)
    assert httpx.get(service_on.url + "/v1/health").json()["status"] == "ok"


def test_the_slowest_subscriber_gets_its_first_frame_at_once_and_stalls_nobody(service_on):
    url = service_on.url
    with subscribed(service_on, rate=30) as warm:
        next_frame(warm)  # the kernels built
    with subscribed(service_on, rate=MIN_RATE) as slow:
        assert next_frame(slow) < 2.0  # it waited a whole period (10 s at 0.1 Hz) before
        for _ in range(50):  # more than --max-pending: no "now" request keeps a slot
            assert httpx.get(url + "/v1/tiles/height", timeout=15).status_code == 200
        with subscribed(service_on, rate=30) as fast:
            arrivals = frames_within(fast, 3.0)
        health = httpx.get(url + "/v1/health").json()
    assert len(arrivals) >= 0.9 * 30 * 2.5, len(arrivals)  # 0 frames before
    assert health["status"] == "ok" and health["loop"]["errors"] == 0, health


def test_a_changed_rate_takes_effect_at_the_next_tick(service_on):
    with subscribed(service_on, rate=MIN_RATE) as ws:
        next_frame(ws)
        ws.send(json.dumps({"type": "subscribe", "channels": ["height"], "rate": 0.1}))
        assert next_frame(ws) < 2.0


def test_health_counts_the_ticks_of_the_last_second(service_on):
    idle = httpx.get(service_on.url + "/v1/health").json()
    assert idle["status"] == "ok" and idle["loop"]["tick_rate"] == 0.0
    with subscribed(service_on, rate=20) as ws:
        next_frame(ws)
        frames_within(ws, 1.5)
        busy = httpx.get(service_on.url + "/v1/health").json()
    assert busy["status"] == "ok" and 10 <= busy["loop"]["ticks_last_second"] <= 25, busy
    assert busy["loop"]["last_tick_age"] < 1.0 and busy["loop"]["last_error"] is None
