"""Clients of a running `whitecap serve`: HTTP (tiles, queries, sea, clock), the WebSocket stream and
the shared-memory ring. Formats: clients/PROTOCOL.md and clients/SHM.md."""

from whitecap_client.errors import WhitecapError
from whitecap_client.http import Client, Tile
from whitecap_client.shm import ShmFrame, ShmReader
from whitecap_client.stream import Stream, StreamFrame, parse_frame

__all__ = ["Client", "ShmFrame", "ShmReader", "Stream", "StreamFrame", "Tile", "WhitecapError", "parse_frame"]
