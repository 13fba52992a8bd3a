"""One-sided frequency spectra S(ω) (m²·s/rad) and the Phillips wavenumber spectrum (MATH.md §Spectra)."""

from collections.abc import Sequence
from functools import lru_cache

import numpy as np

from .constants import FULLY_DEVELOPED_WAVE_AGE, GRAVITY
from .quadrature import Rule, log_rule

PM_ALPHA = 0.0081  # Phillips constant of the Pierson–Moskowitz wind form
CHI_FULLY_DEVELOPED = 1.7e4  # cap on the dimensionless fetch χ = gF/U²
SIGMA_BELOW, SIGMA_ABOVE = 0.07, 0.09  # JONSWAP peak widths for ω ≤ ωp and ω > ωp
_NO_ENERGY_BELOW = 0.1  # (ωp/ω)⁴ ≥ 1e4 there, so exp(−5/4 (ωp/ω)⁴) underflows to 0


def moment_rule(omega_p: float, omega_max: float = 0.0) -> Rule:
    """Log-spaced rule for m0 of a JONSWAP-like spectrum peaking at ωp, with its ω⁻⁵ tail."""
    return log_rule(_NO_ENERGY_BELOW * omega_p, max(1e3 * omega_p, omega_max), tail_power=5.0)


def jonswap(omega: np.ndarray, alpha: float, omega_p: float, gamma: float = 3.3) -> np.ndarray:
    """S = α g² ω⁻⁵ exp(−5/4 (ωp/ω)⁴) γ^r, r = exp(−(ω−ωp)²/(2σ²ωp²)) (MATH.md §Spectra).

    γ = 1 is Pierson–Moskowitz.
    """
    x = np.asarray(omega, dtype=np.float64) / omega_p
    out = np.zeros_like(x)
    live = x >= _NO_ENERGY_BELOW
    xl = x[live]
    sigma = np.where(xl <= 1.0, SIGMA_BELOW, SIGMA_ABOVE)
    peak = gamma ** np.exp(-((xl - 1.0) ** 2) / (2.0 * sigma**2))
    out[live] = alpha * GRAVITY**2 * omega_p**-5 * xl**-5 * np.exp(-1.25 * xl**-4) * peak
    return out


@lru_cache(maxsize=64)
def _unit_m0(gamma: float) -> float:
    """m0 of `jonswap` with α g² = 1 and ωp = 1; exactly 1/5 for γ = 1 (Pierson–Moskowitz)."""
    if gamma == 1.0:
        return 0.2
    rule = moment_rule(1.0)
    return rule.integrate(jonswap(rule.nodes, GRAVITY**-2, 1.0, gamma))


def alpha_for_hs(hs: float, omega_p: float, gamma: float) -> float:
    """α that gives 4√m0 = Hs; m0 = α g² ωp⁻⁴ · m0_unit(γ)."""
    return (hs / 4.0) ** 2 * omega_p**4 / (GRAVITY**2 * _unit_m0(gamma))


def pm_wind_params(wind_speed: float) -> tuple[float, float]:
    """(α, ωp) of the Pierson–Moskowitz wind form: α = 0.0081, ωp = 0.855 g/U10."""
    return PM_ALPHA, FULLY_DEVELOPED_WAVE_AGE * GRAVITY / wind_speed


def fetch_params(wind_speed: float, fetch: float) -> tuple[float, float]:
    """(α, ωp) of fetch-limited JONSWAP: α = 0.076 χ^−0.22, ωp = 22 (g²/(UF))^(1/3) = 22 (g/U) χ^(−1/3).

    χ = gF/U² is capped at 1.7e4 for both, so very long fetches give the fully developed sea
    (ωp → 0.856 g/U, close to Pierson–Moskowitz) instead of ever-growing waves.
    """
    u2 = wind_speed * wind_speed
    chi = CHI_FULLY_DEVELOPED if GRAVITY * fetch > CHI_FULLY_DEVELOPED * u2 else GRAVITY * fetch / u2
    return 0.076 * chi**-0.22, 22.0 * GRAVITY / wind_speed * chi ** (-1.0 / 3.0)


