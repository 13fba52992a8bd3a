"""The HTTP client: health, info, sea, clock, raw tiles as numpy arrays, point queries."""

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import httpx
import numpy as np

from whitecap_client.errors import WhitecapError
from whitecap_client.stream import Stream

DTYPES = {"f32": "<f4", "f16": "<f2"}


@dataclass(frozen=True)
class Tile:
    array: np.ndarray  # [iy, ix(, k)]
    t: float
    frame: int  # -1 for a tile at an explicit t
    etag: str | None
    headers: dict[str, str]


def tile_from_raw(body: bytes, headers: httpx.Headers) -> Tile:
    shape = tuple(int(n) for n in headers["x-whitecap-shape"].split(","))
    array = np.frombuffer(body, DTYPES[headers["x-whitecap-dtype"]]).reshape(shape)
    return Tile(array, float(headers["x-whitecap-t"]), int(headers["x-whitecap-frame"]), headers.get("etag"),
                dict(headers))


class Client:
    def __init__(self, url: str = "http://127.0.0.1:8000", token: str | None = None, timeout: float = 30.0) -> None:
        self.url = url.rstrip("/")
        auth = {"Authorization": f"Bearer {token}"} if token else {}
        self.http = httpx.Client(base_url=self.url, headers=auth, timeout=timeout)

    def close(self) -> None:
        self.http.close()

    def __enter__(self) -> "Client":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _call(self, method: str, path: str, **kwargs: Any) -> httpx.Response:
        response = self.http.request(method, path, **kwargs)
        if response.status_code >= 400:
            try:
                body = response.json()
            except ValueError:
                body = {"error": response.text[:300]}
            raise WhitecapError.of(body, response.status_code, f"{method} {path}")
        return response

    def health(self) -> dict:
        return self._call("GET", "/v1/health").json()

    def info(self) -> dict:
        return self._call("GET", "/v1/info").json()

    def stats(self) -> dict:
        return self._call("GET", "/v1/stats").json()

    def sea(self) -> dict:
        return self._call("GET", "/v1/sea").json()

    def set_sea(self, sea: dict) -> dict:
        return self._call("PUT", "/v1/sea", json=sea).json()

    def clock(self) -> dict:
        return self._call("GET", "/v1/clock").json()

    def set_clock(self, t: float | None = None, paused: bool | None = None, rate: float | None = None) -> dict:
        body = {key: value for key, value in (("t", t), ("paused", paused), ("rate", rate)) if value is not None}
        return self._call("PUT", "/v1/clock", json=body).json()

    def tile_response(self, channel: str, **params: Any) -> httpx.Response:
        """Any format (raw, npy, exr, png): the response as it came."""
        return self._call("GET", f"/v1/tiles/{channel}", params={k: v for k, v in params.items() if v is not None})

    def tile(self, channel: str, t: float | None = None, **params: Any) -> Tile:
        """A raw tile as an array; params: dtype, lod, x, y, w, h, cascade."""
        response = self.tile_response(channel, t=t, format="raw", **params)
        return tile_from_raw(response.content, response.headers)

    def query(self, points: Sequence[Sequence[float]] | np.ndarray, t: float | None = None) -> dict[str, Any]:
        body: dict[str, Any] = {"points": np.asarray(points, float).tolist()}
        if t is not None:
            body["t"] = t
        answer = self._call("POST", "/v1/query", json=body).json()
        for key in ("height", "displacement", "normal", "source", "residual"):
            answer[key] = np.asarray(answer[key])
        return answer

    def stream(self, channels: Sequence[str], **subscription: Any) -> Stream:
        """A WebSocket subscription; see Stream.subscribe for the options."""
        ws_url = "ws" + self.url.removeprefix("http") + "/v1/stream"
        return Stream(ws_url, channels, **subscription)
