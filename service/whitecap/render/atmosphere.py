"""The air between the eye and the sea, and the Earth's curve: aerial perspective and the horizon's dip.
Mirrored by clients/web/js/atmosphere.js and the GLSL in clients/web/js/shaders/lighting.js.

Aerial perspective: light from a point at distance s reaches the eye as L T + L_horizon (1 - T), with
T = e^(-beta s) and L_horizon the sky at the horizon below the ray (what the air glows with when T -> 0).
beta is Rayleigh's and haze's sea-level extinction times their mean density over the heights the path
crosses (exponential layers, from the sea to the eye). The sea is a sphere of radius R: it falls
d^2 / 2R below the plane at horizontal distance d, and its horizon lies acos(R / (R + h)) below eye level.
"""

import math

import numpy as np

from whitecap.render.sky import MIE_DEPTH, RAYLEIGH_DEPTH, sky_radiance

EARTH_RADIUS = 6.371e6  # m
RAYLEIGH_HEIGHT = 8000.0  # m, scale height of air (RAYLEIGH_DEPTH / this: its extinction at sea level)
MIE_HEIGHT = 1200.0  # m, scale height of haze


def mean_density(altitude: float, scale_height: float) -> float:
    """Mean of e^(-z / H) over z in [0, altitude]."""
    x = max(altitude, 0.0) / scale_height
    return -math.expm1(-x) / x if x > 1e-6 else 1.0 - 0.5 * x


def haze_extinction(altitude: float) -> np.ndarray:
    """beta (3,) per metre of a path between the sea and an eye at this altitude."""
    return (RAYLEIGH_DEPTH / RAYLEIGH_HEIGHT * mean_density(altitude, RAYLEIGH_HEIGHT)
            + MIE_DEPTH / MIE_HEIGHT * mean_density(altitude, MIE_HEIGHT))


def horizon_dip_sine(altitude: float) -> float:
    """sin of the angle the sea's horizon lies below eye level: sqrt(2Rh + h^2) / (R + h)."""
    h = max(altitude, 0.0)
    return math.sqrt(h * (2.0 * EARTH_RADIUS + h)) / (EARTH_RADIUS + h)


def curvature_drop(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """How far the sphere lies below the plane at horizontal offsets (x, y) from under the eye."""
    return (x * x + y * y) / (2.0 * EARTH_RADIUS)


def sea_distance(down: np.ndarray, altitude: float) -> np.ndarray:
    """Distance from the eye to the sphere along rays of vertical component -down (down above the dip's
    sine), in the form that keeps its digits in float32: c / ((R + h)(down + sqrt(down^2 - sin^2 dip)))."""
    h = max(altitude, 0.0)
    dip2 = horizon_dip_sine(h) ** 2
    root = np.sqrt(np.maximum(down * down - dip2, 0.0))
    return h * (2.0 * EARTH_RADIUS + h) / ((EARTH_RADIUS + h) * np.maximum(down + root, 1e-9))


def aerial_perspective(radiance: np.ndarray, direction: np.ndarray, distance: np.ndarray, sun: np.ndarray,
                       altitude: float) -> np.ndarray:
    """radiance (..., 3) seen through `distance` (...) m of air along unit rays from the eye (..., 3)."""
    horizontal = np.concatenate([direction[..., :2], np.zeros(direction.shape[:-1] + (1,))], axis=-1)
    length = np.maximum(np.linalg.norm(horizontal, axis=-1, keepdims=True), 1e-9)
    transmittance = np.exp(-haze_extinction(altitude) * np.asarray(distance)[..., None])
    return radiance * transmittance + sky_radiance(horizontal / length, sun) * (1.0 - transmittance)
