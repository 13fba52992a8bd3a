"""Spectrum plan: the pure, float64 join of a sea state and grid settings into per-cascade arrays.

Everything a backend needs per cascade (wave vectors, omega(k), h0(k), conj(h0(-k))) is computed
here once, on the host, so every backend and device starts from the same bits.
"""

import math
from dataclasses import dataclass
from functools import cached_property, lru_cache

import numpy as np

from whitecap.errors import WhitecapError
from whitecap import whitecaps
from whitecap.random import wave_normals
from whitecap.sea import SeaState
from whitecap.sea.constants import CALM_WIND, FULLY_DEVELOPED_WAVE_AGE, GRAVITY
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
        """Var[h] of this cascade's field: 2 sum P (MATH.md §Amplitudes)."""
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

    @cached_property
    def foam_threshold(self) -> float:
        """The Jacobian below which the surface breaks: as set, or calibrated (MATH.md §Foam) so that, on
        this grid, the fully developed sea in this sea's wind (a sea without wind: this sea itself)
        shows `coverage` times Monahan's whitecap fraction at that wind."""
        foam = self.settings.foam
        if foam.threshold is not None:
            return foam.threshold
        u10 = implied_wind(self.sea)
        if u10 < CALM_WIND:
            return whitecaps.NO_FOAM
        reference = fully_developed_reference(self.sea, u10) if self.sea.wind_speed_u10 is not None else None
        modes = []
        for c in self.cascades:
            power = c.power if reference is None else _power(reference, c.kx, c.ky, c.band, c.patch)
            gain = whitecaps.interpolation_gain(c.kx, c.ky, c.spacing) if c.index else 1.0
            omega = c.omega if reference is None else reference.dispersion(np.hypot(c.kx, c.ky))
            modes.append((c.kx, c.ky, power * gain, omega))
        target = foam.coverage * whitecaps.monahan_coverage(u10)
        return whitecaps.calibrated_threshold(whitecaps.StrainStatistics.of(modes, self.settings.chop), target,
                                              foam.ramp, foam.decay, foam.step)


def implied_wind(sea: SeaState) -> float:
    """U10 of the sea: as given, else that of the fully developed sea with the same peak,
    U10 = 0.855 g / ωp (a sea given by Hs and Tp, or by a table)."""
    u10 = sea.wind_speed_u10
    if u10 is not None:
        return u10
    return FULLY_DEVELOPED_WAVE_AGE * GRAVITY / sea.peak_omega if sea.peak_omega > 0.0 else 0.0


def fully_developed_reference(sea: SeaState, u10: float) -> SeaState:
    """The Pierson–Moskowitz sea in a wind of u10 and this sea's direction, depth and spreading."""
    return SeaState(spectrum="pierson-moskowitz", wind_speed=min(u10, 60.0), wind_direction=sea.wind_direction,
                    depth=sea.depth, spreading=sea.spreading, swell=sea.swell,
                    small_wave_cutoff=sea.small_wave_cutoff, capillary=sea.capillary)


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


def _cell_offsets(dk: float) -> tuple[np.ndarray, np.ndarray]:
    offsets = (np.arange(_CELL_SAMPLES) + 0.5) / _CELL_SAMPLES - 0.5
    ox, oy = np.meshgrid(dk * offsets, dk * offsets)
    return ox.ravel(), oy.ravel()


def band_weight(kx: np.ndarray, ky: np.ndarray, band: tuple[float, float], dk: float) -> np.ndarray:
    """The fraction of each mode's cell (the dk x dk square about k) that lies in the band lo <= |k| < hi,
    so that a cascade's modes sample its band's area exactly: a lattice point counted whole just inside
    a cut over-represents the band there (by about 9 % a few cells out from the origin)."""
    k = np.hypot(kx, ky)
    lo, hi = band
    inside = ((k >= lo) & (k < hi)).astype(np.float64)
    reach = dk / math.sqrt(2.0)
    edge = (np.abs(k - lo) < reach) | (np.abs(k - hi) < reach)
    if edge.any():
        ox, oy = _cell_offsets(dk)
        sub = np.hypot(kx[edge][:, None] + ox, ky[edge][:, None] + oy)
        inside[edge] = ((sub >= lo) & (sub < hi)).mean(axis=1)
    return inside


