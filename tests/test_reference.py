"""Invariants of the float64 reference (MATH.md §Amplitudes, §Evolution, §Jacobian), property-tested."""

import math

import numpy as np
import pytest
from hypothesis import given, strategies as st

from whitecap.fields import FIELDS, spectral_multiplier
from whitecap.ocean import Ocean
from whitecap.plan import mirrored
from whitecap.reference import height_spectrum, synthesise
from whitecap.sea import SeaState

winds = st.floats(2.0, 40.0)
directions = st.floats(-180.0, 360.0)
sizes = st.sampled_from([16, 32, 64])
seeds = st.integers(0, 2**40)
times = st.floats(0.0, 1e6)


def sea(wind=10.0, direction=0.0, **kw):
    return SeaState(spectrum="jonswap", wind_speed=wind, wind_direction=direction, fetch=80e3, **kw)


def reference(s, **kw):
    return Ocean(s, backend="reference", **{"size": 32, "patch": 300.0, **kw})


@given(winds, directions, sizes, seeds, times)
def test_the_evolved_spectrum_is_hermitian(wind, direction, size, seed, t):
    c = reference(sea(wind, direction), size=size, seed=seed).plan.cascades[0]
    h = height_spectrum(c, t)
    assert np.allclose(mirrored(h), np.conj(h), rtol=0, atol=1e-14 * (np.abs(h).max() + 1e-300))


@given(winds, directions, seeds, times, st.sampled_from(sorted(FIELDS)))
def test_every_field_is_real(wind, direction, seed, t, name):
    c = reference(sea(wind, direction), seed=seed).plan.cascades[0]
    field = synthesise(spectral_multiplier(name, c.kx, c.ky) * height_spectrum(c, t))
    assert np.abs(field.imag).max() <= 1e-12 * (np.abs(field.real).max() + 1e-300)


@given(winds, seeds, times)
def test_parseval_ties_the_field_variance_to_the_spectrum(wind, seed, t):
    c = reference(sea(wind), seed=seed).plan.cascades[0]
    h = height_spectrum(c, t)
    field = synthesise(h).real
    assert field.var() == pytest.approx(np.sum(np.abs(h) ** 2), rel=1e-9)


def test_field_variance_averages_to_twice_the_power_sum():
    s = sea(12.0)
    variances = [reference(s, seed=seed).frame(3.0).height.var() for seed in range(200)]
    expected = reference(s).plan.variance
    standard_error = np.std(variances) / math.sqrt(len(variances))
    assert abs(np.mean(variances) - expected) < 4 * standard_error


@given(winds, directions, seeds, times, st.floats(0.0, 3.0), st.sampled_from(["spectral", "finite-difference"]))
def test_mean_jacobian_is_one(wind, direction, seed, t, chop, normals):
    o = reference(sea(wind, direction), seed=seed, chop=chop, normals=normals)
    assert o.frame(t, ("jacobian",)).jacobian.mean() == pytest.approx(1.0, abs=1e-12)


@pytest.mark.parametrize("normals", ["spectral", "finite-difference"])
def test_a_calm_sea_is_flat_with_unit_jacobian(normals):
    f = reference(SeaState(spectrum="jonswap", wind_speed=0.0, fetch=1e4), normals=normals).frame(
        5.0, ("height", "displacement", "normal", "jacobian", "foam"))
    assert np.all(f.height == 0) and np.all(f.displacement == 0) and np.all(f.foam == 0)
    assert np.all(f.jacobian == 1)
    assert np.array_equal(f.normal, np.broadcast_to([0.0, 0.0, 1.0], f.normal.shape))


@given(st.floats(4.0, 30.0), st.sampled_from([0.0, 90.0, 200.0, -45.0]), seeds)
def test_waves_travel_along_the_wind(wind, direction, seed):
    o = reference(sea(wind, direction), seed=seed, size=64, patch=600.0, chop=0.0)
    before, after = (o.frame(t, ("height",)).height for t in (10.0, 10.05))
    c = o.plan.cascades[0]
    spectrum = height_spectrum(c, 10.0)
    hx, hy = (synthesise(spectral_multiplier(n, c.kx, c.ky) * spectrum).real for n in ("hx", "hy"))
    # h(x - c t): dh/dt = -c . grad h, so the rate correlates negatively with the downwind slope
    wind_x, wind_y = math.cos(math.radians(direction)), math.sin(math.radians(direction))
    downwind_slope = wind_x * hx + wind_y * hy
    assert np.mean((after - before) * downwind_slope) < 0


def test_normals_are_unit_and_up_where_the_surface_does_not_fold():
    f = reference(sea(25.0), size=64, chop=1.0).frame(7.0, ("normal", "jacobian"))
    assert np.allclose(np.linalg.norm(f.normal, axis=-1), 1.0, atol=1e-12)
    assert np.all(f.normal[..., 2][f.jacobian > 0] > 0)


def test_finite_differences_lose_slope_that_spectral_derivatives_keep():
    """MATH.md §Normals: central differences scale each slope by sin(k d)/(k d) (a documented trade-off)."""
    s = SeaState(spectrum="phillips", wind_speed=10.0)
    spectral = reference(s, size=64, patch=100.0, chop=0.0).frame(1.0, ("normal",)).normal
    fd = reference(s, size=64, patch=100.0, chop=0.0, normals="finite-difference").frame(1.0, ("normal",)).normal
    tilt = lambda n: np.sqrt(np.mean(n[..., 0] ** 2 + n[..., 1] ** 2))  # noqa: E731
    assert tilt(fd) < tilt(spectral)
