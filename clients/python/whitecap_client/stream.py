"""The WebSocket stream client and the binary frame message parser (clients/PROTOCOL.md)."""

import json
import struct
from collections.abc import Iterator, Sequence
from contextlib import ExitStack
from dataclasses import dataclass

import numpy as np
from websockets.sync.client import connect

from whitecap_client.errors import WhitecapError

MAGIC = b"WCF1"
HEADER = struct.Struct("<4sHHQdIB3x")
ENTRY = struct.Struct("<BBBBHHII")
CHANNELS = ("height", "displacement", "normal", "jacobian", "foam")
SAMPLE_TYPES = ("<f4", "<f2")


@dataclass(frozen=True)
class StreamFrame:
    frame: int
    t: float
    sea_version: int
    lod: int
    arrays: dict[tuple[str, int], np.ndarray]  # (channel, cascade) -> [iy, ix(, k)]


def parse_frame(message: bytes) -> StreamFrame:
    magic, _, count, frame, t, sea_version, lod = HEADER.unpack_from(message)
    if magic != MAGIC:
        raise ValueError(f"not a whitecap frame message (magic {magic!r})")
    arrays = {}
    for i in range(count):
        channel, cascade, components, dtype, width, height, offset, nbytes = ENTRY.unpack_from(
            message, HEADER.size + i * ENTRY.size)
        sample = np.dtype(SAMPLE_TYPES[dtype])
        array = np.frombuffer(message, sample, nbytes // sample.itemsize, offset)
        arrays[CHANNELS[channel], cascade] = array.reshape(
            (height, width) if components == 1 else (height, width, components))
    return StreamFrame(frame, t, sea_version, lod, arrays)


class Stream:
    """One subscription. recv() gives StreamFrame for frames and dicts for events ("sea", "subscribed")."""

    def __init__(self, url: str, channels: Sequence[str], timeout: float = 30.0, **subscription: object) -> None:
        self.timeout = timeout
        self._exit = ExitStack()
        self.ws = self._exit.enter_context(connect(url, max_size=None, open_timeout=timeout, compression=None))
        self.hello = self._event(self.ws.recv(timeout))
        self.events: list[dict] = []
        self.subscribe(channels, **subscription)

    def subscribe(self, channels: Sequence[str], cascades: Sequence[int] | None = None, lod: int = 0,
                  dtype: str = "f32", rate: float = 30.0) -> None:
        message = {"type": "subscribe", "channels": list(channels), "lod": lod, "dtype": dtype, "rate": rate}
        if cascades is not None:
            message["cascades"] = list(cascades)
        self.ws.send(json.dumps(message))

    def _event(self, text: str | bytes) -> dict:
        event = json.loads(text)
        if event.get("type") == "error":
            raise WhitecapError.of(event)
        return event

    def recv(self, timeout: float | None = None) -> StreamFrame | dict:
        message = self.ws.recv(self.timeout if timeout is None else timeout)
        return parse_frame(message) if isinstance(message, bytes) else self._event(message)

    def frames(self, count: int, timeout: float | None = None) -> Iterator[StreamFrame]:
        """The next count frames; events that arrive between them are kept in self.events."""
        seen = 0
        while seen < count:
            item = self.recv(timeout)
            if isinstance(item, StreamFrame):
                seen += 1
                yield item
            else:
                self.events.append(item)

    def close(self) -> None:
        self._exit.close()

    def __enter__(self) -> "Stream":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
