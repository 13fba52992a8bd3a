"""The paper's water lighting (section 4, steps 8-10), vectorised over pixels; mirrored by the GLSL in
clients/web/js/shaders/lighting.js.

    I = (1 - W) (F L_sky + (1 - F) L_sea + I_sun) + W L_foam,

F: Schlick's Fresnel averaged over the unresolved slopes; L_sky: the sky map along the reflected ray,
read blurred by those slopes; L_sea: light scattered up out of the water, attenuated by depth; I_sun:
Bruneton's Gaussian-slope glint (eq. 30); W: the whitecap coverage of the pixel, L_foam: white foam.
The geometry-to-BRDF transition (Bruneton, Neyret, Holzschuch 2010, which eq. 35 follows) comes from
the tiles' mip levels: each cascade's slope moments (s, s^2) are read at the pixel's footprint, the
mean slope shades the normal and the variance E[s^2] - E[s]^2 that the level averaged away widens
the BRDF, so a cascade's waves move into the roughness exactly as they shrink below the pixel.
"""

import math
from dataclasses import dataclass

import numpy as np

from whitecap.render.sky import sample_sky, sun_irradiance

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


def cox_munk(wind_speed: float, wind_direction: float) -> np.ndarray:
    """Mean-square slopes (x, y) of a clean sea surface (Cox & Munk 1954), rotated into world axes."""
    upwind, crosswind = 3.16e-3 * wind_speed, 0.003 + 1.92e-3 * wind_speed
    c, s = math.cos(math.radians(wind_direction)), math.sin(math.radians(wind_direction))
    return np.array([upwind * c * c + crosswind * s * s, upwind * s * s + crosswind * c * c])


def slopes_of(normal: np.ndarray) -> np.ndarray:
    """Slopes (..., 2) of unit normals (..., 3): -n_xy / n_z."""
    normal = np.asarray(normal, float)
    return -normal[..., :2] / np.maximum(normal[..., 2:], 1e-3)


def tile_slope_variance(normal: np.ndarray) -> np.ndarray:
    """Mean-square slopes (x, y) that one cascade's normal tile holds."""
    slopes = slopes_of(normal).reshape(-1, 2)
    return np.mean(slopes * slopes, axis=0)


def slope_moments(normal: np.ndarray) -> np.ndarray:
    """(N, N, 4): slope x, y and their squares, the tile whose mip levels give each pixel its mean slope and,
    as E[s^2] - E[s]^2, the variance of the slopes the level averaged away (LEAN mapping)."""
    slopes = slopes_of(normal)
    return np.concatenate([slopes, slopes * slopes], axis=-1)


def roughness_floor(shown: np.ndarray, dropped: np.ndarray, wind_speed: float, wind_direction: float) -> np.ndarray:
    """Slope variances (x, y) always in the BRDF: what the simulation lacks (Cox-Munk minus all tiles, at
    least 5 % of Cox-Munk) and the cascades left out. shown: (C, 2) of the cascades drawn; dropped: (2,)."""
    shown = np.asarray(shown, float).reshape(-1, 2)
    total = cox_munk(wind_speed, wind_direction)
    tail = np.maximum(total - shown.sum(axis=0) - dropped, 0.05 * total)
    return np.maximum(tail + dropped, MIN_SLOPE_VARIANCE)


def footprint_lod(distance: np.ndarray, view_z: np.ndarray, pixel_angle: float, texel: float,
                  stretch: float) -> np.ndarray:
    """The level of detail of a footprint on a tile of this texel size: log2 of distance * pixel_angle /
    view_z^stretch in texels. The footprint is distance * pixel_angle across the view and that over view_z
    along it; stretch 1 takes the longer axis (no aliasing: the vertices), 1/2 their geometric mean (the
    pixels: a compromise between blur along and aliasing across the view, its blur going into the BRDF)."""
    footprint = distance * pixel_angle / np.maximum(np.abs(view_z), 1e-3) ** stretch
    return np.log2(np.maximum(footprint / texel, 1e-6))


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
    4 h_z^4 cos(theta_v) (1 + Lambda_v + Lambda_l). Not cut where the mean normal faces away from the sun:
    the facets the slope pdf stands for still catch it, and the shadowing term fades them out."""
    tx, ty = tangent_frame(n)
    h = normalise(v + sun)
    hz = np.maximum(dot(h, n), 1e-4)
    zeta_x, zeta_y = dot(h, tx) / hz, dot(h, ty) / hz
    sx, sy = sigma2[..., 0], sigma2[..., 1]
    p = np.exp(-0.5 * (zeta_x**2 / sx + zeta_y**2 / sy)) / (2.0 * math.pi * np.sqrt(sx * sy))
    zl, zv = np.maximum(dot(sun, n), 0.01), np.maximum(dot(v, n), 0.01)
    shadow = 1.0 + smith_lambda(zl, projected_variance(sun, tx, ty, sigma2)) + smith_lambda(
        zv, projected_variance(v, tx, ty, sigma2))
    return schlick(dot(v, h)) * p / (4.0 * hz**4 * zv * shadow)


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


def mean_fresnel(cosine: np.ndarray, sigma: np.ndarray) -> np.ndarray:
    """Schlick's Fresnel averaged over the slopes of deviation sigma along the view (Bruneton, Neyret and
    Holzschuch 2010's fit): a rough sea reflects less at grazing angles than a mirror."""
    grazing = (1.0 - np.clip(cosine, 0.0, 1.0)) ** (5.0 * np.exp(-2.69 * sigma)) / (1.0 + 22.7 * sigma**1.5)
    return WATER_R0 + (1.0 - WATER_R0) * grazing


