"""The shared clock (set t, pause, resume, rate) and sea-state changes that every consumer learns of."""

import time
from collections.abc import Callable

import numpy as np
import pytest
from whitecap_client import Stream, StreamFrame, WhitecapError


def test_pause_set_t_and_rate(start_service, device):
    service = start_service(device, "--size", "32")
    with service.client() as client:
        state = client.set_clock(t=100.0, paused=True)
        assert state["t"] == 100.0 and state["paused"] is True
        assert client.clock()["t"] == 100.0
        now = client.tile_response("height")
        assert float(now.headers["x-whitecap-t"]) == 100.0 and int(now.headers["x-whitecap-frame"]) >= 0
        assert now.content == client.tile_response("height", t=100.0).content  # live and archive agree at rest
        client.set_clock(paused=False, rate=2.0)
        first = last = bracketed(client.clock)
        while last[1]["t"] < first[1]["t"] + 1.0:
            assert last[2] - first[0] < 10.0, "the clock does not run"
            last = bracketed(client.clock)
        # the service read its clock inside each request: the wall time between its two readings lies
        # between the client's inner and outer intervals, so the rate bounds the advance exactly
        advance = last[1]["t"] - first[1]["t"]
        assert last[1]["rate"] == 2.0
        assert 2.0 * (last[0] - first[2]) <= advance <= 2.0 * (last[2] - first[0]), (first, last)


def bracketed(read: Callable[[], dict]) -> tuple[float, dict, float]:
    """(monotonic time before, read(), monotonic time after): the service, a process on this machine,
    reads the same monotonic clock."""
    before = time.monotonic()
    value = read()
    return before, value, time.monotonic()


def test_a_paused_stream_shows_the_paused_time(start_service, device):
    service = start_service(device, "--size", "32")
    with service.client() as client, Stream(service.ws_url, ["height"], rate=20) as stream:
        client.set_clock(t=42.0, paused=True)
        frame = next(f for f in stream.frames(100) if f.t == 42.0)
        stream.subscribe(["height", "foam"], rate=20)
        again = next(f for f in stream.frames(100) if ("foam", 0) in f.arrays)
        assert again.t == 42.0 and again.frame > frame.frame  # new demand while paused: one new frame
        np.testing.assert_allclose(again.arrays["height", 0], frame.arrays["height", 0], atol=1e-5)


def test_a_sea_change_reaches_every_consumer(start_service, device):
    service = start_service(device, "--size", "32", "--token", "tok")
    with service.client("tok") as client, Stream(service.ws_url, ["height"], rate=20) as stream:
        before = client.sea()
        old_id, old_etag = before["config_id"], client.tile_response("height", t=3.0).headers["etag"]
        assert before["version"] == 0 and before["report"]["hs_spectrum"] > 0.0
        list(stream.frames(1))
        after = client.set_sea({"spectrum": "jonswap", "hs": 2.0, "tp": 8.0})
        assert after["version"] == 1 and after["config_id"] != old_id
        assert after["report"]["hs_spectrum"] == pytest.approx(2.0, rel=1e-6)
        assert after["sea"]["hs"] == 2.0 and client.sea() == after
        while not any(e.get("type") == "sea" for e in stream.events):
            item = stream.recv()
            if isinstance(item, StreamFrame):
                assert item.sea_version == 0  # the notice comes before the first frame of the new sea
            else:
                stream.events.append(item)
        notice = next(e for e in stream.events if e.get("type") == "sea")
        assert notice["version"] == 1 and notice["config_id"] == after["config_id"]
        assert next(stream.frames(1)).sea_version == 1
        assert client.tile_response("height", t=3.0).headers["etag"] != old_etag
        with pytest.raises(WhitecapError) as stale:
            client.tile("height", t=3.0, config=old_id)
        assert stale.value.status == 409 and stale.value.field == "query.config"
        assert client.info()["sea_version"] == 1
