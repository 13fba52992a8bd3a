import math

import numpy as np
import pytest

from whitecap.sea import SeaState, spectra
from whitecap.sea.constants import GRAVITY


def dense_m0(spectrum, omega_p: float) -> float:
    """An independent m0: plain trapezoid on 400k linear points plus the ω⁻⁵ tail."""
    w = np.linspace(0.05 * omega_p, 60.0 * omega_p, 400_001)
    s = spectrum(w)
    return float(np.trapezoid(s, w) + s[-1] * w[-1] / 4.0)


@pytest.mark.parametrize("hs,tp", [(0.3, 3.0), (2.0, 8.0), (14.0, 17.0)])
def test_pierson_moskowitz_by_hs_tp_meets_hs(hs, tp):
    m0 = dense_m0(lambda w: spectra.pierson_moskowitz(w, hs, tp), 2.0 * math.pi / tp)
    assert 4.0 * math.sqrt(m0) == pytest.approx(hs, rel=1e-6)


def test_pierson_moskowitz_closed_form():
    """(5/16) Hs² ωp⁴ ω⁻⁵ exp(−5/4 (ωp/ω)⁴), MATH.md §Spectra (the paper's eq. 29 is garbled)."""
    hs, tp = 3.0, 9.0
    wp = 2.0 * math.pi / tp
    w = np.geomspace(0.3, 5.0, 50) * wp
    expected = 5.0 / 16.0 * hs**2 * wp**4 * w**-5 * np.exp(-1.25 * (wp / w) ** 4)
    np.testing.assert_allclose(spectra.pierson_moskowitz(w, hs, tp), expected, rtol=1e-13)


@pytest.mark.parametrize("u", [3.0, 10.0, 25.0])
def test_pierson_moskowitz_wind(u):
    wp = 0.855 * GRAVITY / u  # U10 form: MATH.md §Spectra, 0.877 g/U19.5 = 0.855 g/U10
    m0 = dense_m0(lambda w: spectra.pierson_moskowitz_wind(w, u), wp)
    assert m0 == pytest.approx(0.0081 * GRAVITY**2 / (5.0 * wp**4), rel=1e-7)
    sea = SeaState(spectrum="pierson-moskowitz", wind_speed=u)
    assert sea.m0 == pytest.approx(m0, rel=1e-7)
    assert sea.peak_omega == pytest.approx(wp, rel=1e-15)


@pytest.mark.parametrize("gamma", [1.0, 2.0, 3.3, 5.0, 7.0])
def test_jonswap_by_hs_tp_meets_hs(gamma):
    hs, tp = 2.5, 7.0
    wp = 2.0 * math.pi / tp
    m0 = dense_m0(lambda w: spectra.jonswap_hs_tp(w, hs, tp, gamma), wp)
    assert 4.0 * math.sqrt(m0) == pytest.approx(hs, rel=1e-6)
    w = np.linspace(0.8, 1.2, 4001) * wp
    assert w[np.argmax(spectra.jonswap_hs_tp(w, hs, tp, gamma))] == pytest.approx(wp, rel=1e-3)


def test_jonswap_peak_enhancement_is_gamma_at_the_peak():
    wp = 0.9
    w = np.array([wp, 3 * wp])
    ratio = spectra.jonswap(w, 0.01, wp, 3.3) / spectra.jonswap(w, 0.01, wp, 1.0)
    assert ratio[0] == pytest.approx(3.3, rel=1e-14)
    assert ratio[1] == pytest.approx(1.0, abs=1e-12)


