"""Point queries: the displaced surface above world points, all cascades summed, periodic.

The surface is X(x0) = x0 + D(x0) horizontally with height h(x0). For a world point p we solve
x0 + D(x0) = p by Newton steps on the bilinear-sampled fields (falling back to the fixed-point step
x0 <- p - D(x0) where the surface nearly folds), then report h, D and the normal at x0.
"""

from dataclasses import dataclass
from typing import Annotated

import numpy as np
import orjson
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

    def horizontal(self, x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(dx, dy, h) at the points, and their slopes along x and along y, all cascades summed: the
        exact derivatives of the bilinear interpolant that the inversion solves."""
        cells = _Cells(self.displacement, self.patches, x, y)
        return cells.value().sum(axis=0), cells.along_x().sum(axis=0), cells.along_y().sum(axis=0)


class _Cells:
    """The four texels around each point in every cascade's periodic (N, N, C) tile of side `patch`,
    in float64, and the bilinear interpolant there, per cascade: (cascades, points, components).
    The cascades share N, so all but the gathers (by flat index: quicker than fancy indexing) work
    on every cascade at once."""

    def __init__(self, tiles: tuple[np.ndarray, ...], patches: tuple[float, ...], x: np.ndarray, y: np.ndarray) -> None:
        n = tiles[0].shape[0]
        patch = np.asarray(patches)[:, None]
        scale = n / patch
        self.scale = scale[..., None]
        u, v = np.mod(x, patch) * scale, np.mod(y, patch) * scale
        cu, cv = np.floor(u), np.floor(v)
        i0, j0 = cu.astype(np.intp) % n, cv.astype(np.intp) % n
        self.fu, self.fv = (u - cu)[..., None], (v - cv)[..., None]
        i1, row0, row1 = (i0 + 1) % n, j0 * n, (j0 + 1) % n * n
        corners = np.stack([row0 + i0, row0 + i1, row1 + i0, row1 + i1], axis=1)  # (cascades, 4, points)
        texels = np.stack([tile.reshape(n * n, -1).take(at.ravel(), axis=0)  # reshape: a view, tiles are C-contiguous
                           for tile, at in zip(tiles, corners)]).astype(np.float64)
        self.t00, self.t01, self.t10, self.t11 = texels.reshape(len(tiles), 4, len(x), -1).transpose(1, 0, 2, 3)
        self.top = self.t00 + (self.t01 - self.t00) * self.fu
        self.bottom = self.t10 + (self.t11 - self.t10) * self.fu

    def value(self) -> np.ndarray:
        return self.top + (self.bottom - self.top) * self.fv

    def along_x(self) -> np.ndarray:
        return ((self.t01 - self.t00) * (1 - self.fv) + (self.t11 - self.t10) * self.fv) * self.scale

    def along_y(self) -> np.ndarray:
        return (self.bottom - self.top) * self.scale


def invert(surface: Surface, px: np.ndarray, py: np.ndarray) -> tuple[np.ndarray, ...]:
    """x0, y0 with x0 + D(x0) = p, D(x0), and the residual |x0 + D(x0) - p| left, m. Each step works on
    the points not yet within TOLERANCE alone; a point's D is the one its last step read."""
    x, y, displacement = px.copy(), py.copy(), np.empty((len(px), 3))
    todo = np.arange(len(px))
    for step in range(ITERATIONS + 1):
        tx, ty = x[todo], y[todo]
        d, along_x, along_y = surface.horizontal(tx, ty)
        displacement[todo] = d
        rx, ry = tx + d[:, 0] - px[todo], ty + d[:, 1] - py[todo]
        open_ = np.maximum(np.abs(rx), np.abs(ry)) >= TOLERANCE
        if not open_.any() or step == ITERATIONS:
            break
        todo, rx, ry, along_x, along_y = todo[open_], rx[open_], ry[open_], along_x[open_], along_y[open_]
        a, b, c, e = 1.0 + along_x[:, 0], along_y[:, 0], along_x[:, 1], 1.0 + along_y[:, 1]
        det = a * e - b * c
        newton = det > MIN_DETERMINANT
        safe = np.where(newton, det, 1.0)
        x[todo] -= np.where(newton, (e * rx - b * ry) / safe, rx)
        y[todo] -= np.where(newton, (a * ry - c * rx) / safe, ry)
    return x, y, displacement, np.hypot(x + displacement[:, 0] - px, y + displacement[:, 1] - py)


def answer(frame: Frame, points: list[tuple[float, float]]) -> dict:
    """A query's answer: per point height, displacement, normal, source x0 and residual (float64 arrays)."""
    p = np.asarray(points, np.float64)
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
    n = _Cells(surface.normal, surface.patches, x, y).value()
    slope = -(n[..., :2] / n[..., 2:3]).sum(axis=0)
    normal = np.concatenate([-slope, np.ones((len(x), 1))], axis=-1)
    return normal / np.linalg.norm(normal, axis=-1, keepdims=True)
