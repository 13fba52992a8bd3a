"""WebSocket /v1/stream: hello, then subscribe (any time again), then one binary message per frame.
A bad message gets {"type": "error", ...} and close code 4000 + the HTTP status it would have had."""

import asyncio
import contextlib

from fastapi import APIRouter, WebSocket
from pydantic import ValidationError
from starlette.websockets import WebSocketDisconnect

from whitecap.errors import WhitecapError
from whitecap.schema import published, published_wire
from whitecap.server.errors import error_body, from_validation
from whitecap.server.loop import Subscriber
from whitecap.server.service import Service
from whitecap.server.stream import FRAME_HEADER, MIN_RATE, Mailbox, Subscription, View

router = APIRouter()
PROTOCOL_VERSION = 1
SUBSCRIBE_WITHIN = 30.0  # s: a connection that never subscribes is closed (4408)


def _view(service: Service, text: str | None) -> tuple[View, float]:
    if text is None:
        raise WhitecapError("message", "send the subscribe message as JSON text, not binary", 400)
    try:
        subscription = Subscription.model_validate_json(text)
    except ValidationError as error:
        raise from_validation(error, "message") from None
    count, limits = service.sim.cascade_count, service.limits
    cascades = subscription.cascades or tuple(range(count))
    if cascades[-1] >= count:
        raise WhitecapError("message.cascades", f"indices must be below {count}, got {list(cascades)}")
    if subscription.rate > limits.max_rate:
        raise WhitecapError("message.rate", f"must be in [{MIN_RATE:g}, {limits.max_rate:g}] Hz (--max-rate), "
                                            f"got {subscription.rate}")
    if (1 << subscription.lod) > service.sim.size:
        raise WhitecapError("message.lod", f"2^lod must not exceed N = {service.sim.size}, got {subscription.lod}")
    view = View(subscription.channels, cascades, subscription.lod, subscription.dtype)
    if not view.entries:
        raise WhitecapError("message.cascades", f"{', '.join(view.channels)}: the whole surface's, in cascade 0 alone; "
                                                f"got cascades {list(cascades)}")
    return view, subscription.rate


def _hello(service: Service) -> dict:
    return {"type": "hello", "protocol": PROTOCOL_VERSION, "size": service.sim.size,
            "patches": list(service.sim.ocean().patches), "sea_version": service.sim.sea_version,
            "config_id": service.config_id(), "max_rate": service.limits.max_rate,
            "frame_header_bytes": FRAME_HEADER.size, "outputs": published(), "wire": published_wire()}


async def _pump(websocket: WebSocket, mailbox: Mailbox) -> None:
    with contextlib.suppress(WebSocketDisconnect, RuntimeError, OSError):
        while True:
            message = await mailbox.get()
            if isinstance(message, str):
                await websocket.send_text(message)
            else:
                await websocket.send_bytes(message)


@router.websocket("/v1/stream")
async def stream(websocket: WebSocket) -> None:
    service: Service = websocket.app.state.service
    loop = service.live()
    await websocket.accept()
    await websocket.send_json(_hello(service))
    subscriber: Subscriber | None = None
    pump: asyncio.Task | None = None
    try:
        while True:
            message = await _receive(websocket, first=subscriber is None)
            if message["type"] == "websocket.disconnect":
                return
            view, rate = _view(service, message.get("text"))
            if subscriber is None:
                if len(loop.subscribers) >= service.limits.max_subscribers:
                    raise WhitecapError(None, f"the service already has {len(loop.subscribers)} subscribers "
                                              f"(limit {service.limits.max_subscribers}, --max-subscribers)", 429)
                subscriber = loop.add(view, rate)
                pump = asyncio.create_task(_pump(websocket, subscriber.mailbox))
            else:
                loop.change(subscriber, view, rate)
            subscriber.mailbox.put_text({"type": "subscribed", "id": subscriber.id, "channels": view.channels,
                                         "cascades": view.cascades, "lod": view.lod, "dtype": view.dtype,
                                         "rate": rate})
    except WhitecapError as error:
        await _stop(pump)
        with contextlib.suppress(WebSocketDisconnect, RuntimeError, OSError):
            await websocket.send_json({"type": "error", **error_body(error)})
            await websocket.close(4000 + error.status, str(error)[:120])
    except WebSocketDisconnect:
        pass
    finally:
        if subscriber is not None:
            loop.remove(subscriber)
        await _stop(pump)


async def _receive(websocket: WebSocket, first: bool) -> dict:
    if not first:
        return await websocket.receive()
    try:
        return await asyncio.wait_for(websocket.receive(), SUBSCRIBE_WITHIN)
    except TimeoutError:
        raise WhitecapError("message", f"send a subscribe message within {SUBSCRIBE_WITHIN:.0f} s", 408) from None


async def _stop(pump: asyncio.Task | None) -> None:
    if pump is not None:
        pump.cancel()
        await asyncio.gather(pump, return_exceptions=True)
