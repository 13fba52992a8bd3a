"""The WebSocket stream clients (blocking and asyncio) and the binary frame message decoder
(clients/PROTOCOL.md). Channel names and sample types by code come from the service's hello."""

import asyncio
import json
import struct
from collections.abc import Iterator, Mapping, Sequence
from contextlib import ExitStack
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
from websockets.asyncio.client import connect as connect_async
from websockets.sync.client import connect

from whitecap_client.errors import WhitecapError

MAGIC = b"WCF1"
HEADER = struct.Struct("<4sHHQdIB3x")  # magic, header bytes, entries, frame, t, sea version, lod
ENTRY = struct.Struct("<BBBBHHII")  # channel, cascade, components, dtype, width, height, offset, bytes
CHANNELS = ("height", "displacement", "normal", "jacobian", "foam")  # by code, until a hello says otherwise
DTYPES = {"f32": 0, "f16": 1}
SAMPLE_TYPES = {"f32": np.dtype("<f4"), "f16": np.dtype("<f2")}


class Entry(NamedTuple):  # a tuple: cheap to make, one per array of every message
    channel: str
    cascade: int
    components: int
    dtype: str  # "f32" or "f16"
    width: int
    height: int
    offset: int  # from the message start
    nbytes: int

    @property
    def shape(self) -> tuple[int, ...]:
        return (self.height, self.width) if self.components == 1 else (self.height, self.width, self.components)


class FrameHeader(NamedTuple):
    frame: int
    t: float
    sea_version: int
    lod: int
    entries: tuple[Entry, ...]


@dataclass(frozen=True)
class StreamFrame:
    frame: int
    t: float
    sea_version: int
    lod: int
    arrays: dict[tuple[str, int], np.ndarray]  # (channel, cascade) -> [iy, ix(, k)]


@dataclass(frozen=True)
class Wire:
    """What the codes of a frame message mean: from the hello's `outputs` and `wire`, else the defaults."""

    channels: tuple[str, ...] = CHANNELS  # name by channel code
    dtypes: Mapping[int, str] = field(default_factory=lambda: {code: name for name, code in DTYPES.items()})

    @classmethod
    def of(cls, hello: Mapping) -> "Wire":
        outputs = hello.get("outputs")
        channels = tuple(o["name"] for o in sorted(outputs, key=lambda o: o["code"])) if outputs else CHANNELS
        codes = hello.get("wire", {}).get("dtypes", DTYPES)
        return cls(channels, {code: name for name, code in codes.items()})

    def header(self, message: bytes) -> FrameHeader:
        """The frame message's header and entries, without touching its payload."""
        magic, _, count, frame, t, sea_version, lod = HEADER.unpack_from(message)
        if magic != MAGIC:
            raise ValueError(f"not a whitecap frame message (magic {magic!r})")
        entries = []
        for i in range(count):
            channel, cascade, components, dtype, width, height, offset, nbytes = ENTRY.unpack_from(
                message, HEADER.size + i * ENTRY.size)
            entries.append(Entry(self.channels[channel], cascade, components, self.dtypes[dtype], width, height, offset,
                                 nbytes))
        return FrameHeader(frame, t, sea_version, lod, tuple(entries))

    def frame(self, message: bytes) -> StreamFrame:
        """The frame with its arrays: views into the message, no copies."""
        head = self.header(message)
        arrays = {}
        for e in head.entries:
            sample = SAMPLE_TYPES[e.dtype]
            arrays[e.channel, e.cascade] = np.frombuffer(message, sample, e.nbytes // sample.itemsize,
                                                         e.offset).reshape(e.shape)
        return StreamFrame(head.frame, head.t, head.sea_version, head.lod, arrays)


DEFAULT_WIRE = Wire()


def parse_header(message: bytes, wire: Wire = DEFAULT_WIRE) -> FrameHeader:
    return wire.header(message)


def parse_frame(message: bytes, wire: Wire = DEFAULT_WIRE) -> StreamFrame:
    return wire.frame(message)


def subscribe_message(channels: Sequence[str], cascades: Sequence[int] | None = None, lod: int = 0,
                      dtype: str = "f32", rate: float = 30.0) -> str:
    message = {"type": "subscribe", "channels": list(channels), "lod": lod, "dtype": dtype, "rate": rate}
    if cascades is not None:
        message["cascades"] = list(cascades)
    return json.dumps(message)


def event(text: str | bytes) -> dict:
    """A text message; an error message raises WhitecapError."""
    parsed = json.loads(text)
    if parsed.get("type") == "error":
        raise WhitecapError.of(parsed)
    return parsed


class Stream:
    """One subscription. recv() gives StreamFrame for frames and dicts for events ("sea", "subscribed")."""

    def __init__(self, url: str, channels: Sequence[str], timeout: float = 30.0, **subscription: object) -> None:
        self.timeout = timeout
        self._exit = ExitStack()
        self.ws = self._exit.enter_context(connect(url, max_size=None, open_timeout=timeout, compression=None))
        self.hello = event(self.ws.recv(timeout))
        self.wire = Wire.of(self.hello)
        self.events: list[dict] = []
        self.subscribe(channels, **subscription)

    def subscribe(self, channels: Sequence[str], cascades: Sequence[int] | None = None, lod: int = 0,
                  dtype: str = "f32", rate: float = 30.0) -> None:
        """Change the subscription (cascades None: all)."""
        self.ws.send(subscribe_message(channels, cascades, lod, dtype, rate))

    def recv(self, timeout: float | None = None) -> StreamFrame | dict:
        message = self.ws.recv(self.timeout if timeout is None else timeout)
        return self.wire.frame(message) if isinstance(message, bytes) else event(message)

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


class AsyncStream:
    """One subscription on asyncio, for many subscribers in one process:
    `async with AsyncStream(url, channels, ...) as stream: item = await stream.recv(timeout)`."""

    def __init__(self, url: str, channels: Sequence[str], timeout: float = 30.0, **subscription: object) -> None:
        self.url, self.channels, self.timeout, self.subscription = url, channels, timeout, subscription
        self.hello: dict = {}
        self.wire = DEFAULT_WIRE

    async def __aenter__(self) -> "AsyncStream":
        self.ws = await connect_async(self.url, max_size=None, open_timeout=self.timeout, compression=None)
        try:
            self.hello = event(await asyncio.wait_for(self.ws.recv(), self.timeout))
            self.wire = Wire.of(self.hello)
            await self.subscribe(self.channels, **self.subscription)  # type: ignore[arg-type]
        except BaseException:
            await self.ws.close()
            raise
        return self

    async def __aexit__(self, *exc: object) -> None:
        await self.ws.close()

    async def subscribe(self, channels: Sequence[str], cascades: Sequence[int] | None = None, lod: int = 0,
                        dtype: str = "f32", rate: float = 30.0) -> None:
        await self.ws.send(subscribe_message(channels, cascades, lod, dtype, rate))

    async def recv_message(self, timeout: float | None = None) -> bytes | dict:
        """The next message: a frame message as it came (decode it with self.wire), or an event."""
        message = await asyncio.wait_for(self.ws.recv(), self.timeout if timeout is None else timeout)
        return message if isinstance(message, bytes) else event(message)

    async def recv(self, timeout: float | None = None) -> StreamFrame | dict:
        message = await self.recv_message(timeout)
        return self.wire.frame(message) if isinstance(message, bytes) else message
