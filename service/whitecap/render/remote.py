"""A scene from a running service: /v1/info for the cascades and the sea, /v1/tiles for the arrays."""

import io

import numpy as np

from whitecap.render.scene import CHANNELS, CascadeTiles, Scene, wind_for

TIMEOUT = 60.0


def scene_from_service(url: str, t: float | None) -> Scene:
    import httpx

    with httpx.Client(base_url=url.rstrip("/"), timeout=TIMEOUT) as client:
        info = _json(client.get("/v1/info"))
        if t is None:
            t = float(_json(client.get("/v1/clock"))["t"])
        cascades = []
        for cascade in info["cascades"]:
            arrays = {name: _tile(client, name, cascade["index"], t) for name in CHANNELS}
            cascades.append(CascadeTiles(float(cascade["patch"]), **arrays))
    sea = info["config"]["sea"]
    hs = float(info["report"]["hs_grid"])
    return Scene(float(t), tuple(cascades), wind_for(sea.get("wind_speed"), hs), float(sea.get("wind_direction") or 0.0),
                 sea.get("depth"), hs)


def _json(response) -> dict:
    if response.status_code != 200:
        raise ValueError(f"service: {response.request.url.path} answered {response.status_code}: {_error(response)}")
    return response.json()


def _error(response) -> str:
    try:
        return str(response.json().get("error", response.text[:200]))
    except ValueError:
        return response.text[:200]


def _tile(client, channel: str, cascade: int, t: float) -> np.ndarray:
    response = client.get(f"/v1/tiles/{channel}", params={"t": repr(t), "format": "npy", "dtype": "f32", "cascade": cascade})
    if response.status_code != 200:
        raise ValueError(f"service: tile {channel} of cascade {cascade} answered {response.status_code}: {_error(response)}")
    return np.load(io.BytesIO(response.content), allow_pickle=False).astype(float)
