"""The foam streak texture: two octaves of periodic value noise from an integer hash, evaluated where it
is needed (the GLSL in clients/web/js/shaders/lighting.js computes the same bits)."""

import numpy as np

PATTERN_PERIOD = 128.0  # m; positions are reduced modulo this before the pattern is read
OCTAVES = ((2.0, 0.65), (0.5, 0.35))  # (cell size m, weight); each divides the period


def lattice_hash(i: np.ndarray, j: np.ndarray) -> np.ndarray:
    """A uint32 hash of integer lattice points, as a float in [0, 1)."""
    h = (i.astype(np.uint32) * np.uint32(0x8DA6B343)) ^ (j.astype(np.uint32) * np.uint32(0xD8163841))
    h ^= h >> np.uint32(13)
    h *= np.uint32(0x85EBCA6B)
    h ^= h >> np.uint32(16)
    return h.astype(np.float64) / 4294967296.0


def value_noise(x: np.ndarray, y: np.ndarray, cell: float) -> np.ndarray:
    cells = int(round(PATTERN_PERIOD / cell))
    u, v = x / cell, y / cell
    i, j = np.floor(u), np.floor(v)
    fu, fv = u - i, v - j
    fu, fv = fu * fu * (3.0 - 2.0 * fu), fv * fv * (3.0 - 2.0 * fv)
    i0, j0 = np.mod(i, cells).astype(np.int64), np.mod(j, cells).astype(np.int64)
    i1, j1 = (i0 + 1) % cells, (j0 + 1) % cells
    top = lattice_hash(i0, j0) * (1 - fu) + lattice_hash(i1, j0) * fu
    bottom = lattice_hash(i0, j1) * (1 - fu) + lattice_hash(i1, j1) * fu
    return top * (1 - fv) + bottom * fv


def foam_pattern(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """In [0, 1], periodic with PATTERN_PERIOD in x and y."""
    return sum(weight * value_noise(x, y, cell) for cell, weight in OCTAVES)
