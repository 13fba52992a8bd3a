"""A sea's non-directional content: S(ω) and E(k) = ∫Ψ(k, θ) k dθ, tied by one dispersion.

E(k) dk = S(ω) dω, so E(k) = S(ω(k)) dω/dk and S(ω) = E(k(ω)) / (dω/dk). Then the directional
spectrum is Ψ(k, θ) = E(k) D(ω, θ) / k, which is S(ω) D (dω/dk) / k (MATH.md §Spectra; paper eq. 26).
"""

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from .dispersion import Dispersion
from .quadrature import Rule

Spectrum1D = Callable[[np.ndarray], np.ndarray]


@dataclass(frozen=True)
class Radial:
    frequency: Spectrum1D  # S(ω), m²·s/rad; zero at ω = 0
    wavenumber: Spectrum1D  # E(k), m²·(rad/m)⁻¹; zero at k = 0
    m0: float  # ∫S dω = ∫E dk, m²
    peak_omega: float  # rad/s; 0 for a calm sea

    def scaled_to(self, m0: float) -> "Radial":
        """The same shape carrying variance m0 exactly."""
        factor = m0 / self.m0
        return Radial(
            frequency=lambda w: factor * self.frequency(w),
            wavenumber=lambda k: factor * self.wavenumber(k),
            m0=m0,
            peak_omega=self.peak_omega,
        )


def _zeros(x: np.ndarray) -> np.ndarray:
    return np.zeros_like(np.asarray(x, dtype=np.float64))


CALM = Radial(frequency=_zeros, wavenumber=_zeros, m0=0.0, peak_omega=0.0)


def _wavenumber_from_frequency(spectrum: Spectrum1D, dispersion: Dispersion, k: np.ndarray) -> np.ndarray:
    k = np.asarray(k, dtype=np.float64)
    s = spectrum(dispersion.omega(k))
    out = np.zeros_like(k)
    live = s > 0  # every S here is 0 at ω = 0, so dω/dk is never taken at k = 0
    out[live] = s[live] * dispersion.group_speed(k[live])
    return out


def _frequency_from_wavenumber(spectrum: Spectrum1D, dispersion: Dispersion, w: np.ndarray) -> np.ndarray:
    w = np.asarray(w, dtype=np.float64)
    out = np.zeros(w.size)
    live = np.flatnonzero(w.ravel() > 0)
    k = dispersion.wavenumber(w.ravel()[live])
    e = spectrum(k)
    hot = e > 0
    out[live[hot]] = e[hot] / dispersion.group_speed(k[hot])
    return out.reshape(w.shape)


def _parabolic_peak(x: np.ndarray, y: np.ndarray) -> float:
    """Vertex of the parabola through the largest sample of y(x) and its two neighbours."""
    i = int(np.argmax(y))
    if i == 0 or i == y.size - 1:
        return float(x[i])
    (x0, x1, x2), (y0, y1, y2) = x[i - 1:i + 2], y[i - 1:i + 2]
    num = (x1 - x0) ** 2 * (y1 - y2) - (x1 - x2) ** 2 * (y1 - y0)
    den = (x1 - x0) * (y1 - y2) - (x1 - x2) * (y1 - y0)
    return float(x1 - 0.5 * num / den) if den != 0 else float(x1)


def from_frequency(spectrum: Spectrum1D, dispersion: Dispersion, rule: Rule, peak_omega: float | None = None) -> Radial:
    """Radial of a frequency spectrum; m0 by `rule` over ω, peak from the rule's largest node
    unless known (a piecewise-linear table peaks on a node)."""
    values = spectrum(rule.nodes)
    return Radial(
        frequency=spectrum,
        wavenumber=lambda k: _wavenumber_from_frequency(spectrum, dispersion, k),
        m0=rule.integrate(values),
        peak_omega=float(rule.nodes[np.argmax(values)]) if peak_omega is None else peak_omega,
    )


def from_wavenumber(spectrum: Spectrum1D, dispersion: Dispersion, rule: Rule) -> Radial:
    """Radial of a wavenumber spectrum E(k); m0 by `rule` over k, peak of S(ω) refined in ln ω."""
    values = spectrum(rule.nodes)
    w = dispersion.omega(rule.nodes)
    s = values / dispersion.group_speed(rule.nodes)
    return Radial(
        frequency=lambda x: _frequency_from_wavenumber(spectrum, dispersion, x),
        wavenumber=spectrum,
        m0=rule.integrate(values),
        peak_omega=float(np.exp(_parabolic_peak(np.log(w), s))),
    )