def test_fetch_params_grow_then_saturate():
    alpha, wp = spectra.fetch_params(10.0, 1e5)
    chi = GRAVITY * 1e5 / 100.0
    assert alpha == pytest.approx(0.076 * chi**-0.22, rel=1e-14)
    assert wp == pytest.approx(22.0 * (GRAVITY**2 / (10.0 * 1e5)) ** (1 / 3), rel=1e-14)
    peaks = [spectra.fetch_params(10.0, f)[1] for f in (1e3, 1e4, 1e5)]
    assert peaks[0] > peaks[1] > peaks[2]  # longer fetch, longer waves
    capped = spectra.fetch_params(10.0, 1e7)
    assert capped == spectra.fetch_params(10.0, 1.7e4 * 100.0 / GRAVITY * 1.5)  # χ capped
    assert capped[1] == pytest.approx(0.856 * GRAVITY / 10.0, rel=2e-3)  # ≈ the fully developed PM peak


def test_tma_factor_shape():
    d = 4.0
    wh = np.linspace(0.0, 3.0, 3001)
    phi = spectra.tma_factor(wh / math.sqrt(d / GRAVITY), d)
    assert phi[0] == 0.0 and np.all(np.diff(phi) >= -1e-15) and np.all(phi <= 1.0)
    np.testing.assert_allclose(phi[wh <= 1.0], 0.5 * wh[wh <= 1.0] ** 2, rtol=1e-12)
    np.testing.assert_allclose(phi[wh >= 2.0], 1.0)
    np.testing.assert_allclose(spectra.tma_factor(np.array([1.0, 2.0]) / math.sqrt(d / GRAVITY), d), [0.5, 1.0])


def test_tma_below_jonswap_and_equal_in_deep_water():
    common = dict(wind_speed=12.0, fetch=5e4)
    deep = SeaState(spectrum="jonswap", **common)
    w = np.geomspace(0.05, 20.0, 500)
    for depth in (0.5, 5.0, 50.0):
        assert np.all(SeaState(spectrum="tma", depth=depth, **common).omega_spectrum(w) <= deep.omega_spectrum(w))
    very_deep = SeaState(spectrum="tma", depth=1e5, **common)
    np.testing.assert_allclose(very_deep.omega_spectrum(w), deep.omega_spectrum(w), rtol=1e-12)
    assert very_deep.m0 == pytest.approx(deep.m0, rel=1e-9)
    assert SeaState(spectrum="tma", depth=2.0, **common).m0 < 0.9 * deep.m0


def test_table_interpolates_and_is_zero_outside():
    table = [(0.5, 0.0), (1.0, 2.0), (2.0, 1.0)]
    s = spectra.table_spectrum(np.array([0.1, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0]), table)
    np.testing.assert_allclose(s, [0.0, 0.0, 1.0, 2.0, 1.5, 1.0, 0.0])
    sea = SeaState(spectrum="table", table=table)
    assert sea.m0 == pytest.approx(0.25 * 2.0 + 0.5 * 3.0, rel=1e-14)  # trapezoid of a polyline is exact
    assert sea.peak_omega == 1.0


def bessel_k1(x: float) -> float:
    """K1(x) = ∫_0^∞ exp(−x cosh t) cosh t dt: double-exponential decay, so a trapezoid is exact."""
    t = np.linspace(0.0, 12.0, 200_001)
    f = np.exp(-x * np.cosh(t)) * np.cosh(t)
    return float(np.trapezoid(f, t))


def test_bessel_k1_reference():
    assert bessel_k1(1.0) == pytest.approx(0.6019072301972346, rel=1e-12)  # A&S table 9.8
    assert bessel_k1(2.0) == pytest.approx(0.1398658818165224, rel=1e-12)
    x, euler = 0.01, 0.5772156649015329  # small-x series (A&S 9.6.11) to O(x³ ln x)
    series = 1 / x + x / 2 * (math.log(x / 2) + euler) - x / 4 + x**3 / 16 * (math.log(x / 2) + euler - 1.25)
    assert bessel_k1(x) == pytest.approx(series, rel=1e-12)


