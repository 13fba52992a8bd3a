"""Spectrum plan: the pure, float64 join of a sea state and grid settings into per-cascade arrays.

Everything a backend needs per cascade (wave vectors, omega(k), h0(k), conj(h0(-k))) is computed
here once, on the host, so every backend and device starts from the same bits.
"""

import math
from dataclasses import dataclass

import numpy as np

from whitecap.errors import WhitecapError
from whitecap.random import wave_normals
from whitecap.sea import SeaState
from whitecap.sea.dispersion import quantise
from whitecap.settings import OceanSettings


@dataclass(frozen=True)
class CascadePlan:
    index: int
    patch: float
    size: int
    band: tuple[float, float]  # |k| range [lo, hi) this cascade owns, rad/m
    kx: np.ndarray  # (N, N) [iy, ix] in FFT order, rad/m
    ky: np.ndarray
    omega: np.ndarray  # (N, N) rad/s, loop-quantised when the sea has a loop period
    power: np.ndarray  # (N, N) per-mode variance P(k), m^2
    h0: np.ndarray  # (N, N) complex128
    h0_minus_conj: np.ndarray  # conj(h0(-k)) at the index of k

    @property
    def spacing(self) -> float:
        return self.patch / self.size

    @property
    def variance(self) -> float:
        """Var[h] of this cascade's field: 2 sum P (MATH.md)."""
        return float(2.0 * self.power.sum())

    @property
    def amplitude_sum(self) -> float:
        """sum |h0(k)| + |h0(-k)|: no height of this cascade can ever exceed it, at any t."""
        return float(np.abs(self.h0).sum() + np.abs(self.h0_minus_conj).sum())


@dataclass(frozen=True)
class OceanPlan:
    sea: SeaState
    settings: OceanSettings
    cascades: tuple[CascadePlan, ...]
    scale: float  # factor applied to Psi to meet a target Hs (1 without one)
    raw_grid_variance: float  # sum Psi dk^2 over all cascades before scaling, m^2

    @property
    def variance(self) -> float:
        return sum(c.variance for c in self.cascades)


def wave_numbers(size: int, patch: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Integer wave vectors (m, n) and k = (2 pi / patch)(m, n), both (N, N) [iy, ix] in FFT order."""
    index = np.fft.fftfreq(size, 1.0 / size).astype(np.int64)
    n, m = np.meshgrid(index, index, indexing="ij")
    dk = 2.0 * math.pi / patch
    return m, n, dk * m, dk * n


def mirrored(field: np.ndarray) -> np.ndarray:
    """field(-k) at the index of k: index (-iy mod N, -ix mod N)."""
    return np.roll(np.flip(field, axis=(0, 1)), 1, axis=(0, 1))


def cascade_bands(patches: tuple[float, ...], size: int) -> list[tuple[float, float]]:
    """Split |k| between cascades at the geometric mean of the smaller patch's fundamental and the
    larger patch's Nyquist wave number, so that no wavelength is counted twice."""
    cuts = [
        math.sqrt((2.0 * math.pi / small) * (math.pi * size / large))
        for large, small in zip(patches, patches[1:])
    ]
    return list(zip([0.0, *cuts], [*cuts, math.inf]))


def _band_limited_density(sea: SeaState, kx: np.ndarray, ky: np.ndarray, band: tuple[float, float]) -> np.ndarray:
    k = np.hypot(kx, ky)
    psi = sea.directional_spectrum(kx, ky)
    keep = (k >= band[0]) & (k < band[1]) & (k > 0.0)
    nyquist = (kx == kx.min()) | (ky == ky.min())
    return np.where(keep & ~nyquist, psi, 0.0)


def build_plan(sea: SeaState, settings: OceanSettings) -> OceanPlan:
    patches, size = settings.patches, settings.size
    bands = cascade_bands(patches, size)
    grids = [wave_numbers(size, patch) for patch in patches]
    densities = [_band_limited_density(sea, g[2], g[3], band) for g, band in zip(grids, bands)]
    raw = sum(float(psi.sum()) * (2.0 * math.pi / patch) ** 2 for psi, patch in zip(densities, patches))
    scale = _target_scale(sea, raw)
    cascades = []
    for index, ((m, n, kx, ky), psi, patch, band) in enumerate(zip(grids, densities, patches, bands)):
        power = scale * psi * (2.0 * math.pi / patch) ** 2 / 2.0
        xi_r, xi_i = wave_normals(settings.seed, index, m, n)
        h0 = (xi_r + 1j * xi_i) / math.sqrt(2.0) * np.sqrt(power)
        omega = sea.dispersion(np.hypot(kx, ky))
        if sea.loop_period is not None:
            omega = quantise(omega, sea.loop_period)
        cascades.append(
            CascadePlan(index, patch, size, band, kx, ky, omega, power, h0, np.conj(mirrored(h0)))
        )
    return OceanPlan(sea, settings, tuple(cascades), scale, raw)


def _target_scale(sea: SeaState, raw_variance: float) -> float:
    target = sea.target_variance
    if target is None:
        return 1.0
    if raw_variance <= 0.0:
        if target == 0.0:
            return 0.0
        raise WhitecapError(
            "hs", "the grid holds none of this spectrum's energy, so the target Hs cannot be met; "
            "widen patch or raise size so the peak wavelength fits"
        )
    return target / raw_variance
