"""Whitecap coverage: observed fractions and the Jacobian threshold that reproduces them (MATH.md §Foam).

The three strain fields a = chop ΣDxx, b = chop ΣDyy, c = chop ΣDxy of a linear sea are jointly
Gaussian at any point and any set of times, with covariances from the spectrum, so the statistics of
the whole surface's Jacobian J = (1 + a)(1 + b) − c² along time follow from P(k) and ω(k) alone. The
foam a texel shows is its breaking source s(J) = clamp((threshold − J) / ramp, 0, 1) held by the
history as max(e^{−Δt/τ} F, s); its mean over draws of those time series is the coverage.
"""

import math
from dataclasses import dataclass

import numpy as np

# Monahan and O'Muircheartaigh (1980), whitecap fraction W = 3.84e-6 U10^3.41 (U10 in m/s).
MONAHAN_SCALE, MONAHAN_EXPONENT = 3.84e-6, 3.41
THRESHOLD_RANGE = (-2.0, 1.0)  # FoamSettings.threshold's range: J = 1 is a flat sea
NO_FOAM = THRESHOLD_RANGE[0] - 1.0  # a threshold no Jacobian of a sane sea reaches
_SAMPLES = 1 << 14  # time series drawn
_BINS = 2048  # ω bins of the modes
_MEMORY = 4.0  # decay times of history the series look back
_MAX_LAGS = 96
_SEED = 20261215  # fixed: the calibration is a pure function of the spectrum


def monahan_coverage(u10: float) -> float:
    """Fraction of the sea surface covered by whitecaps at a 10 m wind of u10 m/s."""
    return MONAHAN_SCALE * max(u10, 0.0) ** MONAHAN_EXPONENT


@dataclass(frozen=True)
class StrainStatistics:
    """The strains (a, b, c) at one point, as time series on the foam history's lattice: their
    lag covariances C(τ) = Σ 2 P(k) m m^T cos(ω τ) (MATH.md §Variance), from every mode of every cascade
    binned by ω."""

    omega: np.ndarray  # (bins,) power-weighted mean ω of each bin, rad/s
    weight: np.ndarray  # (bins, 3, 3) Σ 2 P m m^T of the bin's modes

    @classmethod
    def of(cls, modes: list[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]], chop: float) -> "StrainStatistics":
        """modes: per cascade (kx, ky, P(k) per-mode variance as the foam grid sees it, ω(k))."""
        omegas, powers, strains = [], [], []
        for kx, ky, power, omega in modes:
            live = power > 0.0
            kx, ky = kx[live], ky[live]
            k = np.hypot(kx, ky)
            strains.append(chop * np.stack([-kx**2 / k, -ky**2 / k, -kx * ky / k]))
            powers.append(2.0 * power[live])
            omegas.append(omega[live])
        if not omegas or not sum(o.size for o in omegas):
            return cls(np.zeros(0), np.zeros((0, 3, 3)))
        omega, power, m = np.concatenate(omegas), np.concatenate(powers), np.concatenate(strains, axis=-1)
        moving = omega[omega > 0.0]  # a mode with omega 0 (it never moves) joins the slowest bin
        low = moving.min() if moving.size else 1.0
        edges = np.geomspace(low, max(omega.max(), low) * (1 + 1e-12), _BINS + 1)
        bins = np.clip(np.searchsorted(edges, omega, side="right") - 1, 0, _BINS - 1)
        total, diagonal = np.empty((_BINS, 3, 3)), []
        for i in range(3):  # the bins' sums of 2 P m_i m_j, one product at a time: no (3, 3, modes) array
            for j in range(i, 3):
                product = power * m[i] * m[j]
                total[:, i, j] = total[:, j, i] = np.bincount(bins, product, _BINS)
                if i == j < 2:
                    diagonal.append(product)
        mean_omega = np.bincount(bins, omega * diagonal[0] + omega * diagonal[1], _BINS)
        norm = total[:, 0, 0] + total[:, 1, 1]
        keep = norm > 0.0
        return cls(mean_omega[keep] / norm[keep], total[keep])

    def series(self, step: float, length: int) -> np.ndarray:
        """J at lattice lags 0, step, ..., (length - 1) step back from now, (samples, length): draws of the
        joint Gaussian of the strains along time (the same draws every call)."""
        lag = np.arange(length)
        by_lag = np.einsum("db,bij->dij", np.cos(np.outer(lag * step, self.omega)), self.weight)  # C(d step)
        covariance = by_lag[np.abs(lag[:, None] - lag[None, :])].transpose(0, 2, 1, 3)  # (p, i, q, j)
        values, vectors = np.linalg.eigh(covariance.reshape(3 * length, 3 * length))
        root = vectors * np.sqrt(np.clip(values, 0.0, None))
        strains = (root @ np.random.default_rng(_SEED).standard_normal((3 * length, _SAMPLES))).reshape(length, 3, -1)
        a, b, c = strains[:, 0], strains[:, 1], strains[:, 2]
        return ((1.0 + a) * (1.0 + b) - c * c).T


def interpolation_gain(kx: np.ndarray, ky: np.ndarray, spacing: float) -> np.ndarray:
    """The mean variance gain of a mode read bilinearly at points equidistributed over the texels
    (a finer cascade at cascade 0's grid points): ((2 + cos kx Δ)/3)((2 + cos ky Δ)/3)."""
    return (2.0 + np.cos(kx * spacing)) * (2.0 + np.cos(ky * spacing)) / 9.0


def expected_coverage(series: np.ndarray, threshold: float, ramp: float, decay_per_step: float) -> float:
    """Mean foam of the history rule F = max over lags j of a^j s(J_j) (foam.py), for a threshold."""
    source = np.clip((threshold - series) / ramp, 0.0, 1.0)
    return float((source * decay_per_step ** np.arange(series.shape[1])).max(axis=1).mean())


def calibrated_threshold(statistics: StrainStatistics, target: float, ramp: float, decay: float,
                         step: float) -> float:
    """The threshold whose expected coverage is `target` (bisection: coverage grows with it)."""
    if target <= 0.0 or not statistics.omega.size:
        return NO_FOAM
    length = max(2, min(_MAX_LAGS, math.ceil(_MEMORY * decay / step)))
    series, a = statistics.series(step, length), math.exp(-step / decay)
    lo, hi = THRESHOLD_RANGE
    if expected_coverage(series, hi, ramp, a) <= target:
        return hi
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        if expected_coverage(series, mid, ramp, a) < target:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)
