"""Point queries: the displaced surface above world points, all cascades summed, periodic.

The surface is X(x0) = x0 + D(x0) horizontally with height h(x0). For a world point p we solve
x0 + D(x0) = p by Newton steps on the bilinear-sampled fields (falling back to the fixed-point step
x0 <- p - D(x0) where the surface nearly folds), then report h, D and the normal at x0.
"""

import itertools
import json
from collections.abc import Awaitable, Callable
from dataclasses import dataclass
from typing import Annotated, Any

import numpy as np
import orjson
from fastapi import Request, Response
from fastapi.routing import APIRoute
from pydantic import BaseModel, ConfigDict, Field, Strict

from whitecap.ocean import Frame
from whitecap.server.inputs import StrictSimTime

OUTPUTS = frozenset({"displacement", "normal"})
FAR = 1.0e7  # m: beyond this float64 positions lose the millimetres the inversion works in
Coordinate = Annotated[float, Strict(), Field(ge=-FAR, le=FAR, allow_inf_nan=False)]
ITERATIONS = 24
TOLERANCE = 1e-5  # m
MIN_DETERMINANT = 0.05


class QueryBody(BaseModel):
    model_config = ConfigDict(extra="forbid")

    t: StrictSimTime | None = None
    points: list[tuple[Coordinate, Coordinate]] = Field(min_length=1, description="world (x, y), m")


class _QuickJsonRequest(Request):
    """A request whose JSON body orjson reads (the json module took a 1 000-point query's half
    millisecond). What orjson refuses (NaN, Infinity, UTF-16, malformed JSON) the json module reads, or
    refuses, as before: the same values, the same errors. Only an integer past 64 bits, out of every
    field's range, reads as a float, which its error then quotes."""

    async def json(self) -> Any:
        if not hasattr(self, "_json"):
            body = await self.body()
            try:
                self._json = orjson.loads(body)
            except orjson.JSONDecodeError:
                self._json = json.loads(body)
        return self._json


class QueryRoute(APIRoute):
    """The query's route: FastAPI's parsing and validation of the body, its JSON read by orjson."""

    def get_route_handler(self) -> Callable[[Request], Awaitable[Response]]:
        handler = super().get_route_handler()

        async def quick_json(request: Request) -> Response:
            return await handler(_QuickJsonRequest(request.scope, request.receive))

        return quick_json


@dataclass(frozen=True)
class Surface:
    """Per-cascade displacement (dx, dy, h) and normal tiles with their patch sides. Only the texels
    around the points are read (in float64), so a query costs its points, not the grid."""

    displacement: tuple[np.ndarray, ...]
    normal: tuple[np.ndarray, ...]
    patches: tuple[float, ...]

    @classmethod
    def of(cls, frame: Frame) -> "Surface":
        cascades = sorted(frame.fields)
        displacement = tuple(frame.fields[c]["displacement"] for c in cascades)
        normal = tuple(frame.fields[c]["normal"] for c in cascades)
        return cls(displacement, normal, tuple(frame.patches[c] for c in cascades))

    def horizontal(self, x: np.ndarray, y: np.ndarray) -> "_Cells":
        """The displacement tiles' cells around the points (all cascades, summed by the caller)."""
        return _Cells(self.displacement, self.patches, x, y)


class _Cells:
    """The four texels around each point in every cascade's periodic (N, N, C) tile of side `patch`,
    in float64, and the bilinear interpolant there, per cascade and component: (cascades, C, points),
    points innermost, so that every operation runs along contiguous points. The cascades share N, so
    all but the gathers (by flat index: quicker than fancy indexing) work on every cascade at once."""

    def __init__(self, tiles: tuple[np.ndarray, ...], patches: tuple[float, ...], x: np.ndarray, y: np.ndarray) -> None:
        n, components = tiles[0].shape[0], tiles[0].shape[2]
        wrap = n - 1  # N is a power of two: i & wrap is i mod N, negative i included (two's complement)
        scale = n / np.asarray(patches)[:, None]
        self.scale = scale[:, None]
        u, v = x * scale, y * scale  # texels, unwrapped: the indices wrap, not the positions (np.mod is slow)
        cu, cv = np.floor(u), np.floor(v)
        i0, j0 = cu.astype(np.intp) & wrap, cv.astype(np.intp) & wrap
        self.fv = (v - cv)[:, None]
        fu = (u - cu)[:, None]
        i1, row0, row1 = (i0 + 1) & wrap, j0 * n, ((j0 + 1) & wrap) * n
        corners = np.stack([row0 + i0, row0 + i1, row1 + i0, row1 + i1], axis=1).reshape(len(tiles), 2, 2, -1)
        texels = np.empty((len(tiles), components, 2, 2, len(x)))  # (cascades, C, row, column, points)
        for into, tile, at in zip(texels, tiles, corners):  # reshape: a view, tiles are C-contiguous
            into[...] = tile.reshape(n * n, components).take(at, axis=0).transpose(3, 0, 1, 2)
        self.across = texels[:, :, :, 1] - texels[:, :, :, 0]  # along each row, top then bottom
        rows = self.across * fu[:, :, None]  # in place from here: fresh arrays cost more than the sums
        rows += texels[:, :, :, 0]
        self.down = rows[:, :, 1] - rows[:, :, 0]
        self.value = self.down * self.fv
        self.value += rows[:, :, 0]

    def along_x(self, components: int) -> np.ndarray:
        """The interpolant's slope along x of the first `components`, per cascade."""
        return (self.across[:, :components, 0] * (1 - self.fv) + self.across[:, :components, 1] * self.fv) * self.scale

    def along_y(self, components: int) -> np.ndarray:
        return self.down[:, :components] * self.scale


