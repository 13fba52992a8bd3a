"""Binary stream frames as the service sent them, for byte-for-byte comparisons between services."""

import struct

from whitecap_client import Stream

FRAME_INDEX = struct.Struct("<Q")  # at offset 8 of a binary frame message (clients/PROTOCOL.md)
FRAME_T = struct.Struct("<d")  # at offset 16


def raw_frames(stream: Stream, count: int) -> dict[int, bytes]:
    """The next count binary frame messages, as sent, by frame index."""
    frames: dict[int, bytes] = {}
    while len(frames) < count:
        message = stream.ws.recv(stream.timeout)
        if isinstance(message, bytes):
            frames[FRAME_INDEX.unpack_from(message, 8)[0]] = message
    return frames


def frame_t(message: bytes) -> float:
    return FRAME_T.unpack_from(message, 16)[0]

