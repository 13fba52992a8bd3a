"""Point queries: the displaced surface above world points, all cascades summed, periodic.

The surface is X(x0) = x0 + D(x0) horizontally with height h(x0). For a world point p we solve
x0 + D(x0) = p by Newton steps on the bilinear-sampled fields (falling back to the fixed-point step
x0 <- p - D(x0) where the surface nearly folds), then report h, D and the normal at x0.
"""

from dataclasses import dataclass
from typing import Annotated

import numpy as np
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

    def sample(self, tiles: tuple[np.ndarray, ...], x: np.ndarray, y: np.ndarray) -> np.ndarray:
        return sum(_Cell(tile, patch, x, y).value() for tile, patch in zip(tiles, self.patches))  # type: ignore[return-value]

    def horizontal(self, x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(dx, dy) at the points, and their slopes along x and along y, all cascades summed: the
        exact derivatives of the bilinear interpolant that the inversion solves."""
        value, along_x, along_y = np.zeros((len(x), 2)), np.zeros((len(x), 2)), np.zeros((len(x), 2))
        for tile, patch in zip(self.displacement, self.patches):
            cell = _Cell(tile, patch, x, y, components=2)
            value += cell.value()
            along_x += cell.along_x()
            along_y += cell.along_y()
        return value, along_x, along_y


class _Cell:
    """The four texels around each point of a periodic (N, N, C) tile of side `patch`, in float64, and
    the bilinear interpolant there (gathered by flat index: quicker than fancy indexing in two axes)."""

    def __init__(self, tile: np.ndarray, patch: float, x: np.ndarray, y: np.ndarray, components: int = 3) -> None:
        n = tile.shape[0]
        self.scale = n / patch
        u, v = np.mod(x, patch) * self.scale, np.mod(y, patch) * self.scale
        cu, cv = np.floor(u), np.floor(v)
        i0, j0 = cu.astype(np.intp) % n, cv.astype(np.intp) % n
        self.fu, self.fv = (u - cu)[:, None], (v - cv)[:, None]
        i1, j1 = (i0 + 1) % n, (j0 + 1) % n
        flat = tile.reshape(n * n, -1)  # a view: the live and archive tiles are C-contiguous
        self.t00, self.t01, self.t10, self.t11 = (flat.take(j * n + i, axis=0)[:, :components].astype(np.float64)
                                                  for j, i in ((j0, i0), (j0, i1), (j1, i0), (j1, i1)))
        self.top = self.t00 + (self.t01 - self.t00) * self.fu
        self.bottom = self.t10 + (self.t11 - self.t10) * self.fu

    def value(self) -> np.ndarray:
        return self.top + (self.bottom - self.top) * self.fv

    def along_x(self) -> np.ndarray:
        return ((self.t01 - self.t00) * (1 - self.fv) + (self.t11 - self.t10) * self.fv) * self.scale

    def along_y(self) -> np.ndarray:
        return (self.bottom - self.top) * self.scale


def invert(surface: Surface, px: np.ndarray, py: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """x0, y0 with x0 + D(x0) = p, and the residual |x0 + D(x0) - p| left, m."""
    x, y = px.copy(), py.copy()
    for _ in range(ITERATIONS):
        d, along_x, along_y = surface.horizontal(x, y)
        rx, ry = x + d[:, 0] - px, y + d[:, 1] - py
        if max(np.abs(rx).max(), np.abs(ry).max()) < TOLERANCE:
            break
        a, b, c, e = 1.0 + along_x[:, 0], along_y[:, 0], along_x[:, 1], 1.0 + along_y[:, 1]
        det = a * e - b * c
        newton = det > MIN_DETERMINANT
        safe = np.where(newton, det, 1.0)
        x = x - np.where(newton, (e * rx - b * ry) / safe, rx)
        y = y - np.where(newton, (a * ry - c * rx) / safe, ry)
    d = surface.sample(surface.displacement, x, y)
    return x, y, np.hypot(x + d[:, 0] - px, y + d[:, 1] - py)


def answer(frame: Frame, points: list[tuple[float, float]]) -> dict:
    """The JSON body of a query: per point height, displacement, normal, source x0 and residual."""
    p = np.asarray(points, np.float64)
    surface = Surface.of(frame)
    x0, y0, residual = invert(surface, p[:, 0], p[:, 1])
    displacement = surface.sample(surface.displacement, x0, y0)
    normal = _summed_normal(surface, x0, y0)
    return {
        "t": frame.t, "frame": frame.index, "sea_version": frame.sea_version, "count": len(p),
        "height": displacement[:, 2].tolist(), "displacement": displacement.tolist(), "normal": normal.tolist(),
        "source": np.stack([x0, y0], axis=-1).tolist(), "residual": residual.tolist(),
    }


def _summed_normal(surface: Surface, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Slopes add across cascades: n = (-sum sx, -sum sy, 1) normalised, s = -(nx, ny) / nz of each."""
    slope = np.zeros((len(x), 2))
    for tile, patch in zip(surface.normal, surface.patches):
        n = _Cell(tile, patch, x, y).value()
        slope -= n[:, :2] / n[:, 2:3]
    normal = np.concatenate([-slope, np.ones((len(x), 1))], axis=-1)
    return normal / np.linalg.norm(normal, axis=-1, keepdims=True)
