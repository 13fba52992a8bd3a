"""Foam over 1e4 consecutive frames (N = 16, 60 fps: 2.8 minutes of sea; WHITECAP_STRESS_SCALE=10 runs
1e5, 28 minutes): always in [0, 1], and no drift:
at checkpoints the running ocean's foam is bit for bit a fresh ocean's (the history rule makes foam a
pure function of t). A second sea started mid-run leaves both states as fresh ones have them."""

import numpy as np
import pytest

from whitecap import Ocean, SeaState

from stress_scale import scaled

pytestmark = pytest.mark.stress

FRAMES = scaled(10_000)
FPS = 60.0
STORMY = SeaState(spectrum="jonswap", wind_speed=25.0, fetch=1e5)  # folds at N = 16 over 60 m: real foam
CALMER = SeaState(spectrum="jonswap", wind_speed=9.0, fetch=3e4, wind_direction=70.0)


def ocean(sea: SeaState, device: str) -> Ocean:
    return Ocean(sea, size=16, patch=60.0, chop=2.0, device=device)


def fresh_foam(sea: SeaState, device: str, t: float) -> np.ndarray:
    with ocean(sea, device) as o:
        return o.frame(t, "foam").foam


def test_foam_stays_in_the_unit_interval_without_drift(device):
    checkpoints = set(np.linspace(0, FRAMES - 1, 5).astype(int).tolist())
    lowest, highest = np.inf, -np.inf
    with ocean(STORMY, device) as running:
        for i in range(FRAMES):
            foam = running.frame(i / FPS, "foam").foam
            lowest, highest = min(lowest, float(foam.min())), max(highest, float(foam.max()))
            if i in checkpoints:
                np.testing.assert_array_equal(foam, fresh_foam(STORMY, device, i / FPS), err_msg=f"frame {i}")
    assert 0.0 <= lowest and highest <= 1.0
    assert highest > 0.05  # the sea did make foam, so the bound was tested


def test_a_sea_changed_mid_run_does_not_corrupt_either_state(device):
    frames, change = scaled(3000), scaled(1000)
    with ocean(STORMY, device) as first:
        second = None
        for i in range(frames):
            t = i / FPS
            a = first.frame(t, ("height", "foam"))
            if i == change:
                second = ocean(CALMER, device)
            if second is not None:
                b = second.frame(t, ("height", "foam"))
        assert second is not None
        with second:
            for sea, frame in ((STORMY, a), (CALMER, b)):
                with ocean(sea, device) as fresh:
                    expected = fresh.frame(frame.t, ("height", "foam"))
                np.testing.assert_array_equal(frame.foam, expected.foam)
                np.testing.assert_array_equal(frame.height, expected.height)
    assert not np.array_equal(a.height, b.height)  # two different seas really ran side by side
