"""Mip pyramids and trilinear reads at an explicit level of detail: what the shaders' textureLod does with
the pyramids the viewer builds (clients/web/js/mips.js), so that both renderers filter alike.

Level l halves level l-1 by 2x2 box averages (a side already 1 long is kept). A periodic tile's sample i
of level 0 lies at x = i * texel (whitecap.surface.bilinear); in GL's texel-centre convention level l's
sample i then lies at (i + 1/2 - 2^-(l+1)) texel_l, texel_l = 2^l texel.
"""

import numpy as np

from whitecap.surface import bilinear


def halve(level: np.ndarray) -> np.ndarray:
    """(H, W, ...) to (max(H/2, 1), max(W/2, 1), ...) by box averages."""
    if level.shape[0] > 1:
        level = 0.5 * (level[0::2] + level[1::2])
    if level.shape[1] > 1:
        level = 0.5 * (level[:, 0::2] + level[:, 1::2])
    return level


def pyramid(base: np.ndarray) -> tuple[np.ndarray, ...]:
    """All levels down to 1 x 1; the sides must be powers of two."""
    levels = [np.asarray(base, float)]
    while levels[-1].shape[0] > 1 or levels[-1].shape[1] > 1:
        levels.append(halve(levels[-1]))
    return tuple(levels)


def lod_weights(lod: np.ndarray, levels: int) -> tuple[np.ndarray, np.ndarray]:
    """The two levels a trilinear read blends, and the weight of the upper (coarser) one."""
    clamped = np.clip(np.nan_to_num(lod, nan=0.0), 0.0, levels - 1)
    lower = np.minimum(np.floor(clamped).astype(int), levels - 1)
    return lower, clamped - lower


def sample_tile(levels: tuple[np.ndarray, ...], patch: float, x: np.ndarray, y: np.ndarray, lod: np.ndarray) -> np.ndarray:
    """Trilinear, periodic read of a tile's pyramid at world points (x, y) and levels of detail `lod`."""
    n = levels[0].shape[0]

    def read(level: int, at: np.ndarray) -> np.ndarray:
        texel = patch / levels[level].shape[0]
        shift = (0.5 - 0.5 * levels[level].shape[0] / n) * texel
        return bilinear(levels[level], patch, x[at] - shift, y[at] - shift)

    return blend_levels(read, lod, len(levels), x.shape + levels[0].shape[2:])


def blend_levels(read, lod: np.ndarray, count: int, shape: tuple[int, ...]) -> np.ndarray:
    """sum over the levels l of read(l, pixels reading l) weighted as textureLod's linear mip filter."""
    lower, upper_weight = lod_weights(np.broadcast_to(lod, shape[:1]), count)
    out = np.zeros(shape)
    extra = (slice(None),) + (None,) * (len(shape) - 1)
    for level in np.unique(lower):
        at = np.nonzero(lower == level)[0]
        w = upper_weight[at][extra]
        out[at] = (1.0 - w) * read(level, at)
        coarser = min(level + 1, count - 1)
        out[at] += w * read(coarser, at)
    return out
