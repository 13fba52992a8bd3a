"""The range of simulation time every entry point accepts (tiles, queries, the clock, the stream, frames).

The phase omega t is folded to [-pi, pi] in double precision (kernels/evolve.h, reference.reduced_phase)
by a rounding that is exact only while |omega t / 2 pi| < 2^52. The fastest wave the settings allow is
the capillary corner mode of the finest grid (N = 4096 on a 0.01 m patch: k = sqrt(2) pi N / L, about
1.8e6 rad/m, omega about 2.1e7 rad/s), which reaches 2^52 turns at t = 1.34e9 s; T_MAX keeps a margin
below that, and slower waves keep phase errors below 1e-7 rad for the energetic part of the spectrum.
"""

import math

T_MAX = 1.0e9  # s, about 31.7 years of simulated time either side of zero


def time_in_range(t: float) -> bool:
    return math.isfinite(t) and abs(t) <= T_MAX


def time_range_text() -> str:
    return f"must be a finite time in [-{T_MAX:g}, {T_MAX:g}] s"
