"""Shared test vectors of the water lighting: per sun and sea floor, pixels (slope, unresolved slope
variance, view, level, foam) in and radiance out; per sun and eye altitude, the sky along directions, the
air's aerial perspective and the distance to the curved sea; written by this module and checked by both
tests/render/test_render_lighting.py and the GLSL twin in headless Chromium (tests/render/lighting_parity.html).
Regenerate: python -m whitecap.render.lighting_vectors tests/render/lighting_vectors.json"""

import json
import math
import sys
from pathlib import Path

import numpy as np

from whitecap.render.atmosphere import aerial_perspective, horizon_dip_sine, sea_distance
from whitecap.render.foam_detail import foam_cover, foam_detail, lattice_offset
from whitecap.render.lighting import Optics, Surface, shade_water, tonemap
from whitecap.render.sky import Sun, sky_levels, sky_radiance

SUNS = ((25.0, 0.0), (4.0, 130.0), (70.0, 250.0), (-3.0, 40.0))  # (elevation, azimuth), degrees
DEPTHS = (None, 6.0)
PIXELS = 48  # per sun and depth
SEED = 20261215


def pixels(rng: np.random.Generator) -> Surface:
    """Views from grazing to steep, slopes up to 0.6, variances from glassy to a gale's, some foam."""
    elevation = np.radians(np.concatenate([rng.uniform(0.2, 3.0, PIXELS // 2), rng.uniform(3.0, 85.0, PIXELS // 2)]))
    azimuth = rng.uniform(0.0, 2.0 * math.pi, PIXELS)
    view = np.stack([np.cos(elevation) * np.cos(azimuth), np.cos(elevation) * np.sin(azimuth), np.sin(elevation)], axis=-1)
    slope = rng.normal(0.0, 0.2, (PIXELS, 2)).clip(-0.6, 0.6)
    variance = np.exp(rng.uniform(np.log(1e-4), np.log(0.05), (PIXELS, 2)))
    level = rng.uniform(-3.0, 3.0, PIXELS)
    foam = np.where(rng.uniform(size=PIXELS) < 0.3, rng.uniform(size=PIXELS), 0.0)
    return Surface(slope, variance, view, level, foam)


def vectors() -> list[dict]:
    rng = np.random.default_rng(SEED)
    optics = Optics()
    cases = []
    for elevation, azimuth in SUNS:
        sun = Sun(elevation, azimuth)
        sky = sky_levels(sun.direction)
        for depth in DEPTHS:
            surface = pixels(rng)
            radiance = shade_water(surface, sun.direction, sky, np.zeros(2), optics, depth)
            cases.append({
                "sun": [elevation, azimuth], "depth": depth,
                "slope": surface.slope.tolist(), "variance": surface.variance.tolist(), "view": surface.view.tolist(),
                "level": surface.level.tolist(), "foam": surface.foam.tolist(),
                "radiance": radiance.tolist(), "display": tonemap(radiance, optics.exposure).tolist(),
            })
    return cases


FOAM_CASES = (((0.0, 0.0), 0.0), ((1.0e6, -4.0e5), 37.0), ((-2.5e4, 7.7e3), 250.0))  # (world offset, wind direction)


def foam_vectors() -> list[dict]:
    """The foam streaks at render-space points: detail noise and the cover it gives a coverage and footprint."""
    rng = np.random.default_rng(SEED + 1)
    cases = []
    for offset, wind in FOAM_CASES:
        base = rng.uniform(-60.0, 60.0, (PIXELS, 2))
        coverage = np.concatenate([rng.uniform(0.0, 0.1, PIXELS // 2), rng.uniform(0.0, 1.0, PIXELS // 2)])
        footprint = np.exp(rng.uniform(np.log(0.01), np.log(2.0), PIXELS))
        detail = foam_detail(base, lattice_offset(np.array(offset), wind), wind)
        cases.append({"offset": list(offset), "wind_direction": wind, "base": base.tolist(), "coverage": coverage.tolist(),
                      "footprint": footprint.tolist(), "detail": detail.tolist(),
                      "cover": foam_cover(coverage, detail, footprint).tolist()})
    return cases


ALTITUDES = (3.0, 50.0, 5000.0)  # m


def unit_vectors(rng: np.random.Generator, count: int) -> np.ndarray:
    v = rng.normal(size=(count, 3))
    return v / np.linalg.norm(v, axis=1, keepdims=True)


def air_vectors() -> list[dict]:
    """The sky along directions all round, then for eyes at ALTITUDES radiance seen through the air at
    distances of 10 m to 300 km, and the distance to the sea along rays below the horizon."""
    rng = np.random.default_rng(SEED + 2)
    cases = []
    for elevation, azimuth in SUNS:
        sun = Sun(elevation, azimuth).direction
        for altitude in ALTITUDES:
            directions = unit_vectors(rng, PIXELS)
            directions[:4] = [sun, (sun + [0.0, 0.0, 0.02]) / np.linalg.norm(sun + [0.0, 0.0, 0.02]),
                              [0.0, 0.0, 1.0], [0.0, 0.0, -1.0]]
            radiance = rng.uniform(0.0, 2.0, (PIXELS, 3))
            distance = np.exp(rng.uniform(np.log(10.0), np.log(3e5), PIXELS))
            down = horizon_dip_sine(altitude) + np.exp(rng.uniform(np.log(1e-5), 0.0, PIXELS))
            down = np.minimum(down, 1.0)
            cases.append({"sun": [elevation, azimuth], "altitude": altitude, "direction": directions.tolist(),
                          "sky": sky_radiance(directions, sun).tolist(), "radiance": radiance.tolist(),
                          "distance": distance.tolist(),
                          "hazed": aerial_perspective(radiance, directions, distance, sun, altitude).tolist(),
                          "down": down.tolist(), "sea_distance": sea_distance(down, altitude).tolist()})
    return cases


def main(argv: list[str]) -> int:
    Path(argv[0]).write_text(json.dumps({"cases": vectors(), "foam": foam_vectors(), "air": air_vectors()}) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