def invert(surface: Surface, px: np.ndarray, py: np.ndarray) -> tuple[np.ndarray, ...]:
    """x0, y0 with x0 + D(x0) = p, D(x0) (points, 3), and the residual |x0 + D(x0) - p| left, m. Each
    step works on the points not yet within TOLERANCE alone, with the exact derivatives of the bilinear
    interpolant it solves, all cascades summed; a point's D is the one its last step read."""
    x, y, displacement = px.copy(), py.copy(), np.empty((3, len(px)))
    todo = np.arange(len(px))
    for step in range(ITERATIONS + 1):
        tx, ty = x[todo], y[todo]
        cells = surface.horizontal(tx, ty)
        d = cells.value.sum(axis=0)
        displacement[:, todo] = d
        rx, ry = tx + d[0] - px[todo], ty + d[1] - py[todo]
        open_ = np.maximum(np.abs(rx), np.abs(ry)) >= TOLERANCE
        if not open_.any() or step == ITERATIONS:
            break
        along_x, along_y = cells.along_x(2).sum(axis=0), cells.along_y(2).sum(axis=0)
        if not open_.all():
            todo, rx, ry, along_x, along_y = todo[open_], rx[open_], ry[open_], along_x[:, open_], along_y[:, open_]
        a, b, c, e = 1.0 + along_x[0], along_y[0], along_x[1], 1.0 + along_y[1]
        det = a * e - b * c
        newton = det > MIN_DETERMINANT
        safe = np.where(newton, det, 1.0)
        x[todo] -= np.where(newton, (e * rx - b * ry) / safe, rx)
        y[todo] -= np.where(newton, (a * ry - c * rx) / safe, ry)
    return x, y, np.ascontiguousarray(displacement.T), np.hypot(x + displacement[0] - px, y + displacement[1] - py)


def answer(frame: Frame, points: list[tuple[float, float]]) -> dict:
    """A query's answer: per point height, displacement, normal, source x0 and residual (float64 arrays)."""
    p = np.fromiter(itertools.chain.from_iterable(points), np.float64, 2 * len(points)).reshape(-1, 2)
    surface = Surface.of(frame)
    x0, y0, displacement, residual = invert(surface, p[:, 0], p[:, 1])
    return {
        "t": frame.t, "frame": frame.index, "sea_version": frame.sea_version, "count": len(p),
        "height": np.ascontiguousarray(displacement[:, 2]), "displacement": displacement,
        "normal": _summed_normal(surface, x0, y0), "source": np.stack([x0, y0], axis=-1), "residual": residual,
    }


def encode(found: dict) -> bytes:
    """The JSON body of an answer; its arrays written by orjson straight from NumPy (tolist and the
    json module took most of a query's time)."""
    if not all(np.isfinite(v).all() for v in found.values() if isinstance(v, np.ndarray)):
        raise ValueError("a point query computed a value that is not finite")
    return orjson.dumps(found, option=orjson.OPT_SERIALIZE_NUMPY)


def _summed_normal(surface: Surface, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Slopes add across cascades: n = (-sum sx, -sum sy, 1) normalised, s = -(nx, ny) / nz of each."""
    n = _Cells(surface.normal, surface.patches, x, y).value
    slope = -(n[:, :2] / n[:, 2:3]).sum(axis=0)
    normal = np.ascontiguousarray(np.concatenate([-slope, np.ones((1, len(x)))]).T)
    return normal / np.linalg.norm(normal, axis=-1, keepdims=True)
