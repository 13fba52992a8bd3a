"""Reader of the shared-memory ring (clients/SHM.md). Maps it read-only and never writes to it, so
any number of readers of any speed cannot slow the writer; a seqlock per slot rejects torn copies."""

import mmap
import os
import struct
import time
import zlib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

MAGIC = b"WHITECAP"
VERSION = 1
HEADER = struct.Struct("<8sIIIIIIQQII4dI36x")  # the header block: 128 bytes
ENTRY = struct.Struct("<12sIIIQQ")  # name, cascade, components, dtype, offset, nbytes: 40 bytes
SLOT = struct.Struct("<QQdIId24x")  # seq, frame, t, sea_version, checksum, wall_time: 64 bytes
SLOT_HEADER = SLOT.size
PUBLISHED_AT = 40
FLAGS_AT = 52
FLAG_CLOSED = 1


@dataclass(frozen=True)
class ShmFrame:
    frame: int
    t: float
    sea_version: int
    checksum: int
    wall_time: float
    payload: bytes  # the slot after its 64-byte header, copied
    arrays: dict[tuple[str, int], np.ndarray]  # (channel, cascade) -> views into payload
    retries: int  # copies the seqlock rejected before this one

    def verify(self) -> bool:
        return zlib.crc32(self.payload) == self.checksum


class TornReadError(RuntimeError):
    pass


def _map(name: str) -> mmap.mmap:
    """The ring's memory, read-only. Linux names it under /dev/shm."""
    path = Path("/dev/shm") / name.lstrip("/")
    fd = os.open(path, os.O_RDONLY)
    try:
        return mmap.mmap(fd, 0, prot=mmap.PROT_READ)
    finally:
        os.close(fd)


class ShmReader:
    def __init__(self, name: str) -> None:
        self.name = name
        self.mem = _map(name)
        (magic, version, self.header_bytes, self.slot_count, entry_count, self.size, self.cascade_count,
         self.slot_bytes, _, _, _, *patches, self.writer_pid) = HEADER.unpack_from(self.mem)
        if magic != MAGIC:
            raise ValueError(f"shm {name}: not a whitecap ring (magic {magic!r})")
        if version != VERSION:
            raise ValueError(f"shm {name}: ring version {version}, this reader knows {VERSION}")
        self.patches = tuple(patches[: self.cascade_count])
        self.entries = []
        for i in range(entry_count):
            raw, cascade, components, _, offset, nbytes = ENTRY.unpack_from(self.mem, HEADER.size + i * ENTRY.size)
            self.entries.append((raw.rstrip(b"\0").decode(), cascade, components, offset - SLOT_HEADER, nbytes))

    @property
    def published(self) -> int:
        return struct.unpack_from("<Q", self.mem, PUBLISHED_AT)[0]

    @property
    def closed(self) -> bool:
        return bool(struct.unpack_from("<I", self.mem, FLAGS_AT)[0] & FLAG_CLOSED)

    def _slot(self, index: int) -> int:
        return self.header_bytes + index * self.slot_bytes

    def read(self, max_tries: int = 10_000) -> ShmFrame | None:
        """A consistent copy of the newest frame (None before the first), retrying torn copies."""
        for retries in range(max_tries):
            published = self.published
            if published == 0:
                return None
            base = self._slot((published - 1) % self.slot_count)
            seq = struct.unpack_from("<Q", self.mem, base)[0]
            if seq & 1:
                continue
            head = SLOT.unpack_from(self.mem, base)
            payload = self.mem[base + SLOT_HEADER: base + self.slot_bytes]
            if struct.unpack_from("<Q", self.mem, base)[0] == seq == head[0]:
                return self._frame(head, payload, retries)
        raise TornReadError(f"shm {self.name}: no consistent copy in {max_tries} tries")

    def _frame(self, head: tuple, payload: bytes, retries: int) -> ShmFrame:
        _, frame, t, sea_version, checksum, wall_time = head
        arrays = {}
        for name, cascade, components, offset, nbytes in self.entries:
            array = np.frombuffer(payload, "<f4", nbytes // 4, offset)
            shape = (self.size, self.size) if components == 1 else (self.size, self.size, components)
            arrays[name, cascade] = array.reshape(shape)
        return ShmFrame(frame, t, sea_version, checksum, wall_time, payload, arrays, retries)

    def wait(self, after: int = -1, timeout: float = 10.0, poll: float = 0.0005) -> ShmFrame:
        """The first frame with an index above `after`, polling the header."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            frame = self.read()
            if frame is not None and frame.frame > after:
                return frame
            time.sleep(poll)
        raise TimeoutError(f"shm {self.name}: no frame after {after} within {timeout} s")

    def close(self) -> None:
        self.mem.close()

    def __enter__(self) -> "ShmReader":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
