"""The WebSocket stream: consecutive frames with the documented header, the union rule, slow clients."""

import json
import socket
from concurrent.futures import ThreadPoolExecutor

import numpy as np
from helpers import wait_until
from websockets.sync.client import connect
from whitecap_client import Stream, StreamFrame


def test_a_subscriber_gets_consecutive_frames_with_the_advertised_header(start_service, device):
    service = start_service(device, "--size", "32")
    with Stream(service.ws_url, ["height", "normal"], rate=20) as stream, service.client() as client:
        assert stream.hello["type"] == "hello" and stream.hello["size"] == 32 and stream.hello["protocol"] == 1
        frames = list(stream.frames(8))
        assert stream.events[0]["type"] == "subscribed" and stream.events[0]["channels"] == ["height", "normal"]
        indices = [f.frame for f in frames]
        assert np.all(np.diff(indices) == 1), indices
        assert np.all(np.diff([f.t for f in frames]) > 0)
        for frame in frames:
            assert set(frame.arrays) == {("height", 0), ("normal", 0)} and frame.lod == 0
            assert frame.arrays["height", 0].shape == (32, 32) and frame.arrays["normal", 0].shape == (32, 32, 3)
            assert frame.arrays["height", 0].dtype == np.float32
        last = frames[-1]
        tile = client.tile("height", t=last.t).array
        scale = float(np.abs(tile).max())
        np.testing.assert_allclose(last.arrays["height", 0], tile, atol=1e-5 * scale)


def test_two_subscribers_get_what_they_asked_and_the_engine_computes_only_the_union(start_service, device):
    service = start_service(device, "--size", "32", "--cascades", "2")
    with (Stream(service.ws_url, ["height"], cascades=[0], rate=20) as a,
          Stream(service.ws_url, ["normal"], cascades=[1], lod=1, dtype="f16", rate=10) as b,
          service.client() as client):
        frame_a, frame_b = next(a.frames(3)), next(b.frames(3))
        assert set(frame_a.arrays) == {("height", 0)}
        assert set(frame_b.arrays) == {("normal", 1)} and frame_b.lod == 1
        assert frame_b.arrays["normal", 1].shape == (16, 16, 3) and frame_b.arrays["normal", 1].dtype == np.float16
        list(a.frames(3))
        list(b.frames(2))
        stats = client.stats()
        assert stats["latest"]["outputs"] == {"0": ["height"], "1": ["normal"]}
        assert set(stats["compute"]["outputs"]) == {"0:height", "1:normal"}, stats["compute"]
        assert stats["tick_rate"] == 20.0
        rates = {s["id"]: s["rate"] for s in stats["subscribers"]}
        assert sorted(rates.values()) == [10.0, 20.0]


def test_a_resubscription_changes_what_arrives(start_service, device):
    service = start_service(device, "--size", "32")
    with Stream(service.ws_url, ["height"], rate=20) as stream:
        list(stream.frames(1))
        stream.subscribe(["foam", "jacobian"], lod=2)
        frame = wait_until(lambda: _next_with(stream, ("foam", 0)), 30, "a foam frame")
        assert set(frame.arrays) == {("jacobian", 0), ("foam", 0)} and frame.arrays["foam", 0].shape == (8, 8)
        assert 0.0 <= frame.arrays["foam", 0].min() and frame.arrays["foam", 0].max() <= 1.0


def _next_with(stream: Stream, key: tuple) -> StreamFrame | None:
    item = stream.recv()
    return item if isinstance(item, StreamFrame) and key in item.arrays else None


def test_a_stalled_client_loses_frames_not_memory_and_never_slows_the_others(start_service, device):
    service = start_service(device, "--size", "128", "--max-rate", "20")
    subscribe = {"type": "subscribe", "channels": ["displacement", "normal"], "rate": 20}
    stalled_socket = socket.socket()
    stalled_socket.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
    stalled_socket.connect(("127.0.0.1", service.port))
    with (connect(service.ws_url, sock=stalled_socket, max_queue=1, open_timeout=30, close_timeout=0.5) as stalled,
          Stream(service.ws_url, ["height"], rate=20) as fast, service.client() as client):
        stalled.recv(30)
        stalled.send(json.dumps(subscribe))  # and never reads again

        def stalled_stats() -> dict | None:
            subscribers = client.stats()["subscribers"]
            slow = [s for s in subscribers if s["channels"] == ["displacement", "normal"]]
            return slow[0] if slow and slow[0]["dropped"] >= 10 else None

        received = [f.frame for f in fast.frames(5)]
        slow = wait_until(stalled_stats, 60, "the stalled subscriber to drop frames")
        received += [f.frame for f in fast.frames(20)]
        assert slow["pending"] <= 2  # one control text at most and one frame: never a queue
        gaps = np.diff(received)
        assert np.mean(gaps == 1) >= 0.8, received  # the fast one kept up: consecutive frames


def test_the_event_loop_answers_while_the_worker_computes(start_service, device):
    """Archive tiles wait on the worker, busy with a live stream too; a stats answer that counts one of
    them pending was given while it computed (an event loop blocked by the computation never could)."""
    service = start_service(device, "--size", "256", "--cascades", "2")
    with (Stream(service.ws_url, ["height", "displacement", "normal", "jacobian", "foam"], rate=30) as stream,
          service.client() as client, service.client() as archive, ThreadPoolExecutor(1) as pool):
        list(stream.frames(2))
        tiles = pool.submit(lambda: [archive.tile_response("height", t=t + 1.0).status_code for t in range(8)])
        pending = []
        while not tiles.done():
            pending.append(client.stats()["pending"])
        assert tiles.result() == [200] * 8
    assert max(pending) >= 1, pending


def test_half_float_subscribers_alone_get_the_engines_half_floats_with_the_bits_the_host_would_round(
        start_service, device):
    """Where every consumer takes f16 at lod 0 the engine rounds to half itself; a float32 subscriber
    beside them brings back the float32 frame, rounded on the host: the same bits either way."""
    service = start_service(device, "--size", "32", "--cascades", "2")
    channels = ["height", "displacement", "normal", "jacobian", "foam"]
    with service.client() as client:
        client.set_clock(t=321.0, paused=True)
        with Stream(service.ws_url, channels, dtype="f16", rate=20) as alone:
            engine_half = next(alone.frames(1))
        counts = client.stats()["compute"]
        assert counts["live_half_frames"] >= 1
        client.set_clock(t=321.0, paused=True)  # a new clock version: the next frame is computed again
        with Stream(service.ws_url, ["height"], rate=20) as full:
            next(full.frames(1))  # a float32 consumer is there before the half-float one
            with Stream(service.ws_url, channels, dtype="f16", rate=20) as half:
                host_half = next(half.frames(1))
        after = client.stats()["compute"]
        assert after["live_frames"] > counts["live_frames"] and after["live_half_frames"] == counts["live_half_frames"]
    assert engine_half.t == host_half.t == 321.0 and set(engine_half.arrays) == set(host_half.arrays)
    for key, array in engine_half.arrays.items():
        assert array.dtype == np.float16 and np.array_equal(array.view(np.uint16), host_half.arrays[key].view(np.uint16)), key