@pytest.mark.parametrize("u", [5.0, 20.0])
def test_phillips_m0_closed_form(u):
    """m0 = πAU⁴/(2g²) for the symmetric |k̂·ŵ|² (MATH.md §Normalisation; the paper drops the π)."""
    sea = SeaState(spectrum="phillips", wind_speed=u, spreading="cos2-symmetric")
    expected = math.pi * sea.phillips_amplitude * u**4 / (2.0 * GRAVITY**2)
    assert sea.m0 == pytest.approx(expected, rel=1e-8)
    assert sea.hs == pytest.approx(5.01 * math.sqrt(sea.phillips_amplitude) * u**2 / GRAVITY, rel=1e-3)


@pytest.mark.parametrize("cutoff", [0.05, 0.5, 3.0])
def test_phillips_m0_with_small_wave_suppression(cutoff):
    """m0 = πA l L K1(2l/L)."""
    u = 8.0
    length = u * u / GRAVITY
    sea = SeaState(spectrum="phillips", wind_speed=u, small_wave_cutoff=cutoff)
    expected = math.pi * sea.phillips_amplitude * cutoff * length * bessel_k1(2.0 * cutoff / length)
    assert sea.m0 == pytest.approx(expected, rel=1e-8)


def test_phillips_literal_form():
    """Ψ = A k⁻⁴ (k̂·ŵ)² exp(−1/(kL)²) (squared: MATH.md §Spectra), and SeaState's cos2-symmetric is that Ψ."""
    u, a = 10.0, 2e-3
    length = u * u / GRAVITY
    k = np.array([0.5, 1.0, 2.0]) / length
    psi = spectra.phillips(k, 0.0 * k, a, u, (1.0, 0.0))
    np.testing.assert_allclose(psi, a * k**-4 * np.exp(-1.0 / (k * length) ** 2), rtol=1e-14)
    assert spectra.phillips(np.array([0.0]), np.array([0.0]), a, u, (1.0, 0.0))[0] == 0.0
    sea = SeaState(spectrum="phillips", wind_speed=u, phillips_amplitude=a, spreading="cos2-symmetric",
                   wind_direction=30.0)
    kx, ky = np.meshgrid(np.linspace(-0.5, 0.5, 41), np.linspace(-0.5, 0.5, 41))
    np.testing.assert_allclose(sea.directional_spectrum(kx, ky), spectra.phillips(kx, ky, a, u, sea.wind_unit),
                               rtol=1e-12, atol=0.0)


def test_phillips_default_amplitude_matches_fully_developed_hs():
    for u in (5.0, 15.0):
        phillips = SeaState(spectrum="phillips", wind_speed=u)
        pm = SeaState(spectrum="pierson-moskowitz", wind_speed=u)
        assert phillips.hs == pytest.approx(pm.hs, rel=1e-8)
    assert spectra.PHILLIPS_AMPLITUDE == pytest.approx(2 * 0.0081 / (5 * math.pi * 0.855**4), rel=1e-12)


def test_phillips_energy_is_the_same_for_every_spreading():
    m0 = {name: SeaState(spectrum="phillips", wind_speed=12.0, spreading=name).m0
          for name in ("cos2", "cos2-symmetric", "donelan-banner", "hasselmann", "mitsuyasu")}
    assert max(m0.values()) == pytest.approx(min(m0.values()), rel=1e-15)


@pytest.mark.parametrize("depth,capillary", [(None, False), (3.0, True)])
def test_phillips_frequency_spectrum_integrates_to_m0(depth, capillary):
    sea = SeaState(spectrum="phillips", wind_speed=10.0, depth=depth, capillary=capillary, small_wave_cutoff=0.01)
    w = np.geomspace(0.02, 5e3, 200_001) * sea.peak_omega
    assert float(np.trapezoid(sea.omega_spectrum(w), w)) == pytest.approx(sea.m0, rel=1e-5)
    assert float(w[np.argmax(sea.omega_spectrum(w))]) == pytest.approx(sea.peak_omega, rel=1e-4)
