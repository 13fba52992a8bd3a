import math

import numpy as np
import pytest
from hypothesis import given, strategies as st

from whitecap.ocean import Ocean
from whitecap.plan import band_weight, build_plan, cascade_bands, mirrored
from whitecap.report import sea_report
from whitecap.sea import SeaState
from whitecap.settings import OceanSettings

WINDY = SeaState(spectrum="jonswap", wind_speed=12.0, fetch=50e3)


def plan(sea=WINDY, **kw):
    return build_plan(sea, OceanSettings(**{"size": 64, "patch": 400.0, **kw}))


def test_mode_zero_and_the_nyquist_row_and_column_carry_no_energy():
    c = plan().cascades[0]
    n = c.size
    assert c.h0[0, 0] == 0
    assert np.all(c.h0[n // 2, :] == 0) and np.all(c.h0[:, n // 2] == 0)


def test_h0_minus_is_the_conjugate_mirror():
    c = plan().cascades[0]
    assert np.array_equal(c.h0_minus_conj, np.conj(mirrored(c.h0)))
    assert np.array_equal(mirrored(mirrored(c.h0)), c.h0)


@given(st.sampled_from([16, 32, 64]), st.integers(0, 2**32))
def test_a_seed_keeps_the_long_waves_at_any_size(small, seed):
    coarse = plan(size=small, seed=seed).cascades[0]
    fine = plan(size=small * 4, seed=seed).cascades[0]
    m = np.fft.fftfreq(small, 1 / small).astype(int)
    keep = np.abs(m) < small // 2
    rows = np.ix_(m[keep] % (small * 4), m[keep] % (small * 4))
    assert np.array_equal(coarse.h0[np.ix_(keep, keep)], fine.h0[rows])


def test_the_same_parameters_give_the_same_bytes():
    assert plan(seed=5).cascades[0].h0.tobytes() == plan(seed=5).cascades[0].h0.tobytes()
    assert plan(seed=5).cascades[0].h0.tobytes() != plan(seed=6).cascades[0].h0.tobytes()


@given(st.floats(0.05, 20.0), st.floats(3.0, 16.0), st.sampled_from([1, 2, 3]))
def test_a_target_hs_is_met_exactly_by_the_grid_variance(hs, tp, cascades):
    sea = SeaState(spectrum="jonswap", hs=hs, tp=tp)
    p = build_plan(sea, OceanSettings(size=64, patch=2000.0, cascades=cascades))
    assert 4 * math.sqrt(p.variance) == pytest.approx(hs, rel=1e-12)


def test_cascade_bands_tile_the_wave_numbers_without_overlap():
    bands = cascade_bands((1000.0, 190.0, 35.0), 128)
    assert bands[0][0] == 0 and bands[-1][1] == math.inf
    for (_, hi), (lo, _) in zip(bands, bands[1:]):
        assert hi == lo
    for (large, small), (_, cut) in zip(zip((1000.0, 190.0), (190.0, 35.0)), bands):
        assert 2 * math.pi / small < cut < math.pi * 128 / large


def test_each_mode_belongs_to_its_cascade_by_the_share_of_its_cell_in_the_band():
    p = plan(cascades=3, size=32)
    for c in p.cascades:
        k = np.hypot(c.kx, c.ky)
        live = c.power > 0
        reach = 2 * math.pi / c.patch / math.sqrt(2)
        assert np.all((k[live] >= c.band[0] - reach) & (k[live] < c.band[1] + reach))
    assert all(c.variance > 0 for c in p.cascades)
    bands = p.cascades[1].band, p.cascades[2].band
    c = p.cascades[1]
    dk = 2 * math.pi / c.patch
    shares = band_weight(c.kx, c.ky, bands[0], dk) + band_weight(c.kx, c.ky, bands[1], dk)
    k = np.hypot(c.kx, c.ky)
    np.testing.assert_allclose(shares[k >= bands[0][0] + dk], 1.0)  # the cut between them splits each cell


def _band_integral(sea: SeaState, band: tuple[float, float]) -> float:
    """∫∫ Ψ over lo <= |k| < hi by a polar trapezoid, independent of the grid."""
    ks = np.geomspace(band[0], band[1], 6000)
    theta = np.linspace(-math.pi, math.pi, 1441)
    k, t = np.meshgrid(ks, theta, indexing="ij")
    psi = sea.directional_spectrum(k * np.cos(t), k * np.sin(t)) * k
    return float(np.trapezoid(np.trapezoid(psi, theta, axis=1), ks))


@pytest.mark.parametrize("sea", [WINDY, SeaState(spectrum="pierson-moskowitz", wind_speed=15.0)])
@pytest.mark.parametrize("size", [128, 256])
def test_each_finer_cascade_holds_its_bands_integral(sea, size):
    p = build_plan(sea, OceanSettings(size=size, patch=1000.0, cascades=3))
    for c in p.cascades[1:2]:  # bands inside the grid: no square corners or Nyquist lines cut them
        assert c.variance == pytest.approx(_band_integral(sea, c.band), rel=3e-3)
    report = sea_report(p)
    assert abs(report.missed_energy) < 0.01
    assert report.missed_energy == pytest.approx(1.0 - p.raw_grid_variance / sea.m0)


def test_loop_period_rounds_omega_to_its_harmonics():
    sea = SeaState(spectrum="jonswap", wind_speed=12.0, fetch=50e3, loop_period=200.0)
    c = build_plan(sea, OceanSettings(size=32, patch=400.0)).cascades[0]
    harmonic = c.omega / (2 * math.pi / 200.0)
    assert np.allclose(harmonic, np.round(harmonic), atol=1e-9)


def test_the_target_hs_is_met_on_average_over_seeds():
    sea = SeaState(spectrum="pierson-moskowitz", hs=2.5, tp=8.0)
    variances = [Ocean(sea, size=32, patch=800.0, seed=seed, backend="reference").frame(5.0).height.var()
                 for seed in range(120)]
    standard_error = np.std(variances) / math.sqrt(len(variances))
    assert abs(np.mean(variances) - (2.5 / 4) ** 2) < 4 * standard_error
