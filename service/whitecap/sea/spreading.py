"""Directional spreading D(ω, θ) with ∫D dθ = 1 over θ ∈ (−π, π], θ measured from the wind.

Every function takes ratio = ω/ωp and θ (radians, any real value; wrapped here).
"""

import math
from collections.abc import Callable
from typing import Literal

import numpy as np

from .constants import FULLY_DEVELOPED_WAVE_AGE

SpreadingName = Literal["cos2", "cos2-symmetric", "donelan-banner", "hasselmann", "mitsuyasu"]
SWELL_S = 16.0  # Horvath 2015: s += 16 tanh(ωp/ω) ξ²
_CHUNK = 2048  # distinct frequencies normalised at once (memory: chunk × 321 doubles)


def _tanh_sinh(n: int = 321, reach: float = 3.2) -> tuple[np.ndarray, np.ndarray]:
    """Double-exponential rule on [−1, 1]: exact to ~1e-15 even for the |θ ∓ π|^{2s} cusps of
    cos^{2s}(θ/2) at the ends of the circle (Gauss–Legendre leaves ~1e-6 there)."""
    t = np.linspace(-reach, reach, n)
    inner = 0.5 * np.pi * np.sinh(t)
    weights = (t[1] - t[0]) * 0.5 * np.pi * np.cosh(t) / np.cosh(inner) ** 2
    return np.tanh(inner), weights


_RULE_NODES, _RULE_WEIGHTS = _tanh_sinh()
_lgamma = np.vectorize(math.lgamma, otypes=[np.float64])

Base = Callable[[np.ndarray, np.ndarray], np.ndarray]


def wrap(theta: np.ndarray) -> np.ndarray:
    """θ mapped into [−π, π)."""
    return np.remainder(np.asarray(theta, dtype=np.float64) + np.pi, 2.0 * np.pi) - np.pi


def cos2(ratio: np.ndarray, theta: np.ndarray) -> np.ndarray:
    """(2/π) cos²θ downwind (|θ| ≤ π/2), 0 upwind: the paper's |k̂·ŵ|² with Tessendorf's suppression."""
    theta = wrap(theta)
    return np.where(np.abs(theta) <= 0.5 * np.pi, (2.0 / np.pi) * np.cos(theta) ** 2, 0.0)


def cos2_symmetric(ratio: np.ndarray, theta: np.ndarray) -> np.ndarray:
    """(1/π) cos²θ on the full circle: the literal |k̂·ŵ|², as much energy upwind as downwind."""
    return np.cos(wrap(theta)) ** 2 / np.pi


def donelan_banner_beta(ratio: np.ndarray) -> np.ndarray:
    """βs = 2.61 r^1.3 (r < 0.95), 2.28 r^−1.3 (r < 1.6), 10^(−0.4 + 0.8393 e^{−0.567 ln r²}) above."""
    r = np.asarray(ratio, dtype=np.float64)
    low, high = r < 0.95, r >= 1.6
    return np.piecewise(r, [low, ~low & ~high, high], [
        lambda x: 2.61 * x**1.3,
        lambda x: 2.28 * x**-1.3,
        lambda x: 10.0 ** (-0.4 + 0.8393 * np.exp(-0.567 * np.log(x * x))),
    ])


def donelan_banner(ratio: np.ndarray, theta: np.ndarray) -> np.ndarray:
    """D = βs/(2 tanh(βs π)) sech²(βs θ); βs → 0 (ω → 0) is the uniform 1/(2π)."""
    x = np.pi * donelan_banner_beta(ratio)
    x_over_tanh = np.divide(x, np.tanh(x), out=np.ones_like(x), where=x > 1e-8)
    e = np.exp(-2.0 * np.abs(x * wrap(theta) / np.pi))
    return x_over_tanh / (2.0 * np.pi) * 4.0 * e / (1.0 + e) ** 2


def log_cos2s_norm(s: np.ndarray) -> np.ndarray:
    """ln ∫_{−π}^{π} cos^{2s}(θ/2) dθ = ln(2√π Γ(s+½)/Γ(s+1)), stable for large s."""
    s = np.asarray(s, dtype=np.float64)
    unique, inverse = np.unique(s.ravel(), return_inverse=True)  # s repeats once per |k| ring
    log_norm = math.log(2.0 * math.sqrt(math.pi)) + _lgamma(unique + 0.5) - _lgamma(unique + 1.0)
    return log_norm[inverse].reshape(s.shape)


