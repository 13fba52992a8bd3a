"""No visible repetition of the coarsest cascade: its tiles are read at three random translations and
blended, keeping the variance (Heitz and Neyret 2018's histogram-preserving blending, for Gaussian
fields), so the sea repeats nowhere while each read stays the simulated surface at that time.

A lattice of cells TILING_CELL patches wide, each cell split along its diagonal into two triangles;
each lattice vertex carries a random translation (a hash of its index, as a fraction of the patch),
and a point blends the reads at its triangle's three vertices with barycentric weights w:
    value = sum w_k T(x + o_k) / sqrt(sum w_k^2)        (displacement, mean slope)
    variance = sum w_k^2 var_k / sum w_k^2               (the slopes a mip level averaged away)
    coverage = sum w_k F(x + o_k)                        (foam: a mean, not a Gaussian)
The GLSL in clients/web/js/shaders/ocean.js and clients/web/js/tiling.js compute the same bits."""

import math

import numpy as np

from whitecap.render.foam_detail import lattice_hash

TILING_CELL = 0.61  # lattice spacing, in patches of the coarsest cascade
TILING_LATTICE = 64  # cells per period of the lattice
TILING_GAIN = math.sqrt(3.0)  # the most a blend can exceed its reads by: sum w / sqrt(sum w^2)


def tiling_origin(offset: np.ndarray, patch: float) -> np.ndarray:
    """The render-space origin's world position in lattice cells, modulo the lattice period."""
    return np.mod(np.asarray(offset, float) / (TILING_CELL * patch), TILING_LATTICE)


def tiling_reads(base: np.ndarray, origin: np.ndarray, patch: float) -> tuple[np.ndarray, np.ndarray]:
    """Weights (3, n) and translations (3, n, 2), m, of the three reads at render-space points (n, 2)."""
    cells = base / (TILING_CELL * patch) + origin
    corner = np.floor(cells)
    f = cells - corner
    upper = (f[:, 0] > f[:, 1])[:, None]
    steps = (np.zeros_like(f), np.where(upper, [1.0, 0.0], [0.0, 1.0]), np.ones_like(f))
    weights = np.stack([1.0 - f.max(axis=1), np.abs(f[:, 0] - f[:, 1]), f.min(axis=1)])
    shifts = []
    for step in steps:
        vertex = np.mod(corner + step, TILING_LATTICE).astype(np.int64)
        i, j = vertex[:, 0], vertex[:, 1]
        shifts.append(patch * np.stack([lattice_hash(i, j), lattice_hash(i + TILING_LATTICE, j)], axis=-1))
    return weights, np.stack(shifts)


def blend_gaussian(weights: np.ndarray, reads: list[np.ndarray]) -> np.ndarray:
    norm = np.sqrt(np.sum(weights * weights, axis=0))
    return sum(w[:, None] * r for w, r in zip(weights, reads)) / norm[:, None]


def blend_moments(weights: np.ndarray, reads: list[np.ndarray]) -> np.ndarray:
    """Slope moments (n, 4): the blended mean slope, and its square plus the blended variance."""
    mean = blend_gaussian(weights, [r[:, :2] for r in reads])
    w2 = weights * weights
    variance = sum(w[:, None] * (r[:, 2:] - r[:, :2] ** 2) for w, r in zip(w2, reads)) / np.sum(w2, axis=0)[:, None]
    return np.concatenate([mean, mean * mean + variance], axis=1)


def blend_mean(weights: np.ndarray, reads: list[np.ndarray]) -> np.ndarray:
    return sum(w[:, None] * r for w, r in zip(weights, reads))


def blend_surface(weights: np.ndarray, reads: list[np.ndarray]) -> np.ndarray:
    """What the pixels read, (n, 5): slope moments, then foam coverage."""
    moments = blend_moments(weights, [r[:, :4] for r in reads])
    return np.concatenate([moments, blend_mean(weights, [r[:, 4:] for r in reads])], axis=1)
