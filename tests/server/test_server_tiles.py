"""Tiles against Ocean.frame, every format and region, and ETags that two processes agree on."""

import io
import struct
import zlib

import numpy as np
import OpenEXR
import pytest
from service_process import SEA

from whitecap.config import load_config
from whitecap.ocean import Ocean
from whitecap.schema import cascade_outputs
from whitecap.settings import OUTPUTS

SHARED = ("--size", "32", "--cascades", "2", "--patch", "400")


def engine(device: str) -> Ocean:
    config = load_config(None, {"sea": {"spectrum": "jonswap", "wind_speed": 12.0, "fetch": 1e5},
                                "ocean": {"size": 32, "cascades": 2, "patch": 400.0}})
    return Ocean.from_settings(config.sea, config.ocean, device=device)


def decode_png16(data: bytes) -> np.ndarray:
    """Enough of PNG to read what the service writes: 16-bit grey or RGB, filter 0 rows."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    at, chunks = 8, {}
    while at < len(data):
        (length,) = struct.unpack(">I", data[at:at + 4])
        tag, body = data[at + 4:at + 8], data[at + 8:at + 8 + length]
        assert struct.unpack(">I", data[at + 8 + length:at + 12 + length])[0] == zlib.crc32(tag + body)
        chunks[tag] = chunks.get(tag, b"") + body
        at += 12 + length
    width, height, depth, colour = struct.unpack(">IIBB", chunks[b"IHDR"][:10])
    assert depth == 16
    channels = {0: 1, 2: 3}[colour]
    rows = np.frombuffer(zlib.decompress(chunks[b"IDAT"]), np.uint8).reshape(height, 1 + width * channels * 2)
    assert not rows[:, 0].any()
    image = rows[:, 1:].copy().view(">u2").astype(np.uint16)
    return image.reshape(height, width) if channels == 1 else image.reshape(height, width, 3)


@pytest.mark.parametrize("channel", OUTPUTS)
def test_tiles_are_the_bits_of_ocean_frame(shared_service, device, channel):
    t = 7.25
    with engine(device) as ocean, shared_service.client() as client:
        for cascade in (c for c in (0, 1) if cascade_outputs((channel,), c)):  # foam: cascade 0's alone
            expected = ocean.frame(t, (channel,), cascades=(cascade,)).cascade(cascade)[channel]
            tile = client.tile(channel, t=t, cascade=cascade)
            assert tile.t == t and tile.frame == -1
            assert tile.array.dtype == np.float32 and tile.array.shape == expected.shape
            assert np.array_equal(tile.array, expected), f"{channel} cascade {cascade}"
            assert np.isfinite(tile.array).all()


def test_every_format_holds_the_same_tile(shared_service):
    with shared_service.client() as client:
        raw = client.tile("displacement", t=3.0).array
        npy = np.load(io.BytesIO(client.tile_response("displacement", t=3.0, format="npy").content))
        assert npy.dtype == np.dtype("<f4") and np.array_equal(npy, raw)
        half = client.tile("displacement", t=3.0, dtype="f16")
        assert half.array.dtype == np.float16 and np.array_equal(half.array, raw.astype(np.float16))
        exr = client.tile_response("displacement", t=3.0, format="exr")
        assert exr.headers["content-type"] == "image/x-exr"
        with OpenEXR.File(io.BytesIO(exr.content)) as image:
            pixels = image.channels()["RGB"].pixels
            assert image.header()["whitecap:channel"] == "displacement"
        assert np.array_equal(pixels, raw)
        png = client.tile_response("displacement", t=3.0, format="png")
        lo, hi = (float(v) for v in png.headers["x-whitecap-range"].split(","))
        assert png.headers["x-whitecap-dtype"] == "u16" and lo < 0.0 < hi
        decoded = decode_png16(png.content).astype(float)
        np.testing.assert_allclose(lo + decoded / 65535.0 * (hi - lo), np.clip(raw, lo, hi), atol=(hi - lo) / 65535)


def test_regions_wrap_and_lod_box_filters(shared_service):
    with shared_service.client() as client:
        full = client.tile("height", t=1.0).array
        tile = client.tile("height", t=1.0, x=28, y=5, w=8, h=16, lod=1)
        wrapped = np.roll(full, (-5, -28), axis=(0, 1))[:16, :8]
        expected = wrapped.reshape(8, 2, 4, 2).mean(axis=(1, 3))
        np.testing.assert_allclose(tile.array, expected, rtol=1e-6, atol=1e-7)
        spacing = 400.0 / 32
        assert tile.headers["x-whitecap-shape"] == "8,4" and tile.headers["x-whitecap-region"] == "28,5,8,16"
        assert float(tile.headers["x-whitecap-spacing"]) == pytest.approx(2 * spacing)
        origin = [float(v) for v in tile.headers["x-whitecap-origin"].split(",")]
        assert origin == pytest.approx([28.5 * spacing, 5.5 * spacing])
        normals = client.tile("normal", t=1.0, lod=2).array
        np.testing.assert_allclose(np.linalg.norm(normals, axis=-1), 1.0, rtol=1e-5)


def test_now_tiles_carry_the_live_frame_and_are_not_cached(shared_service):
    with shared_service.client() as client:
        response = client.tile_response("height", format="raw")
        assert response.headers["cache-control"] == "no-store" and "etag" not in response.headers
        assert int(response.headers["x-whitecap-frame"]) >= 0
        t = float(response.headers["x-whitecap-t"])
        assert abs(client.clock()["t"] - t) < 5.0


def test_etags_and_bytes_agree_across_two_processes(shared_service, start_service, device):
    other = start_service(device, *SHARED, sea=SEA)
    queries = [("height", {"t": 4.5}), ("foam", {"t": 12.0, "format": "exr", "dtype": "f16"}),
               ("normal", {"t": 0.5, "format": "png", "lod": 1}), ("displacement", {"t": 2.0, "format": "npy",
                                                                                    "cascade": 1, "x": 3, "w": 16})]
    with shared_service.client() as a, other.client() as b:
        assert a.info()["config_id"] == b.info()["config_id"]
        for channel, params in queries:
            ra, rb = a.tile_response(channel, **params), b.tile_response(channel, **params)
            assert ra.headers["etag"] == rb.headers["etag"] and ra.headers["etag"].startswith('"')
            assert ra.content == rb.content, (channel, params)
            assert "immutable" in ra.headers["cache-control"]
            again = a.http.get(f"/v1/tiles/{channel}", params=params, headers={"If-None-Match": ra.headers["etag"]})
            assert again.status_code == 304 and again.content == b""
        assert a.tile_response("height", t=4.5).headers["etag"] != a.tile_response("height", t=4.75).headers["etag"]
