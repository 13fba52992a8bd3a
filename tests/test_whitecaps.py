"""Whitecap coverage against nature (Monahan and O'Muircheartaigh 1980), where and how long foam lives,
and the calibration's own maths (whitecap/whitecaps.py, MATH.md §Foam)."""

import math

import numpy as np
import pytest

from whitecap.ocean import Ocean
from whitecap.plan import build_plan, implied_wind
from whitecap.sea import SeaState
from whitecap.sea.constants import GRAVITY
from whitecap.settings import FoamSettings, OceanSettings
from whitecap.whitecaps import NO_FOAM, StrainStatistics, calibrated_threshold, expected_coverage, monahan_coverage

TIMES = tuple(float(t) for t in np.arange(100.0, 136.0, 3.0))  # 12 frames, far past the history's reach


def fully_developed(u10: float, direction: float = 0.0) -> SeaState:
    return SeaState(spectrum="pierson-moskowitz", wind_speed=u10, wind_direction=direction)


def coverage(ocean: Ocean) -> float:
    """Mean foam over the tile and over frames 2 s apart: the whitecap fraction W."""
    return float(np.mean([ocean.frame(t, ("foam",)).cascade(0)["foam"].mean() for t in TIMES]))  # cascade 0 holds it


def test_monahan_curve():
    assert monahan_coverage(10.0) == pytest.approx(3.84e-6 * 10**3.41)
    assert 0.009 < monahan_coverage(10.0) < 0.011 and 0.09 < monahan_coverage(20.0) < 0.12
    assert monahan_coverage(0.0) == 0.0


def coverage_table(device: str, size: int, cascades: int, patch: float, winds: tuple[float, ...]) -> list[float]:
    return [coverage(Ocean(fully_developed(u), size=size, cascades=cascades, patch=patch, device=device))
            for u in winds]


def check_against_monahan(winds: tuple[float, ...], found: list[float]) -> None:
    for u, w in zip(winds, found):
        if u <= 3.0:
            assert w <= 1e-3, f"U10 {u} m/s: W = {w:.2%}, Beaufort 2 should barely foam"
        else:
            assert 0.5 <= w / monahan_coverage(u) <= 2.0, f"U10 {u} m/s: W = {w:.3%}, Monahan {monahan_coverage(u):.3%}"
    assert all(b > a for a, b in zip(found, found[1:])), f"coverage must grow with the wind: {found}"


def test_coverage_follows_monahan_on_a_small_grid(device):
    winds = (3.0, 8.0, 15.0, 25.0)
    check_against_monahan(winds, coverage_table(device, 128, 1, 1000.0, winds))


@pytest.mark.stress
@pytest.mark.parametrize(("size", "cascades"), [(128, 1), (256, 3)])
@pytest.mark.parametrize("patch", [1000.0, 400.0])
def test_coverage_follows_monahan_at_two_grids_and_two_patches(device, size, cascades, patch):
    winds = (3.0, 8.0, 12.0, 20.0, 25.0)
    check_against_monahan(winds, coverage_table(device, size, cascades, patch, winds))


def test_the_default_sea_shows_some_foam(device):
    sea = SeaState(spectrum="jonswap", wind_speed=10.0, fetch=100e3)
    assert coverage(Ocean(sea, device=device)) >= 1e-3


def test_a_sea_without_wind_foams_as_its_implied_wind_says(device):
    sea = SeaState(spectrum="pierson-moskowitz", hs=2.0, tp=8.0)
    u10 = implied_wind(sea)
    assert u10 == pytest.approx(0.855 * GRAVITY / (2 * math.pi / 8.0))
    assert 0.5 <= coverage(Ocean(sea, size=128, device=device)) / monahan_coverage(u10) <= 2.0


def test_a_calm_sea_and_a_flat_one_never_foam(device):
    calm = Ocean(SeaState(spectrum="pierson-moskowitz", wind_speed=0.0), size=32, device=device)
    assert calm.plan.foam_threshold == NO_FOAM and calm.frame(50.0, ("foam",)).foam.max() == 0.0
    flat = Ocean(fully_developed(15.0), size=64, chop=0.0, device=device)
    assert flat.frame(50.0, ("foam",)).foam.max() == 0.0


def test_coverage_scale_is_the_artists_knob(device):
    sea = fully_developed(12.0)
    plain, double = (coverage(Ocean(sea, size=128, device=device, foam=FoamSettings(coverage=k)))
                     for k in (1.0, 2.0))
    assert 1.5 < double / plain < 2.6


def test_whitecaps_ride_the_crests(device):
    ocean = Ocean(fully_developed(20.0), size=256, cascades=3, device=device)
    frame = ocean.frame(120.0, ("foam", "height"), cascades=(0,))
    assert np.corrcoef(frame.foam.ravel(), frame.height.ravel())[0, 1] > 0.05


