"""whitecap_client against a real service: the codes it reads come from what the service publishes, its
asyncio stream subscribes and decodes, and `whitecap render --service` through it draws the scene the
engine computes in-process."""

import asyncio

import numpy as np
from whitecap_client import AsyncStream, Client, Stream, StreamFrame

from whitecap import schema
from whitecap.config import load_config
from whitecap.ocean import Ocean
from whitecap.render.remote import scene_from_service
from whitecap.render.scene import CHANNELS, scene_from_ocean

T = 7.25


def test_the_hello_and_info_publish_the_schema_the_stream_is_read_with(shared_service):
    with shared_service.client() as client:
        info = client.info()
    with Stream(shared_service.ws_url, ["normal", "foam"], cascades=[0, 1], lod=1, dtype="f16", rate=20) as stream:
        frame = next(stream.frames(1))
    assert stream.hello["outputs"] == info["outputs"] == schema.published()
    assert stream.hello["wire"] == info["wire"] == schema.published_wire()
    assert stream.wire.channels == schema.OUTPUTS and dict(stream.wire.dtypes) == {0: "f32", 1: "f16"}
    assert {k: (a.shape, a.dtype.name) for k, a in frame.arrays.items()} == {  # foam: cascade 0's alone
        ("normal", 0): ((16, 16, 3), "float16"), ("foam", 0): ((16, 16), "float16"),
        ("normal", 1): ((16, 16, 3), "float16")}
    assert [o["name"] for o in info["outputs"] if o["first_cascade_only"]] == ["foam"]


def test_the_asyncio_stream_subscribes_and_decodes_frames(shared_service):
    async def first_frame() -> tuple[StreamFrame, list[dict]]:
        events = []
        async with AsyncStream(shared_service.ws_url, ["height", "displacement"], rate=20) as stream:
            while not isinstance(item := await stream.recv(timeout=30), StreamFrame):
                events.append(item)
            return item, events

    frame, events = asyncio.run(first_frame())
    assert events[0]["type"] == "subscribed" and events[0]["channels"] == ["height", "displacement"]
    assert {k: a.shape for k, a in frame.arrays.items()} == {
        ("height", 0): (32, 32), ("displacement", 0): (32, 32, 3), ("height", 1): (32, 32),
        ("displacement", 1): (32, 32, 3)}
    assert all(a.dtype == np.float32 and np.isfinite(a).all() for a in frame.arrays.values())
    assert np.array_equal(frame.arrays["height", 0], frame.arrays["displacement", 0][..., 2])


def test_the_service_scene_is_the_in_process_scene(shared_service, device, monkeypatch):
    with shared_service.client() as client:
        config = load_config(None, client.info()["config"])
    asked, tile = [], Client.tile

    def recorded(self, channel, **query):  # the real request, its channel and cascade noted
        asked.append((channel, query["cascade"]))
        return tile(self, channel, **query)

    monkeypatch.setattr(Client, "tile", recorded)
    remote = scene_from_service(shared_service.url, T)
    assert sorted(asked) == [("displacement", 0), ("displacement", 1), ("foam", 0), ("normal", 0), ("normal", 1)]
    with Ocean.from_settings(config.sea, config.ocean, device=device) as ocean:
        local = scene_from_ocean(ocean, T)
    assert (remote.t, remote.wind_speed, remote.wind_direction, remote.depth) == \
        (local.t, local.wind_speed, local.wind_direction, local.depth)
    assert len(remote.cascades) == len(local.cascades) == 2
    for got, want in zip(remote.cascades, local.cascades, strict=True):
        assert got.patch == want.patch
        for name in CHANNELS:
            a, b = getattr(got, name), getattr(want, name)
            assert a.shape == b.shape and a.dtype == np.float64
            np.testing.assert_allclose(a, b, rtol=0, atol=1e-5 * max(1.0, float(np.abs(b).max())), err_msg=name)
