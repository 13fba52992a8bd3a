"""The HTTP contract: /v1/health, /v1/info, /v1/sea, /v1/clock, /v1/stats, /v1/tiles/{channel}, /v1/query."""

from typing import Annotated, Any

import numpy as np
from fastapi import APIRouter, Depends, Query, Request, Response
from fastapi.responses import JSONResponse
from pydantic import BaseModel, ConfigDict, StrictBool

from whitecap.errors import WhitecapError
from whitecap.ocean import Frame
from whitecap.schema import CHANNELS, cascade_outputs
from whitecap.sea import SeaState
from whitecap.server import query, tiles
from whitecap.server.errors import with_prefix
from whitecap.server.follower import leader_only
from whitecap.server.inputs import StrictRate, StrictSimTime
from whitecap.server.service import Service
from whitecap.settings import Output

router = APIRouter(prefix="/v1")
IMMUTABLE = "public, max-age=31536000, immutable"


def service_of(request: Request) -> Service:
    return request.app.state.service


ServiceDep = Annotated[Service, Depends(service_of)]


class ErrorBody(BaseModel):
    error: str
    field: str | None
    status: int


def errors(*statuses: int) -> dict[int | str, dict[str, Any]]:
    """The error answers of an operation, for the OpenAPI schema (422 FastAPI lists itself)."""
    return {status: {"model": ErrorBody} for status in statuses}


CHANGE = errors(400, 401, 409, 413)  # every PUT: its Host, its token (--token), a follower's, its body's size
FRAME = errors(400, 429, 503)  # a computation: waiting for a slot, waiting for the live loop


class ClockUpdate(BaseModel):
    model_config = ConfigDict(extra="forbid")

    t: StrictSimTime | None = None
    paused: StrictBool | None = None
    rate: StrictRate | None = None  # sim seconds per wall second


@router.get("/health", responses={503: {"description": "the live loop is stalled or failing"}})
async def health(service: ServiceDep) -> JSONResponse:
    body = service.health()
    return JSONResponse(body, status_code=200 if body["status"] == "ok" else 503)


@router.get("/info")
async def info(service: ServiceDep) -> dict:
    return service.info()


@router.get("/stats")
async def stats(service: ServiceDep) -> dict:
    return service.stats()


@router.get("/sea")
async def get_sea(service: ServiceDep) -> dict:
    return service.sea_state()


@router.put("/sea", responses=CHANGE, dependencies=[Depends(leader_only)])
async def put_sea(service: ServiceDep, sea: SeaState) -> dict:
    try:
        await service.replace_sea(sea)
    except WhitecapError as error:
        raise with_prefix(error, "body") from None
    return service.sea_state()


@router.get("/clock")
async def get_clock(service: ServiceDep) -> dict:
    return service.clock_state()


@router.put("/clock", responses=CHANGE, dependencies=[Depends(leader_only)])
async def put_clock(service: ServiceDep, update: ClockUpdate) -> dict:
    if update.rate is not None and update.rate > service.limits.max_clock_rate:
        raise WhitecapError("body.rate", f"must be in [0, {service.limits.max_clock_rate}] "
                                         f"(--max-clock-rate), got {update.rate}")
    service.clock.update(update.t, update.paused, update.rate)
    service.announce_clock()
    return service.clock_state()


@router.get("/tiles/{channel}", response_class=Response, responses={**FRAME, **errors(409, 413), 200: {"content": {
    "application/octet-stream": {}, "application/x-npy": {}, "image/x-exr": {}, "image/png": {}}}})
