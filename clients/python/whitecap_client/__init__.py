"""Clients of a running `whitecap serve`: HTTP (tiles, queries, sea, clock), the WebSocket stream
(blocking or asyncio) and the shared-memory ring. Formats: clients/PROTOCOL.md and clients/SHM.md."""

from whitecap_client.errors import WhitecapError
from whitecap_client.http import Client, Tile
from whitecap_client.shm import ShmFrame, ShmReader
from whitecap_client.stream import (AsyncStream, Entry, FrameHeader, Stream, StreamFrame, Wire, parse_frame,
                                    parse_header)

__all__ = ["AsyncStream", "Client", "Entry", "FrameHeader", "ShmFrame", "ShmReader", "Stream", "StreamFrame", "Tile",
           "WhitecapError", "Wire", "parse_frame", "parse_header"]