def cos2s(s: np.ndarray, theta: np.ndarray) -> np.ndarray:
    """Normalised cos^{2s}(θ/2) (Horvath 2015, the Mitsuyasu and Hasselmann forms)."""
    half = np.abs(np.cos(0.5 * wrap(theta)))
    return half ** (2.0 * s) * np.exp(-log_cos2s_norm(s))


def mitsuyasu_s(ratio: np.ndarray, wave_age: float) -> np.ndarray:
    """s = sp r⁵ (r ≤ 1), sp r^−2.5 (r > 1), sp = 11.5 (U ωp/g)^−2.5 (Mitsuyasu 1975; Horvath 2015):
    young seas (large U ωp/g) spread broadly."""
    r = np.asarray(ratio, dtype=np.float64)
    sp = 11.5 * wave_age**-2.5
    return np.piecewise(r, [r <= 1.0], [lambda x: sp * x**5, lambda x: sp * x**-2.5])


def hasselmann_s(ratio: np.ndarray, wave_age: float) -> np.ndarray:
    """s = 6.97 r^4.06 (r < 1), 9.77 r^(−2.33 − 1.45 (U ωp/g − 1.17)) (r ≥ 1)."""
    r = np.asarray(ratio, dtype=np.float64)
    mu = -2.33 - 1.45 * (wave_age - 1.17)
    return np.piecewise(r, [r < 1.0], [lambda x: 6.97 * x**4.06, lambda x: 9.77 * x**mu])


def swell_s(ratio: np.ndarray, swell: float) -> np.ndarray:
    """Horvath's swell term 16 tanh(ωp/ω) ξ² (note ωp/ω); tanh(ωp/ω) = 1 to float64 for ω < ωp/20."""
    r = np.asarray(ratio, dtype=np.float64)
    tanh = np.piecewise(r, [r > 0.05], [lambda x: np.tanh(1.0 / x), 1.0])
    return SWELL_S * swell**2 * tanh


def _narrowed(base: Base, half_width: float, ratio: np.ndarray, theta: np.ndarray, s: np.ndarray) -> np.ndarray:
    """base(θ)·cos^{2s}(θ/2) renormalised: Horvath's s += s_swell, carried over to a base that has
    no s. The normaliser (tanh-sinh over the base's support) is computed once per distinct ω."""
    unique, inverse = np.unique(ratio.ravel(), return_inverse=True)
    s_unique = np.zeros_like(unique)
    s_unique[inverse] = s.ravel()
    nodes, weights = half_width * _RULE_NODES, half_width * _RULE_WEIGHTS
    norm = np.empty_like(unique)
    for start in range(0, unique.size, _CHUNK):
        r = unique[start:start + _CHUNK, None]
        lobe = np.cos(0.5 * nodes) ** (2.0 * s_unique[start:start + _CHUNK, None])
        norm[start:start + _CHUNK] = (base(r, nodes) * lobe) @ weights
    lobe = np.abs(np.cos(0.5 * wrap(theta))) ** (2.0 * s)
    return base(ratio, theta) * lobe / norm[inverse].reshape(ratio.shape)


_BASES: dict[str, tuple[Base, float]] = {
    "cos2": (cos2, 0.5 * np.pi),
    "cos2-symmetric": (cos2_symmetric, np.pi),
    "donelan-banner": (donelan_banner, np.pi),
}
_S_FORMS: dict[str, Callable[[np.ndarray, float], np.ndarray]] = {
    "hasselmann": hasselmann_s,
    "mitsuyasu": mitsuyasu_s,
}


def spread(
    name: SpreadingName, ratio: np.ndarray, theta: np.ndarray,
    swell: float = 0.0, wave_age: float = FULLY_DEVELOPED_WAVE_AGE,
) -> np.ndarray:
    """D(ω, θ) for ratio = ω/ωp, θ from the wind, swell ξ ∈ [0, 1], wave age U ωp/g."""
    ratio, theta = np.broadcast_arrays(np.asarray(ratio, dtype=np.float64), np.asarray(theta, dtype=np.float64))
    extra = swell_s(ratio, swell)
    if name in _S_FORMS:
        return cos2s(_S_FORMS[name](ratio, wave_age) + extra, theta)
    base, half_width = _BASES[name]
    if swell == 0.0:
        return base(ratio, theta)
    return _narrowed(base, half_width, ratio, theta, extra)
