"""The clear sky: Preetham, Shirley and Smits' analytic daylight model (1999) for the sky's radiance, the sun
dimmed by the air it crosses, and the sky's spherical (latitude-longitude) projection, the texture the
water's reflections read (paper section 4). Mirrored by clients/web/js/sky.js.

Preetham: each of the CIE luminance Y and chromaticities x, y is its zenith value times Perez's
F(theta, gamma) / F(0, theta_sun), theta the view's zenith angle and gamma its angle to the sun, with
F = (1 + A e^(B / cos theta)) (1 + C e^(D gamma) + E cos^2 gamma) and A..E linear in the turbidity."""

import math
from dataclasses import dataclass

import numpy as np

from whitecap.render.mips import blend_levels, pyramid

RAYLEIGH_DEPTH = np.array([0.0464, 0.108, 0.265])  # zenith optical depth of air, per (R, G, B)
MIE_DEPTH = 0.012  # zenith optical depth of haze
SUN_IRRADIANCE = 20.0  # above the atmosphere, in the renderers' radiance unit
SUN_SOLID_ANGLE = 6.8e-5  # sr (0.27 degree radius)
HORIZON_AIRMASS = 0.04  # airmass = 1 / (max(z, 0) + this): about 25 at the horizon
SKY_MAP_SIZE = (128, 256)  # (rows, columns) of the latitude-longitude map

TURBIDITY = 2.5  # Preetham's T: a clear sky over the sea
PEREZ_SLOPE = np.array([[0.1787, -0.0193, -0.0167], [-0.3554, -0.0665, -0.0950], [-0.0227, -0.0004, -0.0079],
                        [0.1206, -0.0641, -0.0441], [-0.0670, -0.0033, -0.0109]])  # A..E per turbidity, for (Y, x, y)
PEREZ_OFFSET = np.array([[-1.4630, -0.2592, -0.2608], [0.4275, 0.0008, 0.0092], [5.3251, 0.2125, 0.2102],
                         [-2.5771, -0.8989, -1.6537], [0.3703, 0.0452, 0.0529]])
ZENITH_X = np.array([[0.00166, -0.00375, 0.00209, 0.0], [-0.02903, 0.06377, -0.03202, 0.00394],
                     [0.11693, -0.21196, 0.06052, 0.25886]])  # rows: T^2, T, 1; columns: theta_sun^3 .. 1
ZENITH_Y = np.array([[0.00275, -0.00610, 0.00317, 0.0], [-0.04214, 0.08970, -0.04153, 0.00516],
                     [0.15346, -0.26756, 0.06670, 0.26688]])
XYZ_TO_RGB = np.array([[3.2406, -1.5372, -0.4986], [-0.9689, 1.8758, 0.0415], [0.0557, -0.2040, 1.0570]])  # linear sRGB
LUMINANCE_UNIT = 8.0  # kcd/m^2 per radiance unit: near the real ratio of the sky to the sun (SUN_IRRADIANCE)
HORIZON_COSINE = 0.01  # added to cos(theta), so that e^(B / cos theta) stays finite at the horizon
TWILIGHT = 6.0  # degrees: below the horizon the model's sunset sky fades out over this much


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


def perez(cos_theta: np.ndarray, gamma: np.ndarray, cos_gamma: np.ndarray) -> np.ndarray:
    """F(theta, gamma) (..., 3) for (Y, x, y); below the horizon, the horizon's."""
    a, b, c, d, e = PEREZ_SLOPE * TURBIDITY + PEREZ_OFFSET
    cos_theta, gamma, cos_gamma = (np.asarray(q, float)[..., None] for q in (cos_theta, gamma, cos_gamma))
    return (1.0 + a * np.exp(b / (np.maximum(cos_theta, 0.0) + HORIZON_COSINE))) * (
        1.0 + c * np.exp(d * gamma) + e * cos_gamma * cos_gamma)


def sky_zenith(sun: np.ndarray) -> np.ndarray:
    """(Y, x, y) at the zenith over F(0, theta_sun), Y in radiance units: what F scales towards a direction.
    The sun's zenith angle stops at the horizon; past it, Y fades over TWILIGHT degrees."""
    t = TURBIDITY
    theta = math.acos(min(max(float(sun[2]), 0.0), 1.0))
    chi = (4.0 / 9.0 - t / 120.0) * (math.pi - 2.0 * theta)
    luminance = ((4.0453 * t - 4.9710) * math.tan(chi) - 0.2155 * t + 2.4192) / LUMINANCE_UNIT
    fade = min(max(1.0 + math.degrees(math.asin(min(max(float(sun[2]), -1.0), 0.0))) / TWILIGHT, 0.0), 1.0)
    powers, turbidity = np.array([theta**3, theta**2, theta, 1.0]), np.array([t * t, t, 1.0])
    zenith = np.array([luminance * fade, turbidity @ ZENITH_X @ powers, turbidity @ ZENITH_Y @ powers])
    return zenith / perez(1.0, theta, math.cos(theta))


def xyy_to_rgb(yxy: np.ndarray) -> np.ndarray:
    luminance, x, y = yxy[..., 0], yxy[..., 1], yxy[..., 2]
    xyz = np.stack([x / y * luminance, luminance, (1.0 - x - y) / y * luminance], axis=-1)
    return np.maximum(xyz @ XYZ_TO_RGB.T, 0.0)


def sky_radiance(direction: np.ndarray, sun: np.ndarray) -> np.ndarray:
    """Radiance (..., 3) of the sky along unit directions (..., 3); below the horizon, the horizon's."""
    mu = np.clip(direction @ sun, -1.0, 1.0)
    return xyy_to_rgb(sky_zenith(sun) * perez(direction[..., 2], np.arccos(mu), mu))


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
