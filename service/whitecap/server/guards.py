"""What every request passes before the application reads it: the Host (and a WebSocket's Origin), the
token of a change, and the size of its body, however it is framed."""

import ipaddress
import secrets
from urllib.parse import urlsplit

from starlette.datastructures import Headers
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from whitecap.errors import WhitecapError
from whitecap.server.errors import error_response

LOCAL_NAMES = frozenset({"localhost"})
WEBSOCKET_FORBIDDEN = 1008  # policy violation; before the handshake completes the server answers HTTP 403


def host_name(host: str) -> str:
    """'example.org:8000' -> 'example.org', '[::1]:8000' -> '::1'."""
    if host.startswith("["):
        return host[1:].partition("]")[0]
    return host.rpartition(":")[0] if host.count(":") == 1 else host


def is_ip_literal(name: str) -> bool:
    try:
        ipaddress.ip_address(name)
    except ValueError:
        return False
    return True


def host_allowed(host: str | None, names: frozenset[str]) -> bool:
    """A DNS-rebinding page reaches the service under its own domain name, so a Host header must be
    an address, localhost, or a name the service was told it is known by (--allow-host)."""
    if host is None or "*" in names:
        return True
    name = host_name(host).lower()
    return name in LOCAL_NAMES or name in names or is_ip_literal(name)


def origin_allowed(origin: str | None, host: str | None, allowed: frozenset[str]) -> bool:
    """A browser's WebSocket from a page of this service itself or of a --cors-origin; other
    clients send no Origin."""
    if origin is None or "*" in allowed or origin in allowed:
        return True
    return host is not None and urlsplit(origin).netloc.lower() == host.lower()


async def _reject(scope: Scope, receive: Receive, send: Send, error: WhitecapError) -> None:
    if scope["type"] == "websocket":
        await send({"type": "websocket.close", "code": WEBSOCKET_FORBIDDEN, "reason": error.message[:120]})
        return
    await error_response(error)(scope, receive, send)


class HostCheck:
    def __init__(self, app: ASGIApp, names: tuple[str, ...], origins: tuple[str, ...]) -> None:
        self.app = app
        self.names = frozenset(name.lower() for name in names)
        self.origins = frozenset(origins)

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] in ("http", "websocket"):
            headers = Headers(scope=scope)
            host = headers.get("host")
            if not host_allowed(host, self.names):
                error = WhitecapError("header.host", f"{host!r} is not a name of this service; start it with "
                                                     "--allow-host NAME to serve under that name", 400)
                return await _reject(scope, receive, send, error)
            origin = headers.get("origin")
            if scope["type"] == "websocket" and not origin_allowed(origin, host, self.origins):
                error = WhitecapError("header.origin", f"{origin!r} may not subscribe; allow it with --cors-origin",
                                      403)
                return await _reject(scope, receive, send, error)
        await self.app(scope, receive, send)


class TokenCheck:
    """Every PUT changes the service, so with --token it needs 'Authorization: Bearer TOKEN', checked
    before anything reads its body."""

    def __init__(self, app: ASGIApp, token: str | None) -> None:
        self.app, self.token = app, token

    def authorised(self, header: str | None) -> bool:
        scheme, _, given = (header or "").partition(" ")
        return self.token is None or (scheme.lower() == "bearer" and
                                      secrets.compare_digest(given.strip().encode(), self.token.encode()))

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] == "http" and scope["method"] == "PUT":
            if not self.authorised(Headers(scope=scope).get("authorization")):
                error = WhitecapError("header.authorization", "this change needs 'Authorization: Bearer <token>' "
                                                              "with the service's --token", 401)
                return await error_response(error)(scope, receive, send)
        await self.app(scope, receive, send)


class BodyLimit:
    """413 for a body larger than the limit: a declared Content-Length before anything reads it, a
    chunked body as soon as its bytes pass the limit (the application then sees a disconnect)."""

    def __init__(self, app: ASGIApp, limit: int) -> None:
        self.app, self.limit = app, limit

    def too_large(self) -> WhitecapError:
        return WhitecapError("header.content-length", f"bodies are limited to {self.limit} bytes (--max-body-bytes)",
                             413)

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            return await self.app(scope, receive, send)
        length = Headers(scope=scope).get("content-length")
        if length is not None and (not length.isdigit() or int(length) > self.limit):
            return await error_response(self.too_large())(scope, receive, send)
        received, cut, started = 0, False, False

        async def limited_receive() -> Message:
            nonlocal received, cut
            message = await receive()
            if message["type"] == "http.request":
                received += len(message.get("body", b""))
                if received > self.limit:
                    cut = True
                    return {"type": "http.disconnect"}
            return message

        async def guarded_send(message: Message) -> None:
            nonlocal started
            if cut and not started:
                return  # the application's answer to a cut body gives way to the 413
            started = True
            await send(message)

        try:
            await self.app(scope, limited_receive, guarded_send)
        except Exception:
            if not cut:
                raise
        if cut and not started:
            await error_response(self.too_large())(scope, receive, send)