@pytest.mark.parametrize("direction", [0.0, 90.0])
def test_foam_streaks_along_the_wind(device, direction):
    ocean = Ocean(fully_developed(15.0, direction), size=256, patch=250.0, device=device)
    along, across = 0.0, 0.0
    for t in (100.0, 120.0, 140.0):
        foam = ocean.frame(t, ("foam",)).foam
        spectrum = np.fft.fft2(foam - foam.mean())
        correlation = np.fft.ifft2(np.abs(spectrum) ** 2).real
        x_lags, y_lags = correlation[0, 1:6].sum(), correlation[1:6, 0].sum()  # arrays are [iy, ix]
        along, across = (along + x_lags, across + y_lags) if direction == 0.0 else (along + y_lags, across + x_lags)
    assert along > 1.05 * across


def test_foam_decays_no_faster_than_its_e_folding_time(device):
    settings = FoamSettings(decay=2.0)
    ocean = Ocean(fully_developed(20.0), size=64, patch=200.0, device=device, foam=settings)
    dt, before = 0.25, None
    for t in np.arange(60.0, 75.0, dt):
        foam = ocean.frame(float(t), ("foam",)).foam
        if before is not None:  # the history is max(a F, s): a texel only loses foam by e^{-dt/decay} a step
            assert np.all(foam >= math.exp(-dt / settings.decay) * before - 0.01)
        before = foam
    assert before.max() > 0.5


def test_foam_lives_on_cascade_zero_and_sample_reads_it(device):
    ocean = Ocean(fully_developed(20.0), size=64, cascades=3, device=device)
    frame = ocean.frame(80.0, ("foam",))
    assert frame.cascade(0)["foam"].max() > 0.0
    assert all(not frame.cascade(c)["foam"].any() for c in (1, 2))
    x = np.array([0.0, 13.7, 400.2])
    np.testing.assert_allclose(frame.sample("foam", x, x), frame.sample("foam", x + ocean.patches[0], x))
    assert np.all((frame.sample("foam", x, x) >= 0.0) & (frame.sample("foam", x, x) <= 1.0))


def test_whole_surface_folds_where_no_cascade_does_alone():
    """Three cascades of a gale: their summed strain breaks though each one's own Jacobian stays above
    the threshold almost everywhere."""
    ocean = Ocean(fully_developed(20.0), size=64, cascades=3, backend="reference")
    alone = [ocean.frame(80.0, ("jacobian",), cascades=(c,)).jacobian.min() for c in range(3)]
    foam = ocean.frame(80.0, ("foam",), cascades=(0,)).foam
    threshold = ocean.plan.foam_threshold
    assert min(alone) > threshold - 0.1 and foam.max() == 1.0


def test_expected_coverage_is_the_history_rule():
    rng = np.random.default_rng(3)
    series = 1.0 - np.abs(rng.normal(0.0, 0.2, (500, 12)))
    a, threshold, ramp = 0.9, 0.8, 0.1
    brute = []
    for row in series:  # row[j] is J at j steps back: run the recursion forwards in time
        foam = 0.0
        for j in reversed(range(series.shape[1])):
            foam = max(a * foam, min(max((threshold - row[j]) / ramp, 0.0), 1.0))
        brute.append(foam)
    assert expected_coverage(series, threshold, ramp, a) == pytest.approx(np.mean(brute))


def test_calibration_meets_its_target_and_grows_with_it():
    plan = build_plan(fully_developed(12.0), OceanSettings(size=64))
    modes = [(c.kx, c.ky, c.power, c.omega) for c in plan.cascades]
    statistics = StrainStatistics.of(modes, 1.0)
    thresholds = [calibrated_threshold(statistics, w, 0.1, 3.5, 0.25) for w in (0.005, 0.02, 0.08)]
    assert thresholds[0] < thresholds[1] < thresholds[2]
    assert calibrated_threshold(statistics, 0.0, 0.1, 3.5, 0.25) == NO_FOAM
    series = statistics.series(0.25, 56)
    assert expected_coverage(series, thresholds[1], 0.1, math.exp(-0.25 / 3.5)) == pytest.approx(0.02, rel=1e-3)


def test_strain_covariance_is_the_spectral_sum():
    plan = build_plan(fully_developed(12.0), OceanSettings(size=32, chop=1.3))
    c = plan.cascades[0]
    k = np.hypot(c.kx, c.ky)
    dxx = np.divide(-c.kx**2, k, out=np.zeros_like(k), where=k > 0)
    statistics = StrainStatistics.of([(c.kx, c.ky, c.power, c.omega)], 1.3)
    assert statistics.weight[:, 0, 0].sum() == pytest.approx(float((2 * c.power * (1.3 * dxx) ** 2).sum()), rel=1e-12)


def test_a_mode_that_never_moves_joins_the_slowest_band():
    kx, ky = np.array([0.1, 0.2, 0.3]), np.array([0.0, 0.1, 0.2])
    power, omega = np.array([1.0, 2.0, 3.0]), np.array([0.0, 1.0, 2.0])
    statistics = StrainStatistics.of([(kx, ky, power, omega)], 1.0)
    moving = StrainStatistics.of([(kx[1:], ky[1:], power[1:], omega[1:])], 1.0)
    still = np.array([-0.1, 0.0, 0.0])  # chop (-kx² / k, -ky² / k, -kx ky / k) of the mode at omega 0
    assert np.allclose(statistics.weight.sum(axis=0), moving.weight.sum(axis=0) + 2.0 * np.outer(still, still))
    assert np.all(np.isfinite(statistics.omega)) and statistics.omega.min() < moving.omega.min()
