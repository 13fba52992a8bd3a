"""The paper's water lighting (section 4, steps 8-10), vectorised over pixels; mirrored by the GLSL in
clients/web/js/shaders/lighting.js.

    I = F L_sky + (1 - F) L_sea + I_sun,  then foam layers blended over it by the foam tile,

F: Schlick's Fresnel; L_sky: the sky map along the reflected ray; L_sea: light scattered up out of the
water, attenuated by depth; I_sun: Bruneton's Gaussian-slope glint (eq. 30) whose slope variance
follows eq. 35, sigma^2 = lerp(a, b, log2(C / v_z)), v the unit vector to the eye, applied per
cascade with C its pixel footprint in texels (see `unresolved`).
"""

import math
from dataclasses import dataclass

import numpy as np

from whitecap.render.sky import sample_map, sun_irradiance

WATER_R0 = 0.02  # reflectance of water at normal incidence
WATER_IOR = 1.333
MIN_SLOPE_VARIANCE = 2e-4  # per axis; keeps the glint lobe finite for a glassy sea


@dataclass(frozen=True)
class Optics:
    extinction: tuple[float, float, float] = (0.40, 0.07, 0.05)  # c of step 9, 1/m per (R, G, B)
    scatter_albedo: tuple[float, float, float] = (0.002, 0.012, 0.020)  # L_fog per unit downwelling light
    bottom_albedo: tuple[float, float, float] = (0.45, 0.40, 0.30)  # sand, when the sea has a depth
    foam_albedo: float = 0.85
    exposure: float = 1.2


@dataclass(frozen=True)
class Roughness:
    """Slope variances (x, y) for the glint: `floor` is always in the BRDF (what the tiles shown lack),
    `cascades[c]` moves from cascade c's normals into it as the pixel stops resolving that cascade."""

    floor: tuple[float, float]
    cascades: tuple[tuple[float, float], ...]


def cox_munk(wind_speed: float, wind_direction: float) -> np.ndarray:
    """Mean-square slopes (x, y) of a clean sea surface (Cox & Munk 1954), rotated into world axes."""
    upwind, crosswind = 3.16e-3 * wind_speed, 0.003 + 1.92e-3 * wind_speed
    c, s = math.cos(math.radians(wind_direction)), math.sin(math.radians(wind_direction))
    return np.array([upwind * c * c + crosswind * s * s, upwind * s * s + crosswind * c * c])


def tile_slope_variance(normal: np.ndarray) -> np.ndarray:
    """Mean-square slopes (x, y) that one cascade's normal tile holds: slope = -n_xy / n_z."""
    n = np.asarray(normal, float).reshape(-1, 3)
    slopes = -n[:, :2] / np.maximum(n[:, 2:], 1e-3)
    return np.mean(slopes * slopes, axis=0)


def roughness(shown: np.ndarray, dropped: np.ndarray, wind_speed: float, wind_direction: float) -> Roughness:
    """shown: (C, 2) slope variances of the cascades drawn; dropped: (2,) those of the cascades left out.
    What the simulation lacks (Cox-Munk minus all tiles, at least 5 % of Cox-Munk) and the dropped
    cascades form the floor."""
    shown = np.asarray(shown, float).reshape(-1, 2)
    total = cox_munk(wind_speed, wind_direction)
    tail = np.maximum(total - shown.sum(axis=0) - dropped, 0.05 * total)
    floor = np.maximum(tail + dropped, MIN_SLOPE_VARIANCE)
    return Roughness(tuple(floor), tuple(tuple(c) for c in shown))  # type: ignore[arg-type]


def unresolved(footprint: np.ndarray, view_z: np.ndarray, texel: float) -> np.ndarray:
    """Eq. 35's lerp parameter log2(C / v_z), clamped to [0, 1], with C the pixel's footprint in units
    of two texels of the cascade: 0 while its normals are resolved, 1 once a pixel covers 4 texels."""
    return np.clip(np.log2(footprint / (2.0 * texel * np.maximum(view_z, 1e-3))), 0.0, 1.0)


def schlick(cosine: np.ndarray) -> np.ndarray:
    return WATER_R0 + (1.0 - WATER_R0) * (1.0 - np.clip(cosine, 0.0, 1.0)) ** 5


def erfc(x: np.ndarray) -> np.ndarray:
    """Bruneton's approximation of erfc for x >= 0, shared with the shaders."""
    return 2.0 * np.exp(-x * x) / (2.319 * x + np.sqrt(4.0 + 1.52 * x * x))


