"""The FastAPI application: the OpenCL context opens in the lifespan and closes on shutdown."""

from collections.abc import AsyncIterator
from contextlib import asynccontextmanager

from fastapi import FastAPI
from fastapi.middleware.cors import CORSMiddleware
from fastapi.responses import JSONResponse
from starlette.types import ASGIApp, Receive, Scope, Send

import whitecap
from whitecap.config import OceanConfig
from whitecap.server import errors, routes, ws
from whitecap.server.options import ServiceOptions
from whitecap.server.service import Service
from whitecap.server.viewer import mount_viewer

EXPOSED = ["ETag", "X-Whitecap-Channel", "X-Whitecap-Shape", "X-Whitecap-Dtype", "X-Whitecap-T", "X-Whitecap-Frame",
           "X-Whitecap-Sea-Version", "X-Whitecap-Cascade", "X-Whitecap-Patch", "X-Whitecap-Lod", "X-Whitecap-Region",
           "X-Whitecap-Spacing", "X-Whitecap-Origin", "X-Whitecap-Config", "X-Whitecap-Range"]


class BodyLimit:
    """413 for a request whose declared body is larger than the limit, before anything reads it."""

    def __init__(self, app: ASGIApp, limit: int) -> None:
        self.app, self.limit = app, limit

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] == "http":
            length = dict(scope["headers"]).get(b"content-length", b"0")
            if not length.isdigit() or int(length) > self.limit:
                message = f"header.content-length: bodies are limited to {self.limit} bytes (--max-body-bytes)"
                body = {"error": message, "field": "header.content-length", "status": 413}
                await JSONResponse(body, status_code=413)(scope, receive, send)
                return
        await self.app(scope, receive, send)


def create_app(config: OceanConfig, options: ServiceOptions | None = None) -> FastAPI:
    options = options or ServiceOptions()

    @asynccontextmanager
    async def lifespan(app: FastAPI) -> AsyncIterator[None]:
        service = Service(config, options)
        await service.open()
        app.state.service = service
        try:
            yield
        finally:
            await service.close()

    app = FastAPI(title="whitecap", version=whitecap.__version__, lifespan=lifespan,
                  description="Tessendorf FFT ocean: tiles, point queries, a WebSocket stream and a shared clock. "
                              "Message formats: clients/PROTOCOL.md and clients/SHM.md.")
    errors.install(app)
    app.include_router(routes.router)
    app.include_router(ws.router)
    mount_viewer(app, options.viewer)
    if options.cors_origins:
        app.add_middleware(CORSMiddleware, allow_origins=list(options.cors_origins),
                           allow_methods=["GET", "PUT", "POST"],
                           allow_headers=["Authorization", "Content-Type", "If-None-Match"], expose_headers=EXPOSED)
    app.add_middleware(BodyLimit, limit=options.limits.max_body_bytes)
    return app
