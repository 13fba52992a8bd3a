import numpy as np
import pytest

from whitecap.sea.constants import GRAVITY, KINEMATIC_TENSION
from whitecap.sea.dispersion import Dispersion, domega_dk, omega, quantise, wavenumber

K = np.geomspace(1e-6, 1e4, 401)
SETTINGS = [(None, False), (None, True), (0.1, False), (3.0, True), (1e5, False)]


def test_deep_water_is_sqrt_gk():
    np.testing.assert_allclose(omega(K), np.sqrt(GRAVITY * K), rtol=1e-15)


@pytest.mark.parametrize("depth", [0.1, 2.0, 50.0, 1e5])
def test_finite_depth_is_sqrt_gk_tanh_kd(depth):
    np.testing.assert_allclose(omega(K, depth), np.sqrt(GRAVITY * K * np.tanh(K * depth)), rtol=1e-14)


def test_depth_limits():
    depth = 0.5
    shallow = K[K * depth < 1e-4]
    np.testing.assert_allclose(omega(shallow, depth), shallow * np.sqrt(GRAVITY * depth), rtol=1e-8)
    deep = K[K * depth > 20.0]
    np.testing.assert_allclose(omega(deep, depth), np.sqrt(GRAVITY * deep), rtol=1e-15)


def test_capillary_formula_and_where_it_matters():
    np.testing.assert_allclose(omega(K, 4.0, True),
                               np.sqrt((GRAVITY * K + KINEMATIC_TENSION * K**3) * np.tanh(4.0 * K)), rtol=1e-14)
    change = omega(K, None, True) / omega(K) - 1.0
    wavelength = 2.0 * np.pi / K
    assert change[wavelength >= 1.0].max() < 2e-4  # invisible for metre waves
    assert 0.005 < float(np.interp(0.12, wavelength[::-1], change[::-1])) < 0.02  # ~1 % at 12 cm
    assert change[wavelength <= 0.01].min() > 0.5  # ripples are capillary
    # capillary-gravity phase speed has its minimum (4gσ/ρ)^¼ ≈ 0.232 m/s at λ ≈ 1.73 cm
    fine = np.geomspace(100.0, 1000.0, 20001)
    speed = omega(fine, None, True) / fine
    assert speed.min() == pytest.approx((4.0 * GRAVITY * KINEMATIC_TENSION) ** 0.25, rel=1e-6)
    assert 2.0 * np.pi / fine[np.argmin(speed)] == pytest.approx(0.0173, rel=0.01)


def test_zero_wavenumber_has_zero_frequency():
    for depth, capillary in SETTINGS:
        assert omega(np.array([0.0]), depth, capillary)[0] == 0.0


@pytest.mark.parametrize("depth,capillary", SETTINGS)
def test_group_speed_matches_finite_differences(depth, capillary):
    k = np.geomspace(1e-4, 1e3, 57)
    step = 1e-6 * k
    numeric = (omega(k + step, depth, capillary) - omega(k - step, depth, capillary)) / (2.0 * step)
    np.testing.assert_allclose(domega_dk(k, depth, capillary), numeric, rtol=1e-7)


def test_group_speed_limits():
    k = np.array([0.0, 1e-300, 1e-8])
    np.testing.assert_allclose(domega_dk(k, 4.0), np.sqrt(GRAVITY * 4.0), rtol=1e-12)  # shallow: c_g = √(gd)
    assert domega_dk(np.array([0.0]))[0] == np.inf  # deep: the true limit, without a warning
    deep = np.geomspace(1e-3, 10.0, 9)
    np.testing.assert_allclose(domega_dk(deep), 0.5 * omega(deep) / deep, rtol=1e-15)  # c_g = c/2


@pytest.mark.parametrize("depth,capillary", SETTINGS)
def test_wavenumber_inverts_omega(depth, capillary):
    w = np.concatenate([[0.0], np.geomspace(1e-5, 1e4, 301)])
    k = wavenumber(w, depth, capillary)
    assert k[0] == 0.0
    np.testing.assert_allclose(omega(k, depth, capillary), w, rtol=1e-13)


@pytest.mark.parametrize("depth,capillary", SETTINGS)
def test_extreme_wavenumbers_are_finite(depth, capillary):
    k = np.array([1e-300, 1e-12, 1e6, 1e9])
    assert np.isfinite(omega(k, depth, capillary)).all()
    assert np.isfinite(domega_dk(k, depth, capillary)).all()


def test_quantise_rounds_to_the_loop_frequency():
    period = 100.0
    base = 2.0 * np.pi / period
    w = np.array([0.0, 0.4, 0.6, 1.0, 2.49, 2.51, 1000.3]) * base
    np.testing.assert_allclose(quantise(w, period) / base, [0, 0, 1, 1, 2, 3, 1000], atol=1e-9)
    cycles = quantise(np.geomspace(0.01, 30.0, 100), period) * period / (2.0 * np.pi)
    np.testing.assert_allclose(cycles, np.round(cycles), atol=1e-9)  # every mode repeats after T
    np.testing.assert_array_equal(quantise(w, None), w)


def test_dispersion_object_binds_settings():
    d = Dispersion(2.0, True)
    np.testing.assert_array_equal(d.omega(K), omega(K, 2.0, True))
    np.testing.assert_array_equal(d.group_speed(K), domega_dk(K, 2.0, True))
