"""A scene from a running service: /v1/info for the cascades and the sea, /v1/tiles for the arrays."""

import io
from urllib.parse import urlsplit

import numpy as np

from whitecap.errors import WhitecapError
from whitecap.render.scene import CHANNELS, CascadeTiles, Scene, wind_for

TIMEOUT = 60.0


def scene_from_service(url: str, t: float | None) -> Scene:
    import httpx

    base = service_url(url)
    try:
        with httpx.Client(base_url=base, timeout=TIMEOUT) as client:
            info = _json(client.get("/v1/info"))
            if t is None:
                t = float(_json(client.get("/v1/clock"))["t"])
            cascades = []
            for cascade in info["cascades"]:
                arrays = {name: _tile(client, name, cascade["index"], t) for name in CHANNELS}
                cascades.append(CascadeTiles(float(cascade["patch"]), **arrays))
    except httpx.TransportError as error:
        raise WhitecapError("service", f"cannot reach the service at {base}: {_reason(error)}") from None
    sea = info["config"]["sea"]
    hs = float(info["report"]["hs_grid"])
    return Scene(float(t), tuple(cascades), wind_for(sea.get("wind_speed"), hs), float(sea.get("wind_direction") or 0.0),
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


def _json(response) -> dict:
    if response.status_code != 200:
        path = response.request.url.path
        raise WhitecapError("service", f"{path} answered {response.status_code}: {_error(response)}")
    return response.json()


def _error(response) -> str:
    try:
        return str(response.json().get("error", response.text[:200]))
    except ValueError:
        return response.text[:200]


def _tile(client, channel: str, cascade: int, t: float) -> np.ndarray:
    response = client.get(f"/v1/tiles/{channel}", params={"t": repr(t), "format": "npy", "dtype": "f32", "cascade": cascade})
    if response.status_code != 200:
        raise WhitecapError("service", f"tile {channel} of cascade {cascade} answered {response.status_code}: "
                                       f"{_error(response)}")
    return np.load(io.BytesIO(response.content), allow_pickle=False).astype(float)
