"""Point queries: the displaced surface above world points, all cascades summed, periodic.

The surface is X(x0) = x0 + D(x0) horizontally with height h(x0). For a world point p we solve
x0 + D(x0) = p by Newton steps on the bilinear-sampled fields (falling back to the fixed-point step
x0 <- p - D(x0) where the surface nearly folds), then report h, D and the normal at x0.
"""

from dataclasses import dataclass
from typing import Annotated

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, Strict

from whitecap.ocean import bilinear
from whitecap.server.inputs import StrictSimTime
from whitecap.server.simulation import SimFrame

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
    """Per-cascade displacement (dx, dy, h) and normal tiles with their patch sides."""

    displacement: tuple[np.ndarray, ...]
    normal: tuple[np.ndarray, ...]
    gradient: tuple[np.ndarray, ...]  # (N, N, 4): d dx/dx, d dx/dy, d dy/dx, d dy/dy per cascade
    patches: tuple[float, ...]

    @classmethod
    def of(cls, frame: SimFrame) -> "Surface":
        cascades = sorted(frame.fields)
        displacement = tuple(np.asarray(frame.fields[c]["displacement"], np.float64) for c in cascades)
        patches = tuple(frame.patches[c] for c in cascades)
        gradient = tuple(_gradient(d[..., :2], p / d.shape[0]) for d, p in zip(displacement, patches))
        normal = tuple(np.asarray(frame.fields[c]["normal"], np.float64) for c in cascades)
        return cls(displacement, normal, gradient, patches)

    def sample(self, tiles: tuple[np.ndarray, ...], x: np.ndarray, y: np.ndarray) -> np.ndarray:
        return sum(bilinear(tile, patch, x, y) for tile, patch in zip(tiles, self.patches))  # type: ignore[return-value]


def _gradient(d: np.ndarray, spacing: float) -> np.ndarray:
    """Central periodic differences of (dx, dy), flattened as out[..., 2 i + j] = d D_i / d x_j."""
    ddx = (np.roll(d, -1, axis=1) - np.roll(d, 1, axis=1)) / (2.0 * spacing)
    ddy = (np.roll(d, -1, axis=0) - np.roll(d, 1, axis=0)) / (2.0 * spacing)
    return np.stack([ddx, ddy], axis=-1).reshape(*d.shape[:2], 4)


def invert(surface: Surface, px: np.ndarray, py: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """x0, y0 with x0 + D(x0) = p, and the residual |x0 + D(x0) - p| left, m."""
    x, y = px.copy(), py.copy()
    for _ in range(ITERATIONS):
        d = surface.sample(surface.displacement, x, y)
        rx, ry = x + d[:, 0] - px, y + d[:, 1] - py
        if max(np.abs(rx).max(), np.abs(ry).max()) < TOLERANCE:
            break
        g = surface.sample(surface.gradient, x, y)
        a, b, c, e = 1.0 + g[:, 0], g[:, 1], g[:, 2], 1.0 + g[:, 3]
        det = a * e - b * c
        newton = det > MIN_DETERMINANT
        safe = np.where(newton, det, 1.0)
        x = x - np.where(newton, (e * rx - b * ry) / safe, rx)
        y = y - np.where(newton, (a * ry - c * rx) / safe, ry)
    d = surface.sample(surface.displacement, x, y)
    return x, y, np.hypot(x + d[:, 0] - px, y + d[:, 1] - py)


def answer(frame: SimFrame, points: list[tuple[float, float]]) -> dict:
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
        n = bilinear(tile, patch, x, y)
        slope -= n[:, :2] / n[:, 2:3]
    normal = np.concatenate([-slope, np.ones((len(x), 1))], axis=-1)
    return normal / np.linalg.norm(normal, axis=-1, keepdims=True)
