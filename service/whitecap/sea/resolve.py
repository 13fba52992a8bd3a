"""SeaState settings → the sea's radial spectrum and the wave age its spreading reads."""

from dataclasses import dataclass
from functools import partial
from typing import TYPE_CHECKING

import numpy as np

from . import spectra
from .constants import CALM_WIND, FULLY_DEVELOPED_WAVE_AGE, GRAVITY
from .dispersion import Dispersion
from .quadrature import log_rule, trapezoid_rule
from .radial import CALM, Radial, from_frequency, from_wavenumber

if TYPE_CHECKING:
    from .state import SeaState

_NO_ENERGY = 1e-300  # m0 below this (m²) cannot be scaled to a target without overflow


@dataclass(frozen=True)
class Resolved:
    radial: Radial
    wave_age: float  # U ωp/g: the Mitsuyasu and Hasselmann spreading read it


def wind_shaped(state: "SeaState") -> bool:
    """Whether the spectrum's shape (its peak) comes from the wind rather than from tp or a table."""
    return state.spectrum == "phillips" or (state.spectrum != "table" and state.tp_input is None)


def _jonswap_params(state: "SeaState") -> tuple[float, float, float]:
    """(α, ωp, γ); γ = 1 for Pierson–Moskowitz."""
    gamma = 1.0 if state.spectrum == "pierson-moskowitz" else state.gamma
    if state.tp_input is not None:
        omega_p = 2.0 * np.pi / state.tp_input
        return spectra.alpha_for_hs(state.target_hs, omega_p, gamma), omega_p, gamma
    u = state.wind_speed_u10
    if state.spectrum == "pierson-moskowitz":
        return *spectra.pm_wind_params(u), gamma
    return *spectra.fetch_params(u, state.fetch), gamma


def _frequency_shape(state: "SeaState", dispersion: Dispersion) -> Radial:
    if state.spectrum == "table":
        nodes = np.array([w for w, _ in state.table])
        return from_frequency(partial(spectra.table_spectrum, table=state.table), dispersion, trapezoid_rule(nodes))
    alpha, omega_p, gamma = _jonswap_params(state)
    jonswap = partial(spectra.jonswap, alpha=alpha, omega_p=omega_p, gamma=gamma)
    if state.spectrum != "tma":
        return from_frequency(jonswap, dispersion, spectra.moment_rule(omega_p), peak_omega=omega_p)
    depth = state.depth

    def tma(w: np.ndarray) -> np.ndarray:
        return jonswap(w) * spectra.tma_factor(w, depth)

    # Φ = 1 above ωh = 2, so the ω⁻⁵ tail correction holds from 4√(g/d) on.
    rule = spectra.moment_rule(omega_p, 4.0 * np.sqrt(GRAVITY / depth))
    return from_frequency(tma, dispersion, rule, peak_omega=omega_p)


def _phillips_shape(state: "SeaState", dispersion: Dispersion) -> Radial:
    """E(k) = π A k⁻³ exp(−1/(kL)²) exp(−k²l²): ∫πD dθ = π keeps m0 = πAU⁴/(2g²) for every D."""
    u, cutoff = state.wind_speed_u10, state.small_wave_cutoff
    amplitude = 1.0 if state.target_hs is not None else state.phillips_amplitude  # a target sets A
    length = u * u / GRAVITY
    k_hi = 1e4 / length if cutoff == 0.0 else max(min(1e4 / length, 30.0 / cutoff), 1.0 / length)

    def radial(k: np.ndarray) -> np.ndarray:
        return np.pi * k * spectra.phillips_isotropic(k, amplitude, u, cutoff)

    return from_wavenumber(radial, dispersion, log_rule(0.02 / length, k_hi, tail_power=3.0))


def resolve(state: "SeaState") -> Resolved:
    """Raises ValueError when a target height meets a shape with no energy."""
    height, u = state.target_hs, state.wind_speed_u10
    calm = height == 0.0 or (wind_shaped(state) and (u is None or u < CALM_WIND))
    radial = CALM
    if not calm:
        dispersion = Dispersion(state.depth, state.capillary)
        shape = _phillips_shape if state.spectrum == "phillips" else _frequency_shape
        radial = shape(state, dispersion)
    if radial.m0 < _NO_ENERGY:
        if height:
            raise ValueError(f"the spectrum has no energy to scale to the target height {height} m "
                             "(check table, small_wave_cutoff or wind_speed)")
        radial = CALM
    elif height is not None:
        radial = radial.scaled_to((height / 4.0) ** 2)
    age = FULLY_DEVELOPED_WAVE_AGE if u is None or u < CALM_WIND else u * radial.peak_omega / GRAVITY
    return Resolved(radial, age)