def sky_lod(sigma: np.ndarray, sky_rows: int) -> np.ndarray:
    """Level of the sky map whose texels span the reflected rays' spread, 2 sigma radians."""
    return np.log2(np.maximum(2.0 * sigma * sky_rows / math.pi, 1e-6))


@dataclass(frozen=True)
class Surface:
    """What the fragment stage knows about each pixel of water."""

    slope: np.ndarray  # (..., 2) the resolved slope: every cascade's filtered mean slope, summed
    variance: np.ndarray  # (..., 2) slope variance the filtering averaged away, summed over cascades
    view: np.ndarray  # (..., 3) unit vector to the eye
    level: np.ndarray  # (...,) displaced height, m
    foam: np.ndarray  # (...,) filtered whitecap coverage in [0, 1]

    def normal(self) -> np.ndarray:
        return normalise(np.concatenate([-self.slope, np.ones(self.slope.shape[:-1] + (1,))], axis=-1))


def flat_surface(view: np.ndarray, variance: np.ndarray) -> Surface:
    """The sea beyond the grid: no resolved slope, all of the tiles' variance in the BRDF."""
    count = view.shape[0]
    return Surface(np.zeros((count, 2)), np.broadcast_to(variance, (count, 2)), view, np.zeros(count), np.zeros(count))


def shade_water(surface: Surface, sun: np.ndarray, sky: tuple[np.ndarray, ...], floor: np.ndarray, optics: Optics,
                depth: float | None) -> np.ndarray:
    """Radiance (..., 3) of water pixels (step 10), then foam as the fraction of the pixel it covers.
    sky: the sky map's mip pyramid; floor: the slope variance always in the BRDF."""
    v = surface.view
    n = surface.normal()
    sigma2 = surface.variance + np.asarray(floor)
    tx, ty = tangent_frame(n)
    sigma_v = np.sqrt(projected_variance(v, tx, ty, sigma2))
    cos_v = np.clip(dot(v, n), 0.0, 1.0)
    fresnel = mean_fresnel(cos_v, sigma_v)[..., None]
    reflected = 2.0 * cos_v[..., None] * n - v
    reflected[..., 2] = np.abs(reflected[..., 2])
    light = downwelling(sun, sky[0])
    water = (fresnel * sample_sky(sky, normalise(reflected), sky_lod(sigma_v, sky[0].shape[0]))
             + (1.0 - fresnel) * sea_radiance(surface.level, refract_up(v, n), light, optics, depth)
             + glint(n, v, sun, sigma2)[..., None] * sun_irradiance(sun))
    cover = np.clip(surface.foam, 0.0, 1.0)[..., None]
    return (1.0 - cover) * water + cover * foam_radiance(n, sun, sky[0], optics)


def foam_radiance(n: np.ndarray, sun: np.ndarray, sky: np.ndarray, optics: Optics) -> np.ndarray:
    """Foam as a white Lambertian surface lit by the sun and the sky."""
    return optics.foam_albedo / math.pi * (sun_irradiance(sun) * np.maximum(dot(n, sun), 0.0)[..., None]
                                           + sky_irradiance(sky))


LUMA = np.array([0.2126, 0.7152, 0.0722])  # Rec. 709 luminance of linear (R, G, B)


def tonemap(radiance: np.ndarray, exposure: float) -> np.ndarray:
    """Linear radiance to 8-bit display values: x = exposure L scaled by Reinhard's 1 / (1 + Y) of its luminance
    Y (so hues keep their saturation as they brighten), clipped, then gamma 2.2."""
    x = exposure * np.maximum(radiance, 0.0)
    display = np.clip(x / (1.0 + x @ LUMA)[..., None], 0.0, 1.0) ** (1.0 / 2.2)
    return np.round(np.nan_to_num(display, nan=0.0) * 255.0).astype(np.uint8)
