import math

import numpy as np
import pytest
from hypothesis import given, strategies as st

from whitecap.ocean import Ocean
from whitecap.plan import build_plan, cascade_bands, mirrored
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


def test_each_mode_belongs_to_exactly_one_cascade():
    p = plan(cascades=3, size=32)
    for c in p.cascades:
        k = np.hypot(c.kx, c.ky)
        live = c.power > 0
        assert np.all((k[live] >= c.band[0]) & (k[live] < c.band[1]))
    assert all(c.variance > 0 for c in p.cascades)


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