def smith_lambda(cosine: np.ndarray, sigma2: np.ndarray) -> np.ndarray:
    """Eq. 31 with eq. 32's a = (2 sigma^2 tan^2 theta)^(-1/2)."""
    a = cosine / np.sqrt(np.maximum(1.0 - cosine * cosine, 1e-12) * 2.0 * sigma2)
    return np.maximum((np.exp(-a * a) - a * math.sqrt(math.pi) * erfc(a)) / (2.0 * a * math.sqrt(math.pi)), 0.0)


def dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.sum(a * b, axis=-1)


def normalise(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def tangent_frame(n: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Axes of the slope distribution around n, aligned with world x and y."""
    ty = normalise(np.cross(n, np.broadcast_to([1.0, 0.0, 0.0], n.shape)))
    return np.cross(ty, n), ty


def projected_variance(direction: np.ndarray, tx: np.ndarray, ty: np.ndarray, sigma2: np.ndarray) -> np.ndarray:
    """sigma_x^2 cos^2 phi + sigma_y^2 sin^2 phi, phi the azimuth of the direction in the frame."""
    x, y = dot(direction, tx), dot(direction, ty)
    cos2 = x * x / np.maximum(x * x + y * y, 1e-12)
    return sigma2[..., 0] * cos2 + sigma2[..., 1] * (1.0 - cos2)


def glint(n: np.ndarray, v: np.ndarray, sun: np.ndarray, sigma2: np.ndarray) -> np.ndarray:
    """Eq. 30 without L_sun Omega_sun: Fresnel times the slope pdf at the half vector (eq. 33), over
    4 h_z^4 cos(theta_v) (1 + Lambda_v + Lambda_l)."""
    tx, ty = tangent_frame(n)
    h = normalise(v + sun)
    hz = np.maximum(dot(h, n), 1e-4)
    zeta_x, zeta_y = dot(h, tx) / hz, dot(h, ty) / hz
    sx, sy = sigma2[..., 0], sigma2[..., 1]
    p = np.exp(-0.5 * (zeta_x**2 / sx + zeta_y**2 / sy)) / (2.0 * math.pi * np.sqrt(sx * sy))
    zl, zv = np.maximum(dot(sun, n), 0.01), np.maximum(dot(v, n), 0.01)
    shadow = 1.0 + smith_lambda(zl, projected_variance(sun, tx, ty, sigma2)) + smith_lambda(
        zv, projected_variance(v, tx, ty, sigma2))
    lit = dot(sun, n) > 0.0
    return np.where(lit, schlick(dot(v, h)) * p / (4.0 * hz**4 * zv * shadow), 0.0)


def refract_up(v: np.ndarray, n: np.ndarray) -> np.ndarray:
    """|z| of the refracted view ray inside the water (the cosine of its path with the vertical)."""
    cos_i = np.clip(dot(v, n), 0.0, 1.0)
    sin_t2 = (1.0 - cos_i**2) / WATER_IOR**2
    cos_t = np.sqrt(1.0 - sin_t2)
    t = -v / WATER_IOR + (cos_i / WATER_IOR - cos_t)[..., None] * n
    return np.maximum(np.abs(t[..., 2]), 0.05)


def sea_radiance(level: np.ndarray, path_z: np.ndarray, downwelling: np.ndarray, optics: Optics,
                 depth: float | None) -> np.ndarray:
    """Step 9: light scattered towards the eye by the water under a surface point at height `level`,
    along a refracted path of vertical cosine path_z, plus the sea floor's when it has one. Downwelling
    light decays as e^{-c depth}; integrating scatter along the path gives e^{-c s0} (1 - e^{-c(1+d)l})/(1+d)."""
    c = np.asarray(optics.extinction)
    below = np.maximum(-level, -2.0)[..., None]  # depth of the surface point under the mean level
    d = path_z[..., None]
    length = np.inf if depth is None else np.maximum(depth - below, 0.0) / d
    spread = 1.0 - np.exp(-c * (1.0 + d) * length)
    inscatter = np.exp(-c * below) * spread / (1.0 + d)
    radiance = np.asarray(optics.scatter_albedo) * downwelling * inscatter
    if depth is not None:
        attenuation = np.exp(-c * (below + length * d + length))
        radiance = radiance + np.asarray(optics.bottom_albedo) / math.pi * downwelling * attenuation
    return radiance


def sky_irradiance(sky: np.ndarray) -> np.ndarray:
    """Irradiance from the sky on a level surface, taken as pi times the upper half's mean radiance."""
    return math.pi * sky[: sky.shape[0] // 2].reshape(-1, 3).mean(axis=0)


def downwelling(sun: np.ndarray, sky: np.ndarray) -> np.ndarray:
    return sun_irradiance(sun) * max(float(sun[2]), 0.0) + sky_irradiance(sky)


@dataclass(frozen=True)
class Surface:
    """What the fragment stage knows about each pixel of water."""

    slopes: np.ndarray  # (C, ..., 2) each shown cascade's slope from its normal tile
    fade: np.ndarray  # (C, ...) eq. 35's lerp parameter per cascade
    view: np.ndarray  # (..., 3) unit vector to the eye
    level: np.ndarray  # (...,) displaced height, m
    foam: np.ndarray  # (...,) foam tile value in [0, 1]
    foam_pattern: np.ndarray | None = None  # (...,) in [0, 1]: the streak layer's texture

    def normal_and_variance(self, rough: Roughness) -> tuple[np.ndarray, np.ndarray]:
        """The resolved normal and the BRDF's slope variance: each cascade's slopes move from the first
        to the second as the pixel stops resolving them (Bruneton's geometry-to-BRDF transition)."""
        kept = 1.0 - self.fade[..., None]
        slope = np.sum(kept * self.slopes, axis=0) if len(self.slopes) else np.zeros(self.view.shape[:-1] + (2,))
        sigma2 = np.asarray(rough.floor) + sum(f[..., None] * np.asarray(c) for f, c in zip(self.fade, rough.cascades))
        sigma2 = np.broadcast_to(sigma2, slope.shape)
        normal = normalise(np.concatenate([-slope, np.ones(slope.shape[:-1] + (1,))], axis=-1))
        return normal, sigma2


def flat_surface(view: np.ndarray, cascades: int) -> Surface:
    """The sea beyond the grid: no resolved slopes, every cascade in the BRDF."""
    count = view.shape[0]
    return Surface(np.zeros((cascades, count, 2)), np.ones((cascades, count)), view, np.zeros(count), np.zeros(count))


def shade_water(surface: Surface, sun: np.ndarray, sky: np.ndarray, rough: Roughness, optics: Optics,
                depth: float | None) -> np.ndarray:
    """Radiance (..., 3) of water pixels (step 10 and the foam layers)."""
    v = surface.view
    n, sigma2 = surface.normal_and_variance(rough)
    cos_v = np.clip(dot(v, n), 0.0, 1.0)
    fresnel = schlick(cos_v)[..., None]
    reflected = 2.0 * cos_v[..., None] * n - v
    reflected[..., 2] = np.abs(reflected[..., 2])
    light = downwelling(sun, sky)
    water = (fresnel * sample_map(sky, normalise(reflected))
             + (1.0 - fresnel) * sea_radiance(surface.level, refract_up(v, n), light, optics, depth)
             + glint(n, v, sun, sigma2)[..., None] * sun_irradiance(sun))
    cover = foam_cover(surface.foam, surface.foam_pattern)[..., None]
    foam = optics.foam_albedo / math.pi * (sun_irradiance(sun) * np.maximum(dot(n, sun), 0.0)[..., None]
                                           + sky_irradiance(sky))
    return (1.0 - cover) * water + cover * foam


def foam_cover(foam: np.ndarray, pattern: np.ndarray | None) -> np.ndarray:
    """Two foam layers: dense whitecaps where foam is fresh, patchy streaks as it decays."""
    f = np.clip(foam, 0.0, 1.0)
    p = 0.5 if pattern is None else pattern
    streaks = np.clip(2.0 * f * p, 0.0, 1.0)
    caps = np.clip((f - 0.55) / 0.35, 0.0, 1.0)
    return np.maximum(streaks * 0.8, caps)


def tonemap(radiance: np.ndarray, exposure: float) -> np.ndarray:
    """Linear radiance to 8-bit display values: Reinhard's x / (1 + x) of x = exposure L, then gamma 2.2."""
    x = exposure * np.maximum(radiance, 0.0)
    display = (x / (1.0 + x)) ** (1.0 / 2.2)
    return np.round(np.nan_to_num(display, nan=0.0) * 255.0).astype(np.uint8)
