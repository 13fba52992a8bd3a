"""A procedural clear sky (single scattering in a flat, homogeneous atmosphere), and its spherical
(latitude-longitude) projection, the texture the water's reflections read (paper section 4).
Mirrored by clients/web/js/sky.js."""

import math
from dataclasses import dataclass

import numpy as np

from whitecap.render.mips import blend_levels, pyramid

RAYLEIGH_DEPTH = np.array([0.0464, 0.108, 0.265])  # zenith optical depth of air, per (R, G, B)
MIE_DEPTH = 0.012  # zenith optical depth of haze
MIE_G = 0.76  # Henyey-Greenstein asymmetry of haze
SUN_IRRADIANCE = 20.0  # above the atmosphere, in the renderers' radiance unit
SUN_SOLID_ANGLE = 6.8e-5  # sr (0.27 degree radius)
HORIZON_AIRMASS = 0.04  # airmass = 1 / (max(z, 0) + this): about 25 at the horizon
SKY_MAP_SIZE = (128, 256)  # (rows, columns) of the latitude-longitude map


@dataclass(frozen=True)
class Sun:
    elevation: float = 25.0  # degrees above the horizon
    azimuth: float = 0.0  # degrees from +x towards +y

    @property
    def direction(self) -> np.ndarray:
        e, a = math.radians(self.elevation), math.radians(self.azimuth)
        return np.array([math.cos(e) * math.cos(a), math.cos(e) * math.sin(a), math.sin(e)])


def airmass(z: np.ndarray) -> np.ndarray:
    return 1.0 / (np.maximum(z, 0.0) + HORIZON_AIRMASS)


def sun_transmittance(sun: np.ndarray) -> np.ndarray:
    return np.exp(-(RAYLEIGH_DEPTH + MIE_DEPTH) * airmass(sun[2]))


def sun_irradiance(sun: np.ndarray) -> np.ndarray:
    """Irradiance of the sun at sea level on a plane facing it: L_sun * Omega_sun of eq. 30."""
    return SUN_IRRADIANCE * sun_transmittance(sun)


def sky_radiance(direction: np.ndarray, sun: np.ndarray) -> np.ndarray:
    """Radiance (..., 3) of the sky along unit directions (..., 3); below the horizon, the horizon's."""
    mu = np.clip(direction @ sun, -1.0, 1.0)[..., None]
    rayleigh = 3.0 / (16.0 * math.pi) * (1.0 + mu * mu)
    mie = (1.0 - MIE_G**2) / (4.0 * math.pi * (1.0 + MIE_G**2 - 2.0 * MIE_G * mu) ** 1.5)
    depth = RAYLEIGH_DEPTH + MIE_DEPTH
    scattered = (rayleigh * RAYLEIGH_DEPTH + mie * MIE_DEPTH) / depth
    column = 1.0 - np.exp(-depth * airmass(direction[..., 2])[..., None])
    # NOTE: sky light scatters high up, so it crosses about half the air the direct sun does.
    return SUN_IRRADIANCE * np.sqrt(sun_transmittance(sun)) * scattered * column


def map_directions(rows: int, columns: int) -> np.ndarray:
    """Unit directions at the texel centres of the latitude-longitude map: row 0 is the zenith,
    the last row the nadir, column 0 starts at azimuth 0 (+x)."""
    polar = (np.arange(rows) + 0.5) / rows * math.pi
    azimuth = (np.arange(columns) + 0.5) / columns * 2.0 * math.pi
    p, a = np.meshgrid(polar, azimuth, indexing="ij")
    return np.stack([np.sin(p) * np.cos(a), np.sin(p) * np.sin(a), np.cos(p)], axis=-1)


def sky_map(sun: np.ndarray, size: tuple[int, int] = SKY_MAP_SIZE) -> np.ndarray:
    return sky_radiance(map_directions(*size), sun)


def sample_map(sky: np.ndarray, direction: np.ndarray) -> np.ndarray:
    """Bilinear read of the map along directions, wrapping in azimuth (the shaders' texture())."""
    rows, columns = sky.shape[:2]
    polar = np.arccos(np.clip(direction[..., 2], -1.0, 1.0)) / math.pi * rows - 0.5
    azimuth = np.mod(np.arctan2(direction[..., 1], direction[..., 0]), 2.0 * math.pi) / (2.0 * math.pi) * columns - 0.5
    r0 = np.floor(polar)
    c0 = np.floor(azimuth)
    fr, fc = (polar - r0)[..., None], (azimuth - c0)[..., None]
    r0 = r0.astype(int)
    c0 = c0.astype(int)
    ra, rb = np.clip(r0, 0, rows - 1), np.clip(r0 + 1, 0, rows - 1)
    ca, cb = c0 % columns, (c0 + 1) % columns
    top = sky[ra, ca] * (1 - fc) + sky[ra, cb] * fc
    bottom = sky[rb, ca] * (1 - fc) + sky[rb, cb] * fc
    return top * (1 - fr) + bottom * fr


def sky_levels(sun: np.ndarray, size: tuple[int, int] = SKY_MAP_SIZE) -> tuple[np.ndarray, ...]:
    """The map and its mip pyramid: reflections read it blurred by the slopes the pixel does not resolve."""
    return pyramid(sky_map(sun, size))


def sample_sky(levels: tuple[np.ndarray, ...], direction: np.ndarray, lod: np.ndarray) -> np.ndarray:
    """Trilinear read of the pyramid along directions (..., 3) at levels of detail (...)."""
    flat = direction.reshape(-1, 3)
    out = blend_levels(lambda level, at: sample_map(levels[level], flat[at]), np.ravel(lod), len(levels), (len(flat), 3))
    return out.reshape(direction.shape)


def sun_disc(direction: np.ndarray, sun: np.ndarray) -> np.ndarray:
    """The sun's own disc, for views of the sky (reflections get the sun through the glint BRDF)."""
    inside = (direction @ sun > math.cos(math.radians(0.27)))[..., None]
    return np.where(inside, sun_irradiance(sun) / SUN_SOLID_ANGLE, 0.0)
