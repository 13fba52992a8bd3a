import math

import numpy as np
import pytest

from whitecap.sea import spreading
from whitecap.sea.constants import GRAVITY
from whitecap.sea.spreading import cos2s, spread

NAMES = ["cos2", "cos2-symmetric", "donelan-banner", "hasselmann", "mitsuyasu"]
RATIOS = np.array([0.0, 0.01, 0.3, 0.8, 0.95, 1.0, 1.3, 1.6, 2.5, 10.0, 100.0])


def circle_integral(name: str, swell: float, wave_age: float) -> np.ndarray:
    """∫D dθ over (−π, π] by a trapezoid in v with θ = π sin³(πv/2)-graded nodes: cos^{2s}(θ/2) has
    a |θ ∓ π|^{2s} cusp at the back of the circle that a uniform grid resolves only as h^{2s+1}."""
    v = np.linspace(-1.0, 1.0, 20_001)
    theta = np.pi * np.sin(0.5 * np.pi * v) ** 3
    dtheta = np.pi * 3 * np.sin(0.5 * np.pi * v) ** 2 * np.cos(0.5 * np.pi * v) * 0.5 * np.pi
    d = spread(name, RATIOS[:, None], theta[None, :], swell, wave_age)
    return np.trapezoid(d * dtheta, v, axis=1)


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("swell", [0.0, 0.4, 1.0])
@pytest.mark.parametrize("wave_age", [0.86, 2.5])
def test_integrates_to_one_over_the_circle(name, swell, wave_age):
    np.testing.assert_allclose(circle_integral(name, swell, wave_age), 1.0, rtol=1e-6)


@pytest.mark.parametrize("name", NAMES)
def test_even_peaked_downwind_and_periodic(name):
    theta = np.linspace(0.01, 3.0, 50)
    r = np.full_like(theta, 1.2)
    np.testing.assert_allclose(spread(name, r, theta), spread(name, r, -theta), rtol=1e-12)
    np.testing.assert_allclose(spread(name, r, theta + 2 * np.pi), spread(name, r, theta), rtol=1e-9)
    assert np.all(spread(name, r, theta) <= spread(name, np.array([1.2]), np.array([0.0])))


def test_cos2_has_no_upwind_energy_and_symmetric_has_half():
    upwind = np.linspace(0.5 * np.pi + 1e-9, np.pi, 100)
    assert np.all(spreading.cos2(None, upwind) == 0.0)
    np.testing.assert_allclose(spreading.cos2(None, np.array([0.0])), 2.0 / np.pi)
    np.testing.assert_allclose(spreading.cos2_symmetric(None, np.pi - upwind), spreading.cos2_symmetric(None, upwind),
                               rtol=1e-9, atol=1e-15)


def test_donelan_banner_beta():
    r = np.array([0.5, 0.94, 1.0, 1.59, 1.6, 5.0])
    expected = [2.61 * 0.5**1.3, 2.61 * 0.94**1.3, 2.28, 2.28 * 1.59**-1.3,
                10 ** (-0.4 + 0.8393 * math.exp(-0.567 * math.log(1.6**2))),
                10 ** (-0.4 + 0.8393 * math.exp(-0.567 * math.log(25.0)))]
    np.testing.assert_allclose(spreading.donelan_banner_beta(r), expected, rtol=1e-14)
    np.testing.assert_allclose(spreading.donelan_banner(np.zeros(3), np.array([0.0, 1.0, 3.0])), 1.0 / (2 * np.pi))


@pytest.mark.parametrize("s", [0.0, 0.5, 3.0, 40.0, 1e4, 1e7])
def test_cos2s_normaliser_is_exact(s):
    width = min(np.pi, 40.0 / math.sqrt(s + 1.0))  # cos^{2s}(θ/2) ≈ exp(−sθ²/4)
    theta = np.linspace(-width, width, 400_001)
    total = float(np.trapezoid(cos2s(np.full_like(theta, s), theta), theta))
    assert total == pytest.approx(1.0, rel=1e-6)
    assert math.exp(spreading.log_cos2s_norm(np.array(s))) == pytest.approx(
        2 * math.sqrt(math.pi) * math.gamma(s + 0.5) / math.gamma(s + 1) if s < 100 else math.sqrt(4 * math.pi / s),
        rel=1e-12 if s < 100 else 1e-4)