def pierson_moskowitz(omega: np.ndarray, hs: float, tp: float) -> np.ndarray:
    """S = (5/16) Hs² ωp⁴ ω⁻⁵ exp(−5/4 (ωp/ω)⁴), ωp = 2π/Tp: 4√m0 = Hs exactly."""
    omega_p = 2.0 * np.pi / tp
    return jonswap(omega, alpha_for_hs(hs, omega_p, 1.0), omega_p, 1.0)


def pierson_moskowitz_wind(omega: np.ndarray, wind_speed: float) -> np.ndarray:
    return jonswap(omega, *pm_wind_params(wind_speed), 1.0)


def jonswap_fetch(omega: np.ndarray, wind_speed: float, fetch: float, gamma: float = 3.3) -> np.ndarray:
    return jonswap(omega, *fetch_params(wind_speed, fetch), gamma)


def jonswap_hs_tp(omega: np.ndarray, hs: float, tp: float, gamma: float = 3.3) -> np.ndarray:
    omega_p = 2.0 * np.pi / tp
    return jonswap(omega, alpha_for_hs(hs, omega_p, gamma), omega_p, gamma)


def tma_factor(omega: np.ndarray, depth: float) -> np.ndarray:
    """Kitaigorodskii depth factor Φ(ωh), ωh = ω√(d/g): ½ωh² (≤ 1), 1 − ½(2 − ωh)² (< 2), 1."""
    wh = np.asarray(omega, dtype=np.float64) * np.sqrt(depth / GRAVITY)
    shallow, middle = wh <= 1.0, (wh > 1.0) & (wh < 2.0)
    return np.piecewise(wh, [shallow, middle], [lambda x: 0.5 * x**2, lambda x: 1.0 - 0.5 * (2.0 - x) ** 2, 1.0])


def table_spectrum(omega: np.ndarray, table: Sequence[tuple[float, float]]) -> np.ndarray:
    """Piecewise-linear S(ω) through (ω, S) pairs with increasing ω; zero outside the table."""
    w, s = np.asarray(table, dtype=np.float64).T
    return np.interp(np.asarray(omega, dtype=np.float64), w, s, left=0.0, right=0.0)


def phillips_isotropic(k: np.ndarray, amplitude: float, wind_speed: float, cutoff: float = 0.0) -> np.ndarray:
    """A k⁻⁴ exp(−1/(kL)²) exp(−k²l²), L = U²/g: the Phillips Ψ(k) without its angular factor.

    Written as A L⁴ (kL)⁻⁴ … and evaluated only where kL > 0.02 (below, exp(−2500) = 0), so
    neither k = 0 nor a tiny L overflows.
    """
    k = np.asarray(k, dtype=np.float64)
    length = wind_speed * wind_speed / GRAVITY
    kl = k * length
    out = np.zeros_like(k)
    live = kl > 0.02
    x = kl[live]
    out[live] = amplitude * length**4 * x**-4 * np.exp(-(x**-2)) * np.exp(-((k[live] * cutoff) ** 2))
    return out


def phillips(
    kx: np.ndarray, ky: np.ndarray, amplitude: float, wind_speed: float,
    wind_unit: tuple[float, float], cutoff: float = 0.0,
) -> np.ndarray:
    """Ψ(k) = A k⁻⁴ (k̂·ŵ)² exp(−1/(kL)²) exp(−k²l²) (MATH.md §Spectra; the paper's exp(−1/(kL)) is a typo)."""
    kx, ky = np.broadcast_arrays(np.asarray(kx, dtype=np.float64), np.asarray(ky, dtype=np.float64))
    k2 = kx * kx + ky * ky
    along = kx * wind_unit[0] + ky * wind_unit[1]
    cos2 = np.divide(along * along, k2, out=np.zeros_like(k2), where=k2 > 0)
    return phillips_isotropic(np.sqrt(k2), amplitude, wind_speed, cutoff) * cos2


# Default Phillips A: the same Hs as a fully developed Pierson–Moskowitz sea at the same wind.
# πAU⁴/(2g²) = α U⁴/(5 · 0.855⁴ g²)  ⇒  A = 2α/(5π · 0.855⁴) ≈ 1.93e-3 (Hs ≈ 0.22 U10²/g).
PHILLIPS_AMPLITUDE = 2.0 * PM_ALPHA / (5.0 * np.pi * FULLY_DEVELOPED_WAVE_AGE**4)
