"""Counter-based normal deviates keyed by (seed, cascade, integer wave vector).

Philox4x32-10 (Salmon et al., "Parallel random numbers: as easy as 1, 2, 3", SC'11): the same
(seed, m, n) gives the same numbers at any grid size N, in any process, on any machine.
"""

import numpy as np

_M0, _M1 = np.uint64(0xD2511F53), np.uint64(0xCD9E8D57)
_W0, _W1 = np.uint64(0x9E3779B9), np.uint64(0xBB67AE85)
_MASK = np.uint64(0xFFFFFFFF)
_SHIFT = np.uint64(32)


def philox4x32(counter: tuple[np.ndarray, ...], key: tuple[int, int]) -> tuple[np.ndarray, ...]:
    c0, c1, c2, c3 = (np.asarray(c, dtype=np.uint64) & _MASK for c in counter)
    k0, k1 = np.uint64(key[0]) & _MASK, np.uint64(key[1]) & _MASK
    for _ in range(10):
        p0, p1 = _M0 * c0, _M1 * c2
        c0, c1, c2, c3 = ((p1 >> _SHIFT) ^ c1 ^ k0, p1 & _MASK, (p0 >> _SHIFT) ^ c3 ^ k1, p0 & _MASK)
        k0, k1 = (k0 + _W0) & _MASK, (k1 + _W1) & _MASK
    return c0, c1, c2, c3


def _unit_interval(hi: np.ndarray, lo: np.ndarray) -> np.ndarray:
    """53-bit uniform in (0, 1] from two 32-bit words."""
    bits = ((hi >> np.uint64(5)) << np.uint64(26)) | (lo >> np.uint64(6))
    return (bits.astype(np.float64) + 1.0) / 2.0**53


def wave_normals(seed: int, cascade: int, m: np.ndarray, n: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two independent standard normals per integer wave vector (m, n), by Box–Muller."""
    m32 = np.asarray(m, dtype=np.int64).astype(np.uint64) & _MASK
    n32 = np.asarray(n, dtype=np.int64).astype(np.uint64) & _MASK
    zeros = np.zeros_like(m32)
    w0, w1, w2, w3 = philox4x32((m32, n32, zeros + np.uint64(cascade), zeros), (seed & 0xFFFFFFFF, seed >> 32))
    radius = np.sqrt(-2.0 * np.log(_unit_interval(w0, w1)))
    angle = 2.0 * np.pi * _unit_interval(w2, w3)
    return radius * np.cos(angle), radius * np.sin(angle)