async def tile(service: ServiceDep, channel: Output, params: Annotated[tiles.TileParams, Query()],
               request: Request) -> Response:
    region = tiles.resolve_region(params, service.sim.size, service.sim.cascade_count,
                                  service.limits.max_tile_samples)
    if not cascade_outputs((channel,), params.cascade):
        raise WhitecapError("query.cascade", f"{channel} is the whole surface's, held by cascade 0 alone: ask "
                                             f"cascade=0, got {params.cascade}")
    if params.config is not None and params.config != service.config_id():
        raise WhitecapError("query.config", f"the service now runs config {service.config_id()} "
                                            f"(sea version {service.sim.sea_version}), not {params.config}", 409)
    etag = None
    if params.t is not None:
        etag = tiles.strong_etag(service.config_id(), channel, params.t, params, region)
        if tiles.etag_matches(request.headers.get("if-none-match"), etag):
            return Response(status_code=304, headers={"ETag": etag, "Cache-Control": IMMUTABLE})
    preview = (0.0, 1.0)
    if params.format == "png":
        preview = tiles.preview_range(channel, service.sim.ocean().report().hs_grid)
    frame, body = await service.with_frame(params.t, {params.cascade: frozenset({channel})},
                                           lambda frame: (frame, _render(frame, channel, params, region, preview)))
    if etag is not None:  # the sea may have changed while this waited
        etag = tiles.strong_etag(service.config_id(frame.sea_version), channel, params.t, params, region)
    headers = _tile_headers(service, frame, channel, params, region)
    if params.format == "png":
        headers["X-Whitecap-Range"] = f"{preview[0]!r},{preview[1]!r}"
    headers.update({"ETag": etag, "Cache-Control": IMMUTABLE} if etag else {"Cache-Control": "no-store"})
    return Response(body, media_type=tiles.MEDIA[params.format], headers=headers)


def _render(frame: Frame, channel: str, params: tiles.TileParams, region: tiles.Region,
            preview: tuple[float, float]) -> bytes:
    tile = tiles.cut(frame.fields[params.cascade][channel], region, channel)
    if not np.isfinite(tile).all():  # a bug, not the client's: never served, let alone cached as immutable
        raise RuntimeError(f"the engine made non-finite {channel} samples at t={frame.t!r}")
    meta = {"channel": channel, "t": repr(frame.t), "frame": str(frame.index), "cascade": str(params.cascade),
            "lod": str(params.lod)}
    return tiles.encode(tile, params.format, params.dtype, meta, preview)


def _tile_headers(service: Service, frame: Frame, channel: str, params: tiles.TileParams,
                  region: tiles.Region) -> dict[str, str]:
    patch = frame.patches[params.cascade]
    spacing = patch / service.sim.size
    rows, cols = region.shape
    components = CHANNELS[channel]
    centre = (region.factor - 1) / 2.0
    return {
        "X-Whitecap-Channel": channel,
        "X-Whitecap-Shape": ",".join(map(str, (rows, cols) if components == 1 else (rows, cols, components))),
        "X-Whitecap-Dtype": "u16" if params.format == "png" else params.dtype,
        "X-Whitecap-T": repr(frame.t),
        "X-Whitecap-Frame": str(frame.index),
        "X-Whitecap-Sea-Version": str(frame.sea_version),
        "X-Whitecap-Cascade": str(params.cascade),
        "X-Whitecap-Patch": repr(patch),
        "X-Whitecap-Lod": str(params.lod),
        "X-Whitecap-Region": f"{region.x},{region.y},{region.w},{region.h}",
        "X-Whitecap-Spacing": repr(spacing * region.factor),
        "X-Whitecap-Origin": f"{(region.x + centre) * spacing!r},{(region.y + centre) * spacing!r}",
        "X-Whitecap-Config": service.config_id(frame.sea_version),
    }


async def point_query(request: Request, body: query.QueryBody) -> Response:
    service = service_of(request)  # not a dependency: FastAPI would call it on a worker thread
    if len(body.points) > service.limits.max_points:
        raise WhitecapError("body.points", f"at most {service.limits.max_points} points per call "
                                           f"(--max-points), got {len(body.points)}")
    demand = {c: query.OUTPUTS for c in range(service.sim.cascade_count)}
    content = await service.with_frame(body.t, demand, lambda frame: query.encode(query.answer(frame, body.points)))
    return Response(content, media_type="application/json")


router.add_api_route("/query", point_query, methods=["POST"], responses={**FRAME, **errors(413)},
                     route_class_override=query.QueryRoute)
