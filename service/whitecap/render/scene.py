"""What a renderer draws: the tiles of one time step (per cascade) and the sea figures lighting needs.
Built in-process from an Ocean, or from a running service's tiles."""

import math
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from whitecap.ocean import Ocean, bilinear
from whitecap.render.lighting import slope_moments, tile_slope_variance
from whitecap.render.mips import pyramid, sample_tile
from whitecap.render.projgrid import Bounds
from whitecap.render.tiling import TILING_GAIN, blend_gaussian, blend_surface, tiling_origin, tiling_reads
from whitecap.sea.constants import GRAVITY

CHANNELS = ("displacement", "normal", "foam")
BLENDS = {"displacement": blend_gaussian, "surface": blend_surface}
PM_HS_PER_U2 = 0.21 / GRAVITY  # fully developed Pierson-Moskowitz: Hs = 0.21 U^2 / g


@dataclass(frozen=True)
class CascadeTiles:
    patch: float  # m
    displacement: np.ndarray  # (N, N, 3) dx, dy, h
    normal: np.ndarray  # (N, N, 3) unit, z up
    foam: np.ndarray  # (N, N) whitecap coverage in [0, 1]

    def sample(self, name: str, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        return bilinear(getattr(self, name), self.patch, x, y)

    @property
    def texel(self) -> float:
        return self.patch / self.normal.shape[0]

    @cached_property
    def levels(self) -> dict[str, tuple[np.ndarray, ...]]:
        """Mip pyramids of what renderers filter: the displacement for the vertices, and for the pixels the
        "surface": slope moments (4) and foam coverage (1), one read for both."""
        surface = np.concatenate([slope_moments(self.normal), self.foam[..., None]], axis=-1)
        return {"displacement": pyramid(self.displacement), "surface": pyramid(surface)}

    def sample_lod(self, name: str, x: np.ndarray, y: np.ndarray, lod: np.ndarray) -> np.ndarray:
        return sample_tile(self.levels[name], self.patch, x, y, lod)


@dataclass(frozen=True)
class Scene:
    t: float
    cascades: tuple[CascadeTiles, ...]
    wind_speed: float  # m/s; the glint's slope variance tail (Cox-Munk)
    wind_direction: float  # degrees
    depth: float | None  # sea floor, m; None: deep
    hs: float  # m

    def bounds(self) -> Bounds:
        """Heights and horizontal reach of this frame: sums of each cascade's extremes (the coarsest's
        widened by what its blended reads can reach)."""
        gains = [TILING_GAIN] + [1.0] * (len(self.cascades) - 1)
        lower = sum(g * float(c.displacement[..., 2].min()) for g, c in zip(gains, self.cascades))
        upper = sum(g * float(c.displacement[..., 2].max()) for g, c in zip(gains, self.cascades))
        reach = sum(g * float(np.abs(c.displacement[..., :2]).max()) for g, c in zip(gains, self.cascades))
        return Bounds(min(lower, 0.0), max(upper, 0.0), reach)

    def read(self, index: int, name: str, base: np.ndarray, offset: np.ndarray, lod: np.ndarray | None = None
             ) -> np.ndarray:
        """Cascade `index`'s displacement or surface (see `levels`) at render-space points base (n, 2+) of
        the render space whose origin is at world `offset`, at level 0 or trilinearly at `lod`; the
        coarsest cascade (index 0) blends three translated reads so that it never repeats."""
        cascade = self.cascades[index]
        level = np.zeros(len(base)) if lod is None else lod

        def at(shift: np.ndarray) -> np.ndarray:
            return cascade.sample_lod(name, base[:, 0] + offset[0] + shift[..., 0], base[:, 1] + offset[1] + shift[..., 1], level)

        if index != 0:
            return at(np.zeros(2))
        weights, shifts = tiling_reads(base[:, :2], tiling_origin(offset, cascade.patch), cascade.patch)
        return BLENDS[name](weights, [at(shift) for shift in shifts])

    def slope_variance(self) -> np.ndarray:
        """(cascades, 2) mean-square slopes in x and y."""
        return np.array([tile_slope_variance(c.normal) for c in self.cascades])


def wind_for(wind_speed: float | None, hs: float) -> float:
    """The sea's wind, or the wind of a fully developed sea of this Hs when it has none."""
    if wind_speed is not None:
        return float(wind_speed)
    return math.sqrt(max(hs, 0.0) / PM_HS_PER_U2)


def cascade_tiles(patch: float, arrays: Mapping[str, np.ndarray]) -> CascadeTiles:
    """A cascade's tiles as float64; the foam of a cascade past the first, which the whole surface's foam
    leaves at zero, need not be given."""
    normal = np.asarray(arrays["normal"], float)
    foam = np.asarray(arrays["foam"], float) if "foam" in arrays else np.zeros(normal.shape[:2])
    return CascadeTiles(float(patch), np.asarray(arrays["displacement"], float), normal, foam)


def scene_from_ocean(ocean: Ocean, t: float) -> Scene:
    frame = ocean.frame(t, CHANNELS)  # foam too for every cascade: one launch sequence, the others' zeros
    cascades = tuple(cascade_tiles(frame.patches[c], f) for c, f in frame.fields.items())
    sea = ocean.sea
    hs = ocean.report().hs_grid
    return Scene(float(t), cascades, wind_for(sea.wind_speed_u10, hs), float(sea.wind_direction), sea.depth, hs)
