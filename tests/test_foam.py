"""The foam history rule (whitecap/foam.py): deterministic in any order, bounded, blended smoothly."""

import numpy as np
import pytest
from hypothesis import given, strategies as st

from whitecap.foam import CONTINUE, RESTART, SKIP, FoamClock
from whitecap.ocean import Ocean
from whitecap.sea import SeaState
from whitecap.settings import FoamSettings

STORM = SeaState(spectrum="jonswap", wind_speed=30.0, fetch=300e3)
CLOCK = FoamClock(FoamSettings(decay=1.0, step=0.25, warmup=2.0))  # epoch R = 8 steps


@given(st.integers(-10**6, 10**9))
def test_blend_weights_sum_to_one_and_vanish_at_each_restart(index):
    mix = CLOCK.mix(index * CLOCK.step)
    assert sum(mix.weights) == pytest.approx(1.0)
    for c in (0, 1):
        if CLOCK.age(c, index) == 0:
            assert mix.weights[c] == 0.0


@given(st.one_of(st.none(), st.integers(-100, 100)), st.integers(-100, 100))
def test_steps_replay_each_accumulator_from_its_last_restart(done, target):
    steps = CLOCK.steps(done, target)
    for c in (0, 1):
        restart = target - CLOCK.age(c, target)
        modes = [s.modes[c] for s in steps]
        indices = [s.index for s in steps if s.modes[c] != SKIP]
        if done is not None and restart < done <= target:
            assert indices == list(range(done + 1, target + 1)) and RESTART not in modes
        else:
            assert indices == list(range(restart + 1, target + 1))
            assert modes.count(RESTART) == (1 if indices else 0)
    assert len(steps) <= 2 * CLOCK.epoch


def ocean(backend, device=None):
    kw = {"device": device} if backend == "opencl" else {}
    return Ocean(STORM, size=32, patch=200.0, chop=2.0, backend=backend,
                 foam=FoamSettings(decay=1.0, step=0.25, warmup=2.0), **kw)


@pytest.mark.parametrize("backend", ["reference", "opencl"])
def test_foam_is_the_same_bits_in_order_out_of_order_and_cold(backend, device):
    times = [0.1 * i for i in range(80)]
    in_order = ocean(backend, device)
    sequential = {t: in_order.frame(t, ("foam",)).foam for t in times}
    shuffled = ocean(backend, device)
    for t in reversed(times[::7]):
        assert np.array_equal(shuffled.frame(t, ("foam",)).foam, sequential[t])
    assert np.array_equal(ocean(backend, device).frame(times[-1], ("foam",)).foam, sequential[times[-1]])
    assert sequential[times[-1]].max() > 0.05


def test_foam_stays_in_the_unit_interval_over_many_steps(device):
    o = ocean("opencl", device)
    for t in np.arange(0.0, 200.0, 0.25):
        foam = o.frame(float(t), ("foam",)).foam
        assert np.all(np.isfinite(foam)) and foam.min() >= 0.0 and foam.max() <= 1.0


def test_no_history_means_no_foam_where_the_surface_never_folds():
    calm = Ocean(SeaState(spectrum="jonswap", wind_speed=3.0, fetch=1e4), size=32, patch=100.0,
                 backend="reference")
    assert np.all(calm.frame(50.0, ("foam", "jacobian")).foam == 0.0)


def test_modes_have_the_kernel_codes():
    assert (SKIP, CONTINUE, RESTART) == (0, 1, 2)
