"""Foam below the foam tile's texel: a tile texel of whitecap coverage W is drawn as white foam over the
fraction W of it, in streaks along the wind, and as the plain coverage W once the pixel's footprint
outgrows the streaks (filtered with distance). The streaks are value noise on a lattice stretched along
the wind, made uniform on [0, 1] by its own quantiles, so that foam where noise < W covers W of the
area: the coverage the tile says, never a threshold of it. The GLSL in clients/web/js/shaders/lighting.js
computes the same bits."""

import math

import numpy as np

FOAM_CELL = (6.0, 1.2)  # m, the lattice's spacing along and across the wind
FOAM_LATTICE = 256  # cells per period along each axis
FOAM_SOFTNESS = 0.12  # width of a streak's edge, in noise units
# the noise's distribution, symmetric about 1/2: the quantiles NOISE_QUANTILES at the levels NOISE_LEVELS
NOISE_LEVELS = (0.0, 0.002, 0.005, 0.01, 0.02, 0.035, 0.05, 0.075, 0.1, 0.15, 0.2, 0.3, 0.4, 0.5)
NOISE_QUANTILES = (0.0, 0.0298, 0.047, 0.066, 0.0933, 0.1234, 0.1474, 0.1805, 0.2085, 0.2569, 0.2985, 0.3716, 0.4372, 0.5)


def lattice_hash(i: np.ndarray, j: np.ndarray) -> np.ndarray:
    """A uint32 hash of integer lattice points, as a float in [0, 1)."""
    h = (i.astype(np.uint32) * np.uint32(0x8DA6B343)) ^ (j.astype(np.uint32) * np.uint32(0xD8163841))
    h ^= h >> np.uint32(13)
    h *= np.uint32(0x85EBCA6B)
    h ^= h >> np.uint32(16)
    return h.astype(np.float64) / 4294967296.0


def value_noise(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Periodic value noise at lattice coordinates (u, v), smoothstep-interpolated."""
    i, j = np.floor(u), np.floor(v)
    fu, fv = u - i, v - j
    fu, fv = fu * fu * (3.0 - 2.0 * fu), fv * fv * (3.0 - 2.0 * fv)
    i0, j0 = np.mod(i, FOAM_LATTICE).astype(np.int64), np.mod(j, FOAM_LATTICE).astype(np.int64)
    i1, j1 = (i0 + 1) % FOAM_LATTICE, (j0 + 1) % FOAM_LATTICE
    top = lattice_hash(i0, j0) * (1 - fu) + lattice_hash(i1, j0) * fu
    bottom = lattice_hash(i0, j1) * (1 - fu) + lattice_hash(i1, j1) * fu
    return top * (1 - fv) + bottom * fv


def uniform(noise: np.ndarray) -> np.ndarray:
    """The noise through its own distribution function: uniform on [0, 1]."""
    lower = np.interp(np.minimum(noise, 1.0 - noise), NOISE_QUANTILES, NOISE_LEVELS)
    return np.where(noise <= 0.5, lower, 1.0 - lower)


def wind_axes(wind_direction: float) -> np.ndarray:
    """(2, 2): unit vectors along and across the wind."""
    a = math.radians(wind_direction)
    return np.array([[math.cos(a), math.sin(a)], [-math.sin(a), math.cos(a)]])


def lattice_offset(offset: np.ndarray, wind_direction: float) -> np.ndarray:
    """The render-space origin's world position in lattice cells along and across the wind, reduced modulo
    the lattice period (so that positions stay small far from the origin)."""
    cells = wind_axes(wind_direction) @ np.asarray(offset, float) / np.asarray(FOAM_CELL)
    return np.mod(cells, FOAM_LATTICE)


def foam_detail(base: np.ndarray, reduced: np.ndarray, wind_direction: float) -> np.ndarray:
    """In [0, 1], uniform: the streak noise at render-space points (..., 2), with lattice_offset's `reduced`."""
    cells = base @ wind_axes(wind_direction).T / np.asarray(FOAM_CELL) + reduced
    return uniform(value_noise(cells[..., 0], cells[..., 1]))


def streak_edge(coverage: np.ndarray) -> np.ndarray:
    """c with mean over uniform p of clamp((c - p) / FOAM_SOFTNESS, 0, 1) equal to the coverage: the soft
    edge then takes nothing from the coverage, and coverage 0 draws no foam."""
    w, s = np.clip(coverage, 0.0, 1.0), FOAM_SOFTNESS
    low, high = np.sqrt(2.0 * s * w), 1.0 + s - np.sqrt(2.0 * s * (1.0 - w))
    return np.where(w < 0.5 * s, low, np.where(w > 1.0 - 0.5 * s, high, w + 0.5 * s))


def foam_cover(coverage: np.ndarray, detail: np.ndarray, footprint: np.ndarray) -> np.ndarray:
    """The fraction of a pixel of this footprint (m) that foam covers: white where detail < coverage while
    the streaks are resolved, the coverage itself once the footprint reaches a cell's width."""
    w = np.clip(coverage, 0.0, 1.0)
    sharp = np.clip((streak_edge(w) - detail) / FOAM_SOFTNESS, 0.0, 1.0)
    filtered = np.clip(2.0 * footprint / FOAM_CELL[1] - 1.0, 0.0, 1.0)
    return sharp + filtered * (w - sharp)
