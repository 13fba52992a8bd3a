"""Tiles: one channel of one cascade, cut to a periodic sub-region, box-downsampled by 2^lod, encoded."""

import hashlib
import io
import json
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
import OpenEXR
from pydantic import BaseModel, ConfigDict, Field

from whitecap.errors import WhitecapError
from whitecap.server.inputs import SimTime
from whitecap.server.png import png16, quantise

Format = Literal["raw", "npy", "exr", "png"]
MEDIA = {"raw": "application/octet-stream", "npy": "application/x-npy", "exr": "image/x-exr", "png": "image/png"}
NUMPY = {"f32": "<f4", "f16": "<f2"}
EXR_CHANNELS = {1: ("Y",), 3: ("R", "G", "B")}
# Fixed preview ranges so that previews of one sea at different t share one mapping; None: +-2 Hs.
PREVIEW_RANGE: dict[str, tuple[float, float] | None] = {
    "height": None, "displacement": None, "normal": (-1.0, 1.0), "jacobian": (-1.0, 3.0), "foam": (0.0, 1.0),
}


class TileParams(BaseModel):
    model_config = ConfigDict(extra="forbid")

    t: SimTime | None = None
    format: Format = "raw"
    dtype: Literal["f32", "f16"] = Field("f32", description="raw, npy and exr sample type (png is 16-bit)")
    lod: int = Field(0, ge=0, le=12, description="downsample by 2^lod (box filter)")
    x: int = Field(0, ge=0, description="first column, samples of the cascade's grid (wraps)")
    y: int = Field(0, ge=0, description="first row (wraps)")
    w: int | None = Field(None, ge=1, description="columns before lod; default N")
    h: int | None = Field(None, ge=1, description="rows before lod; default N")
    cascade: int = Field(0, ge=0, le=3)
    config: str | None = Field(None, max_length=64, description="expected config_id of /v1/info")


@dataclass(frozen=True)
class Region:
    x: int
    y: int
    w: int
    h: int
    lod: int

    @property
    def factor(self) -> int:
        return 1 << self.lod

    @property
    def shape(self) -> tuple[int, int]:
        return self.h // self.factor, self.w // self.factor


def resolve_region(params: TileParams, size: int, cascades: int, max_samples: int) -> Region:
    """Check the region against the grid and the limits; every failure names its query field."""
    if params.cascade >= cascades:
        raise WhitecapError("query.cascade",
                          f"must be below the {cascades} cascade(s) of this ocean, got {params.cascade}")
    w, h = params.w or size, params.h or size
    for name, value in (("x", params.x), ("y", params.y)):
        if value >= size:
            raise WhitecapError(f"query.{name}", f"must be in [0, {size - 1}] (N = {size}), got {value}")
    for name, value in (("w", w), ("h", h)):
        if value > size:
            raise WhitecapError(f"query.{name}", f"must be in [1, {size}] (N = {size}), got {value}")
    factor = 1 << params.lod
    if factor > min(w, h):
        raise WhitecapError("query.lod", f"2^lod must not exceed the region's {w}x{h} samples, got lod={params.lod}")
    for name, value in (("w", w), ("h", h)):
        if value % factor:
            raise WhitecapError(f"query.{name}", f"must be a multiple of 2^lod = {factor}, got {value}")
    region = Region(params.x, params.y, w, h, params.lod)
    rows, cols = region.shape
    if rows * cols > max_samples:
        raise WhitecapError("query.w", f"a tile holds at most {max_samples} samples after lod, asked {rows}x{cols}",
                          status=413)
    return region


def cut(array: np.ndarray, region: Region, channel: str) -> np.ndarray:
    """The region of a periodic [iy, ix(, k)] tile, box-averaged by the lod factor, float32."""
    size = array.shape[0]
    rows = (region.y + np.arange(region.h)) % size
    cols = (region.x + np.arange(region.w)) % size
    tile = array[np.ix_(rows, cols)]
    f = region.factor
    if f > 1:
        tile = tile.reshape(region.h // f, f, region.w // f, f, *array.shape[2:]).mean(axis=(1, 3), dtype=np.float64)
        if channel == "normal":
            tile /= np.linalg.norm(tile, axis=-1, keepdims=True)
    return np.ascontiguousarray(tile, np.float32)


def preview_range(channel: str, hs: float) -> tuple[float, float]:
    fixed = PREVIEW_RANGE[channel]
    if fixed is not None:
        return fixed
    span = 2.0 * hs if hs > 0.0 else 1.0
    return -span, span


def encode(tile: np.ndarray, fmt: str, dtype: str, meta: dict[str, str], preview: tuple[float, float]) -> bytes:
    if fmt == "png":
        return png16(quantise(tile, *preview))
    typed = tile.astype(NUMPY[dtype])
    if fmt == "raw":
        return typed.tobytes()
    if fmt == "npy":
        out = io.BytesIO()
        np.save(out, typed, allow_pickle=False)
        return out.getvalue()
    return _exr(typed, meta)


def _exr(tile: np.ndarray, meta: dict[str, str]) -> bytes:
    planes = tile[..., None] if tile.ndim == 2 else tile
    names = EXR_CHANNELS[planes.shape[2]]
    channels = {name: np.ascontiguousarray(planes[..., i]) for i, name in enumerate(names)}
    # float32 ocean fields barely compress (1 %) and ZIP costs ~0.2 s at N = 512; half floats gain ~20 %.
    compression = OpenEXR.ZIP_COMPRESSION if tile.dtype == np.float16 else OpenEXR.NO_COMPRESSION
    header = {"compression": compression, "type": OpenEXR.scanlineimage,
              **{f"whitecap:{key}": value for key, value in meta.items()}}
    out = io.BytesIO()
    with OpenEXR.File(header, channels) as image:
        image.write(out)
    return out.getvalue()


def strong_etag(config_id: str, channel: str, t: float, params: TileParams, region: Region) -> str:
    """A pure function of everything that decides the bytes, so replicas agree."""
    key: dict[str, Any] = {
        "config": config_id, "channel": channel, "t": float(t).hex(), "format": params.format,
        "dtype": "u16" if params.format == "png" else params.dtype, "cascade": params.cascade,
        "region": [region.x, region.y, region.w, region.h, region.lod],
    }
    return '"' + hashlib.sha256(json.dumps(key, sort_keys=True).encode()).hexdigest()[:40] + '"'


def etag_matches(header: str | None, etag: str) -> bool:
    if not header:
        return False
    return header.strip() == "*" or etag in (part.strip().removeprefix("W/") for part in header.split(","))
