"""uvicorn's HTTP protocol with the service's manners: a malformed request gets the JSON error body,
and a connection that has not sent a complete request head within `head_seconds` is closed
(`--head-timeout`)."""

import asyncio
import json

from uvicorn.protocols.http.httptools_impl import HttpToolsProtocol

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
