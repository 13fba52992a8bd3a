"""Dispersion relation ω(k): deep, finite-depth and capillary-gravity waves (MATH.md §Dispersion)."""

from dataclasses import dataclass

import numpy as np

from .constants import GRAVITY, KINEMATIC_TENSION

_NEWTON_STEPS = 60  # 5–7 suffice for every w in [1e-6, 1e5] rad/s and depth tested


def _tension(capillary: bool) -> float:
    return KINEMATIC_TENSION if capillary else 0.0


def _tanh_ratio(x: np.ndarray) -> np.ndarray:
    """tanh(x)/x, equal to 1 at x = 0 (its error there is x²/3)."""
    out = np.ones_like(x)
    np.divide(np.tanh(x), x, out=out, where=x > 1e-8)
    return out


def _sech2(x: np.ndarray) -> np.ndarray:
    """sech²(x) = 4e^{−2|x|}/(1 + e^{−2|x|})², without overflow for large |x|."""
    e = np.exp(-2.0 * np.abs(x))
    return 4.0 * e / (1.0 + e) ** 2


def omega(k: np.ndarray, depth: float | None = None, capillary: bool = False) -> np.ndarray:
    """Angular frequency ω (rad/s) of wavenumber magnitude k ≥ 0 (rad/m); ω(0) = 0.

    ω² = (gk + σ/ρ k³) tanh(kd), written as k²(g + σ/ρ k²) d · tanh(kd)/(kd) so that
    small and large kd are both exact; depth None is the deep limit tanh → 1.
    """
    k = np.asarray(k, dtype=np.float64)
    stiffness = GRAVITY + _tension(capillary) * k * k
    if depth is None:
        return np.sqrt(k * stiffness)
    return k * np.sqrt(stiffness * depth * _tanh_ratio(k * depth))


def domega_dk(k: np.ndarray, depth: float | None = None, capillary: bool = False) -> np.ndarray:
    """Group speed dω/dk (m/s). At k = 0 it is √(gd) in finite depth and +inf in deep water."""
    k = np.asarray(k, dtype=np.float64)
    tension = _tension(capillary)
    stiffness = GRAVITY + tension * k * k
    growth = GRAVITY + 3.0 * tension * k * k  # d(gk + σ/ρ k³)/dk
    if depth is None:
        out = np.full_like(k, np.inf)
        np.divide(growth, 2.0 * np.sqrt(k * stiffness), out=out, where=k > 0)
        return out
    ratio = _tanh_ratio(k * depth)
    numerator = depth * (growth * ratio + stiffness * _sech2(k * depth))
    return numerator / (2.0 * np.sqrt(stiffness * depth * ratio))


def wavenumber(w: np.ndarray, depth: float | None = None, capillary: bool = False) -> np.ndarray:
    """Inverse of `omega`: the k ≥ 0 with ω(k) = w.

    Newton on ln ω(ln k), whose slope k c_g/ω lies in [½, 3/2] (deep gravity, capillary) and
    is 1 in shallow water, from the gravity-wave guess max(ω²/g, ω/√(gd)), which is exact for
    w ≤ 1e-100 rad/s (there k d and σ/ρ k²/g are below 1e-100).
    """
    w = np.asarray(w, dtype=np.float64)
    guess = w * w / GRAVITY
    if depth is not None:
        guess = np.maximum(guess, w / np.sqrt(GRAVITY * depth))
    guess = np.asarray(guess, dtype=np.float64)  # 0-d inputs give a writable 0-d array
    if depth is None and not capillary:
        return guess
    live = w > 1e-100
    target = np.log(w[live])
    log_k = np.log(guess[live])
    for _ in range(_NEWTON_STEPS):
        k = np.exp(log_k)
        frequency = omega(k, depth, capillary)
        step = (np.log(frequency) - target) * frequency / (k * domega_dk(k, depth, capillary))
        log_k -= step
        if not np.any(np.abs(step) > 1e-12):  # quadratic: the step after this one is ~1e-24
            break
    guess[live] = np.exp(log_k)
    return guess


def quantise(w: np.ndarray, loop_period: float | None) -> np.ndarray:
    """ω̃ = round(ω/ω0)·ω0 with ω0 = 2π/T, so that every mode repeats after T (MATH.md §Dispersion)."""
    w = np.asarray(w, dtype=np.float64)
    if loop_period is None:
        return w.copy()
    base = 2.0 * np.pi / loop_period
    return np.round(w / base) * base


@dataclass(frozen=True)
class Dispersion:
    """One sea's dispersion setting, bound so callers pass only wavenumbers or frequencies."""

    depth: float | None = None
    capillary: bool = False

    def omega(self, k: np.ndarray) -> np.ndarray:
        return omega(k, self.depth, self.capillary)

    def group_speed(self, k: np.ndarray) -> np.ndarray:
        return domega_dk(k, self.depth, self.capillary)

    def wavenumber(self, w: np.ndarray) -> np.ndarray:
        return wavenumber(w, self.depth, self.capillary)
