"""The shared-memory ring of clients/SHM.md: each live frame goes into the next of S slots under a
per-slot seqlock, then the header's `published` count moves on. The writer never waits for readers.

NOTE: the stores below are plain numpy stores issued in program order from separate C calls; that
is enough on x86 (TSO). clients/c/whitecap_shm.h pairs them with acquire fences on the reader side.
"""

import os
import time
import zlib
from collections.abc import Mapping
from dataclasses import dataclass
from multiprocessing import shared_memory

import numpy as np

from whitecap import schema
from whitecap.schema import CHANNELS

MAGIC = schema.SHM_MAGIC
VERSION = schema.SHM_VERSION
DTYPE_F32 = schema.SHM_DTYPES["f32"]
FLAG_CLOSED = schema.SHM_FLAGS["closed"]
PAGE = 4096
ALIGN = 64


def _numpy_type(field: schema.WireField) -> str | tuple[str, tuple[int, ...]]:
    """A wire field's type as a numpy one: char[8] is S8, f64[4] is four <f8."""
    if field.base == "char":
        return f"S{field.count}"
    scalar = "<" + schema.WIRE_TYPES[field.base]
    return (scalar, field.shape) if field.shape else scalar


def _dtype(layout: schema.Layout) -> np.dtype:
    """A schema layout as a numpy record at the same offsets; padding stays in the itemsize only."""
    kept = [field for field in schema.fields(layout) if not field.padding]
    return np.dtype({"names": [field.name for field in kept], "formats": [_numpy_type(field) for field in kept],
                     "offsets": [field.offset for field in kept], "itemsize": schema.size(layout)})


HEADER = _dtype(schema.SHM_HEADER)
ENTRY = _dtype(schema.SHM_ENTRY)
SLOT = _dtype(schema.SHM_SLOT)


def _align(n: int, to: int) -> int:
    return -(-n // to) * to


@dataclass(frozen=True)
class RingGeometry:
    size: int
    patches: tuple[float, ...]
    channels: tuple[str, ...]
    slots: int

    def keys(self) -> tuple[tuple[int, str], ...]:
        """(cascade, channel) of every array a slot holds: foam, the whole surface's, in cascade 0's alone."""
        return schema.cascade_entries(self.channels, range(len(self.patches)))

    def entries(self) -> np.ndarray:
        keys = self.keys()
        table = np.zeros(len(keys), ENTRY)
        at = SLOT.itemsize
        for row, (cascade, name) in zip(table, keys):
            nbytes = self.size * self.size * CHANNELS[name] * 4
            row["name"], row["cascade"], row["components"] = name.encode(), cascade, CHANNELS[name]
            row["dtype"], row["offset"], row["nbytes"] = DTYPE_F32, at, nbytes
            at = _align(at + nbytes, ALIGN)
        return table

    @property
    def slot_bytes(self) -> int:
        entries = self.entries()
        return _align(int(entries["offset"][-1] + entries["nbytes"][-1]), ALIGN)

    @property
    def header_bytes(self) -> int:
        return _align(HEADER.itemsize + ENTRY.itemsize * len(self.entries()), PAGE)

    @property
    def total_bytes(self) -> int:
        return self.header_bytes + self.slots * self.slot_bytes


class ShmRing:
    """Owner and only writer of one POSIX shared-memory ring; unlinks it on close."""

    def __init__(self, name: str, geometry: RingGeometry) -> None:
        if len(geometry.patches) > 4:
            raise ValueError("shm: the ring holds at most 4 cascades")
        self.name, self.geometry = name, geometry
        self._shm = shared_memory.SharedMemory(name=name, create=True, size=geometry.total_bytes)
        self.entries = geometry.entries()
        self.published = 0
        try:
            self._lay_out()
        except BaseException:
            self._release()
            raise

    def _lay_out(self) -> None:
        geometry, buf = self.geometry, self._shm.buf
        self.header = np.frombuffer(buf, HEADER, 1)
        np.frombuffer(buf, ENTRY, len(self.entries), HEADER.itemsize)[:] = self.entries
        self._slots = [np.frombuffer(buf, SLOT, 1, self._slot_offset(s)) for s in range(geometry.slots)]
        self._payloads = [self._views(s) for s in range(geometry.slots)]
        h = self.header
        h["version"], h["header_bytes"], h["slot_count"] = VERSION, geometry.header_bytes, geometry.slots
        h["entry_count"], h["size"], h["cascade_count"] = len(self.entries), geometry.size, len(geometry.patches)
        h["slot_bytes"], h["published"], h["sea_version"], h["flags"] = geometry.slot_bytes, 0, 0, 0
        h["patches"][0, : len(geometry.patches)] = geometry.patches
        h["writer_pid"] = os.getpid()
        h["magic"] = MAGIC  # last: a reader that sees the magic sees a complete header

    def _slot_offset(self, slot: int) -> int:
        return self.geometry.header_bytes + slot * self.geometry.slot_bytes

    def _views(self, slot: int) -> dict[tuple[int, str], np.ndarray]:
        n, base, views = self.geometry.size, self._slot_offset(slot), {}
        for e in self.entries:
            shape = (n, n) if e["components"] == 1 else (n, n, int(e["components"]))
            count = int(e["nbytes"]) // 4
            views[int(e["cascade"]), e["name"].decode()] = np.frombuffer(
                self._shm.buf, "<f4", count, base + int(e["offset"])).reshape(shape)
        return views

    def payload(self, slot: int) -> memoryview:
        base = self._slot_offset(slot)
        return self._shm.buf[base + SLOT.itemsize: base + self.geometry.slot_bytes]

    def publish(self, frame: int, t: float, sea_version: int, arrays: Mapping[tuple[int, str], np.ndarray]) -> None:
        """Write one frame into the next slot. arrays: (cascade, channel) -> float32 [iy, ix(, k)]."""
        slot = self.published % self.geometry.slots
        record = self._slots[slot]
        seq = int(record["seq"][0])
        record["seq"] = seq + 1  # odd: being written
        record["frame"], record["t"], record["sea_version"] = frame, t, sea_version
        record["wall_time"] = time.time()
        for key, view in self._payloads[slot].items():
            np.copyto(view, arrays[key], casting="same_kind")
        with self.payload(slot) as payload:
            record["checksum"] = zlib.crc32(payload)
        record["seq"] = seq + 2  # even: stable
        self.published += 1
        self.header["sea_version"] = sea_version
        self.header["published"] = self.published

    def close(self) -> None:
        self.header["flags"] = int(self.header["flags"][0]) | FLAG_CLOSED
        self._release()

    def _release(self) -> None:
        """Drop every view into the buffer (mmap refuses to close under them), then unlink."""
        self.header = self._slots = self._payloads = None  # type: ignore[assignment]
        try:
            self._shm.close()
        except BufferError:  # a failed _lay_out's traceback still holds a view; the unlink is what matters
            pass
        self._shm.unlink()