_CELL_SAMPLES = 16  # per side of a cell, for band_weight and cell means
_CELL_MEAN_REACH = 12.0  # |k| / dk below which a finer cascade's density is its cell's mean, not its centre's


def _band_limited_density(sea: SeaState, kx: np.ndarray, ky: np.ndarray, band: tuple[float, float],
                          dk: float) -> np.ndarray:
    """Ψ sampled for the modes of one cascade's band: the cell's centre value times the part of the cell
    in the band; within _CELL_MEAN_REACH cells of the origin of a cascade whose band starts above 0, the
    mean of Ψ over the cell's part in the band, where Ψ ∝ k^-4 changes too fast across a cell for its
    centre to stand for it (MATH.md §Cascades)."""
    k = np.hypot(kx, ky)
    nyquist = (kx == kx.min()) | (ky == ky.min())
    psi = np.where((k > 0.0) & ~nyquist, sea.directional_spectrum(kx, ky) * band_weight(kx, ky, band, dk), 0.0)
    near = (k < _CELL_MEAN_REACH * dk) & (psi > 0.0) if band[0] > 0.0 else np.zeros_like(nyquist)
    if near.any():
        ox, oy = _cell_offsets(dk)
        sx, sy = kx[near][:, None] + ox, ky[near][:, None] + oy
        sub = np.hypot(sx, sy)
        psi[near] = (sea.directional_spectrum(sx, sy) * ((sub >= band[0]) & (sub < band[1]))).mean(axis=1)
    return psi


def _power(sea: SeaState, kx: np.ndarray, ky: np.ndarray, band: tuple[float, float], patch: float) -> np.ndarray:
    """Per-mode variance P(k) = Ψ Δk² / 2 of the sea within the band, unscaled."""
    dk = 2.0 * math.pi / patch
    return _band_limited_density(sea, kx, ky, band, dk) * dk**2 / 2.0


_KEPT_NORMALS_SIZE = 1024  # N up to which a cascade's deviates (16 MB at 1024²) are kept for the next sea


def _normals(seed: int, cascade: int, m: np.ndarray, n: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The deviates of a cascade's modes, which depend on the seed and the grid, not on the sea: a
    service's sea change reuses them (they are 40 % of building a plan)."""
    size = m.shape[0]
    return _kept_normals(seed, cascade, size) if size <= _KEPT_NORMALS_SIZE else wave_normals(seed, cascade, m, n)


@lru_cache(maxsize=4)  # a 4-cascade ocean
def _kept_normals(seed: int, cascade: int, size: int) -> tuple[np.ndarray, np.ndarray]:
    m, n, _, _ = wave_numbers(size, 1.0)  # the integer wave vectors: the patch does not enter
    normals = wave_normals(seed, cascade, m, n)
    for deviates in normals:
        deviates.flags.writeable = False
    return normals


def build_plan(sea: SeaState, settings: OceanSettings) -> OceanPlan:
    patches, size = settings.patches, settings.size
    bands = cascade_bands(patches, size)
    grids = [wave_numbers(size, patch) for patch in patches]
    densities = [_band_limited_density(sea, g[2], g[3], band, 2.0 * math.pi / patch)
                 for g, band, patch in zip(grids, bands, patches)]
    raw = sum(float(psi.sum()) * (2.0 * math.pi / patch) ** 2 for psi, patch in zip(densities, patches))
    scale = _target_scale(sea, raw)
    cascades = []
    for index, ((m, n, kx, ky), psi, patch, band) in enumerate(zip(grids, densities, patches, bands)):
        power = scale * psi * (2.0 * math.pi / patch) ** 2 / 2.0
        xi_r, xi_i = _normals(settings.seed, index, m, n)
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
