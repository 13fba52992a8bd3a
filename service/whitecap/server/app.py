"""The FastAPI application: the OpenCL context opens in the lifespan and closes on shutdown."""

from collections.abc import AsyncIterator, Callable
from contextlib import asynccontextmanager

from fastapi import FastAPI
from fastapi.middleware.cors import CORSMiddleware

import whitecap
from whitecap.config import OceanConfig
from whitecap.server import errors, routes, ws
from whitecap.server.docs import mount_docs
from whitecap.server.guards import BodyLimit, HostCheck, TokenCheck
from whitecap.server.options import ServiceOptions
from whitecap.server.service import Service
from whitecap.server.viewer import mount_viewer

EXPOSED = ["ETag", "X-Whitecap-Channel", "X-Whitecap-Shape", "X-Whitecap-Dtype", "X-Whitecap-T", "X-Whitecap-Frame",
           "X-Whitecap-Sea-Version", "X-Whitecap-Cascade", "X-Whitecap-Patch", "X-Whitecap-Lod", "X-Whitecap-Region",
           "X-Whitecap-Spacing", "X-Whitecap-Origin", "X-Whitecap-Config", "X-Whitecap-Range"]


def create_app(config: OceanConfig, options: ServiceOptions | None = None,
               on_ready: Callable[[Service], None] | None = None) -> FastAPI:
    """on_ready is called once the service is open (the device chosen, the ring made)."""
    options = options or ServiceOptions()

    @asynccontextmanager
    async def lifespan(app: FastAPI) -> AsyncIterator[None]:
        service = Service(config, options)
        await service.open()
        app.state.service = service
        if on_ready is not None:
            on_ready(service)
        try:
            yield
        finally:
            await service.close()

    app = FastAPI(title="whitecap", version=whitecap.__version__, lifespan=lifespan,
                  docs_url=None, redoc_url=None,
                  description="Tessendorf FFT ocean: tiles, point queries, a WebSocket stream and a shared clock. "
                              "Message formats: clients/PROTOCOL.md and clients/SHM.md.")
    errors.install(app)
    app.include_router(routes.router)
    app.include_router(ws.router)
    mount_docs(app)
    mount_viewer(app, options.viewer)
    # Outermost last: the Host first, then CORS (so that refusals carry its headers), the token, the size.
    app.add_middleware(BodyLimit, limit=options.limits.max_body_bytes)
    app.add_middleware(TokenCheck, token=options.token)
    if options.cors_origins:
        app.add_middleware(CORSMiddleware, allow_origins=list(options.cors_origins),
                           allow_methods=["GET", "PUT", "POST"],
                           allow_headers=["Authorization", "Content-Type", "If-None-Match"], expose_headers=EXPOSED)
    app.add_middleware(HostCheck, names=options.allowed_hosts, origins=options.cors_origins)
    return app
