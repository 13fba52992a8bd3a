"""The WebSocket protocol (clients/PROTOCOL.md): subscriptions, the binary frame message, and the
latest-wins mailbox that keeps a slow client from queueing frames or slowing anyone else."""

import asyncio
import json
import struct
from collections import deque
from dataclasses import dataclass
from typing import Annotated, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, field_validator

from whitecap.ocean import Frame
from whitecap.schema import (CHANNELS, STREAM_ALIGN, STREAM_DTYPES, STREAM_ENTRY, STREAM_HEADER, STREAM_MAGIC,
                             cascade_entries, struct_format)
from whitecap.server.tiles import NUMPY, Region, cut
from whitecap.settings import OUTPUTS, Output

MAGIC = STREAM_MAGIC
FRAME_HEADER = struct.Struct(struct_format(STREAM_HEADER))
ENTRY = struct.Struct(struct_format(STREAM_ENTRY))
DTYPE_CODES = STREAM_DTYPES
CONTROL_BACKLOG = 16
MIN_RATE = 1.0e-3  # Hz: one frame each 1000 s


class Subscription(BaseModel):
    """The client's subscribe message; send it again at any time to change what it receives."""

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True)  # from JSON text: arrays are tuples

    type: Literal["subscribe"]
    channels: tuple[Output, ...] = Field(min_length=1)
    cascades: tuple[Annotated[int, Field(ge=0, le=3)], ...] | None = Field(
        None, min_length=1, description="indices; omitted: all")
    lod: int = Field(0, ge=0, le=12)
    dtype: Literal["f32", "f16"] = "f32"
    rate: float = Field(30.0, ge=MIN_RATE, allow_inf_nan=False, description="most frames per second, Hz")

    @field_validator("channels")
    @classmethod
    def _ordered(cls, channels: tuple[str, ...]) -> tuple[str, ...]:
        return tuple(name for name in OUTPUTS if name in channels)

    @field_validator("cascades")
    @classmethod
    def _sorted(cls, cascades: tuple[int, ...] | None) -> tuple[int, ...] | None:
        return None if cascades is None else tuple(sorted(set(cascades)))


@dataclass(frozen=True)
class View:
    """What one message holds; subscribers with equal views share one encoding per frame."""

    channels: tuple[str, ...]
    cascades: tuple[int, ...]
    lod: int
    dtype: str

    @property
    def entries(self) -> tuple[tuple[int, str], ...]:
        """(cascade, channel) of each array a message holds: the foam of the whole surface in cascade 0's alone."""
        return cascade_entries(self.channels, self.cascades)

    @property
    def takes_half(self) -> bool:
        """Its samples are a half-float frame's own: f16 at full resolution (a lod averages float32 first)."""
        return self.dtype == "f16" and self.lod == 0

    @property
    def demand(self) -> dict[int, frozenset[str]]:
        """Every cascade the same outputs, so that they share one launch sequence (the engine's foam of the
        others is zeros it writes, cheaper than a second sequence)."""
        return {c: frozenset(self.channels) for c in self.cascades}


def _samples(array: np.ndarray, name: str, view: View) -> np.ndarray:
    if view.lod:
        array = cut(array, Region(0, 0, array.shape[1], array.shape[0], view.lod), name)
    return np.ascontiguousarray(array, NUMPY[view.dtype])


def encode_frame(frame: Frame, view: View) -> bytes:
    arrays = [(c, name, _samples(frame.fields[c][name], name, view)) for c, name in view.entries]
    header_bytes = FRAME_HEADER.size + ENTRY.size * len(arrays)
    parts, entries, at = [], [], header_bytes
    for cascade, name, array in arrays:
        rows, cols = array.shape[:2]
        entries.append(ENTRY.pack(OUTPUTS.index(name), cascade, CHANNELS[name], DTYPE_CODES[view.dtype],
                                  cols, rows, at, array.nbytes))
        pad = -array.nbytes % STREAM_ALIGN
        parts += [memoryview(array).cast("B"), b"\0" * pad]
        at += array.nbytes + pad
    head = FRAME_HEADER.pack(MAGIC, header_bytes, len(arrays), frame.index, frame.t, frame.sea_version, view.lod)
    return b"".join([head, *entries, *parts])


class Mailbox:
    """Control texts in order (bounded), plus one slot for the newest frame: a frame not yet sent
    when the next arrives is dropped and counted."""

    def __init__(self) -> None:
        self._texts: deque[str] = deque(maxlen=CONTROL_BACKLOG)
        self._frame: bytes | None = None
        self._ready = asyncio.Event()
        self.dropped = 0
        self.sent = 0

    def put_frame(self, message: bytes) -> None:
        if self._frame is not None:
            self.dropped += 1
        self._frame = message
        self._ready.set()

    def withdraw_frame(self) -> None:
        self._frame = None

    def put_text(self, message: dict) -> None:
        self._texts.append(json.dumps(message))
        self._ready.set()

    @property
    def pending(self) -> int:
        return len(self._texts) + (self._frame is not None)

    async def get(self) -> str | bytes:
        while not self.pending:
            self._ready.clear()
            await self._ready.wait()
        if self._texts:
            return self._texts.popleft()
        message, self._frame = self._frame, None
        self.sent += 1
        return message  # type: ignore[return-value]