def test_mitsuyasu_and_hasselmann_exponents():
    age = 1.4
    sp = 11.5 * age**-2.5  # 11.5 (U ωp/g)^−2.5
    r = np.array([0.5, 1.0, 2.0])
    np.testing.assert_allclose(spreading.mitsuyasu_s(r, age), [sp * 0.5**5, sp, sp * 2**-2.5], rtol=1e-14)
    mu = -2.33 - 1.45 * (age - 1.17)
    np.testing.assert_allclose(spreading.hasselmann_s(r, age), [6.97 * 0.5**4.06, 9.77, 9.77 * 2**mu], rtol=1e-14)


def test_swell_term_uses_peak_over_omega():
    r = np.array([0.0, 0.5, 1.0, 4.0])
    expected = 16 * 0.25 * np.array([1.0, np.tanh(2.0), np.tanh(1.0), np.tanh(0.25)])
    np.testing.assert_allclose(spreading.swell_s(r, 0.5), expected)
    assert np.all(spreading.swell_s(r, 0.0) == 0.0)


@pytest.mark.parametrize("name", NAMES)
def test_swell_narrows_the_spreading(name):
    r = np.array([1.0])
    peaks = [float(spread(name, r, np.array([0.0]), swell)[0]) for swell in (0.0, 0.5, 1.0)]
    assert peaks[0] < peaks[1] < peaks[2]


def _independent(name: str, r: float, theta: float, age: float) -> float:
    """Each spreading option's D(θ) written out from its source, with its own normaliser."""
    def cos2s_of(s: float) -> float:
        return abs(math.cos(theta / 2)) ** (2 * s) * math.gamma(s + 1) / (2 * math.sqrt(math.pi) * math.gamma(s + 0.5))

    t = math.remainder(theta, 2 * math.pi)
    if name == "cos2":
        return 2 / math.pi * math.cos(t) ** 2 if abs(t) <= math.pi / 2 else 0.0
    if name == "cos2-symmetric":
        return math.cos(t) ** 2 / math.pi
    if name == "donelan-banner":
        beta = 2.61 * r**1.3 if r < 0.95 else 2.28 * r**-1.3 if r < 1.6 else 10 ** (-0.4 + 0.8393 * math.exp(-0.567 * math.log(r * r)))
        return beta / (2 * math.tanh(beta * math.pi)) / math.cosh(beta * t) ** 2
    if name == "mitsuyasu":  # Mitsuyasu 1975 as Horvath 2015 gives it
        sp = 11.5 * age**-2.5
        return cos2s_of(sp * r**5 if r <= 1 else sp * r**-2.5)
    mu = -2.33 - 1.45 * (age - 1.17)  # hasselmann, Hasselmann 1980
    return cos2s_of(6.97 * r**4.06 if r < 1 else 9.77 * r**mu)


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("age", [0.855, 1.9])
def test_each_option_matches_its_formula(name, age):
    ratios, thetas = (0.5, 0.97, 1.0, 1.3, 2.2, 4.0), (-2.5, -0.7, 0.0, 0.3, 1.2, 3.0)
    got = spread(name, np.array(ratios)[:, None], np.array(thetas)[None, :], 0.0, age)
    want = [[_independent(name, r, t, age) for t in thetas] for r in ratios]
    np.testing.assert_allclose(got, want, rtol=1e-9, atol=1e-300)


def test_young_mitsuyasu_sea_spreads_broadly():
    from whitecap.sea import SeaState

    sea = SeaState(wind_speed=15.0, fetch=1e5, spreading="mitsuyasu")
    age = 15.0 * sea.peak_omega / GRAVITY
    assert 11.5 * age**-2.5 == pytest.approx(5.46, abs=0.05)
    assert float(spreading.mitsuyasu_s(np.array(1.0), age)) == pytest.approx(5.46, abs=0.05)
