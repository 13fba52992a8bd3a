"""uvicorn's protocols with the service's manners: a malformed request gets the JSON error body, a
connection that has not sent a complete request head within `head_seconds` is closed
(`--head-timeout`), and a stream frame goes to each subscriber's socket as it is, behind its own
WebSocket header, not copied into a frame of its own for every subscriber."""

import asyncio
import json
import struct
from typing import Any

from uvicorn.protocols.http.httptools_impl import HttpToolsProtocol
from uvicorn.protocols.utils import ClientDisconnected
from uvicorn.protocols.websockets.websockets_sansio_impl import WebSocketsSansIOProtocol
from websockets.protocol import OPEN

MALFORMED = json.dumps({"error": "request: malformed HTTP request", "field": "request", "status": 400}).encode()


class ServiceProtocol(HttpToolsProtocol):
    head_seconds: float  # service_protocol sets it
    _head_timer: asyncio.TimerHandle | None = None

    def connection_made(self, transport: asyncio.Transport) -> None:  # type: ignore[override]
        super().connection_made(transport)
        self._head_timer = self.loop.call_later(self.head_seconds, self._head_overdue)

    def on_headers_complete(self) -> None:
        self._stop_head_timer()
        super().on_headers_complete()

    def connection_lost(self, exc: Exception | None) -> None:
        self._stop_head_timer()
        super().connection_lost(exc)

    def _stop_head_timer(self) -> None:
        if self._head_timer is not None:
            self._head_timer.cancel()
            self._head_timer = None

    def _head_overdue(self) -> None:
        self._head_timer = None
        if not self.transport.is_closing():
            self.transport.close()

    def send_400_response(self, msg: str) -> None:
        head = (b"HTTP/1.1 400 Bad Request\r\ncontent-type: application/json\r\ncontent-length: "
                + str(len(MALFORMED)).encode() + b"\r\nconnection: close\r\n\r\n")
        self.transport.write(head + MALFORMED)
        self.transport.close()


def service_protocol(head_seconds: float) -> type[ServiceProtocol]:
    """The protocol class for uvicorn (which makes one per connection) with this head timeout."""
    return type("ServiceProtocol", (ServiceProtocol,), {"head_seconds": head_seconds})


def binary_frame_head(length: int) -> bytes:
    """The header of an unmasked, final, binary WebSocket frame of `length` bytes (RFC 6455 §5.2)."""
    if length < 126:
        return struct.pack("!BB", 0x82, length)
    if length < 1 << 16:
        return struct.pack("!BBH", 0x82, 126, length)
    return struct.pack("!BBQ", 0x82, 127, length)


class StreamProtocol(WebSocketsSansIOProtocol):
    """Binary messages are written as header + the caller's own buffer: the service encodes a frame
    once per view, and every subscriber of that view is sent that one buffer."""

    async def send(self, message: Any) -> None:
        data = message.get("bytes") if message["type"] == "websocket.send" else None
        if data is None or not self._plain_open():
            await super().send(message)
            return
        await self.writable.wait()
        if self.disconnected or self.conn.state is not OPEN:
            raise ClientDisconnected()
        self.transport.write(binary_frame_head(len(data)))
        self.transport.write(data)

    def _plain_open(self) -> bool:
        """Open, with no extension (which would rewrite the payload) and no message half sent."""
        return (self.handshake_complete and not self.close_sent and self.initial_response is None
                and not self.conn.extensions and not self.conn.expect_continuation_frame)
