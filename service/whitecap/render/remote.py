"""A scene from a running service, through whitecap_client: /v1/info for the cascades and the sea,
/v1/tiles for the arrays."""

from urllib.parse import urlsplit

import httpx
import numpy as np
import whitecap_client

from whitecap.errors import WhitecapError
from whitecap.render.scene import CHANNELS, Scene, cascade_tiles, wind_for
from whitecap.schema import cascade_outputs

TIMEOUT = 60.0


def scene_from_service(url: str, t: float | None) -> Scene:
    base = service_url(url)
    try:
        with whitecap_client.Client(base, timeout=TIMEOUT) as client:
            info = client.info()
            if t is None:
                t = float(client.clock()["t"])
            cascades = tuple(cascade_tiles(cascade["patch"], {  # foam: cascade 0's, the whole surface's
                name: _tile(client, name, cascade["index"], t) for name in cascade_outputs(CHANNELS, cascade["index"])})
                for cascade in info["cascades"])
    except httpx.TransportError as error:
        raise WhitecapError("service", f"cannot reach the service at {base}: {_reason(error)}") from None
    except whitecap_client.WhitecapError as error:
        raise WhitecapError("service", f"{error.request} answered {error.status}: {error.message}") from None
    sea = info["config"]["sea"]
    hs = float(info["report"]["hs_grid"])
    return Scene(float(t), cascades, wind_for(sea.get("wind_speed"), hs), float(sea.get("wind_direction") or 0.0),
                 sea.get("depth"), hs)


def service_url(url: str) -> str:
    parts = urlsplit(url)
    if parts.scheme not in ("http", "https") or not parts.hostname:
        raise WhitecapError("service", f"expected a URL such as http://127.0.0.1:8000, got {url!r}")
    return url.rstrip("/")


def _reason(error: Exception) -> str:
    text = str(error) or type(error).__name__
    if "refused" in text.lower():
        return "connection refused"
    if "timed out" in text.lower() or "timeout" in type(error).__name__.lower():
        return f"no answer within {TIMEOUT:g} s"
    return text


def _tile(client: whitecap_client.Client, channel: str, cascade: int, t: float) -> np.ndarray:
    return client.tile(channel, t=t, dtype="f32", cascade=cascade).array
