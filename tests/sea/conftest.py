"""Shared quadrature for the sea-state tests: ∫∫Ψ d²k on a polar grid around the peak."""

from collections.abc import Callable

import numpy as np
import pytest

from whitecap.sea import SeaState
from whitecap.sea.dispersion import wavenumber


def polar_integral(sea: SeaState, n_k: int = 400, n_theta: int = 360,
                   span: tuple[float, float] = (0.05, 300.0)) -> float:
    """∫∫Ψ k dk dθ: trapezoid in ln k over ω ∈ span·ωp, periodic trapezoid in θ."""
    lo, hi = (float(wavenumber(f * sea.peak_omega, sea.depth, sea.capillary)) for f in span)
    k = np.geomspace(lo, hi, n_k)
    theta = np.linspace(-np.pi, np.pi, n_theta, endpoint=False)
    kk, tt = np.meshgrid(k, theta, indexing="ij")
    psi = sea.directional_spectrum(kk * np.cos(tt), kk * np.sin(tt))
    ring = psi.sum(axis=1) * (2.0 * np.pi / n_theta)
    return float(np.trapezoid(ring * k * k, np.log(k)))


@pytest.fixture
def polar() -> Callable[..., float]:
    return polar_integral
