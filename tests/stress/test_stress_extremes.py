"""The parameter box at its corners (U 0-60 m/s, patch 1 m-100 km, depth 0.1 m-deep, gamma 1-7,
chop 0-3, t 0-1e9 s, N 16-4096): every output finite and inside the bounds the sea report gives.
tests/test_stability.py sweeps wind x patch x depth x t at chop 3; this adds gamma, chop 0, the
spectra by Hs/Tp and N = 4096."""

import itertools

import numpy as np
import pytest

from whitecap import FoamSettings, Ocean, SeaState
from whitecap.sea.constants import GRAVITY
from whitecap.settings import OUTPUTS

pytestmark = pytest.mark.stress

TIMES = (0.0, 1e9)
BOUND_SLACK = 1e-5  # float32 rounding of a sum of up to N^2 terms, relative


def assert_within_bounds(ocean: Ocean, t: float) -> None:
    frame = ocean.frame(t, OUTPUTS)
    report = ocean.report().as_dict()
    assert all(np.isfinite(v).all() for v in report.values() if v is not None), report
    chop = ocean.settings.chop
    for fields, plan in zip(frame.fields.values(), ocean.plan.cascades):
        for name, array in fields.items():
            assert np.isfinite(array).all(), name
        bound = plan.amplitude_sum * (1 + BOUND_SLACK) + 1e-30  # max |h~(k, t)| summed: holds at every t
        assert np.abs(fields["height"]).max() <= bound
        assert np.abs(fields["displacement"][..., :2]).max() <= chop * bound  # |k_x / k| <= 1
        np.testing.assert_allclose(np.linalg.norm(fields["normal"], axis=-1), 1.0, atol=1e-5)
        assert fields["foam"].min() >= 0.0 and fields["foam"].max() <= 1.0
    total = sum(np.abs(c["height"]).max() for c in frame.fields.values())
    assert total <= report["height_bound"] * (1 + BOUND_SLACK) + 1e-30


def jonswap(wind: float, gamma: float, depth: float | None) -> SeaState:
    return SeaState(spectrum="tma" if depth else "jonswap", wind_speed=wind, fetch=1e5, gamma=gamma, depth=depth)


CORNERS = list(itertools.product((0.0, 60.0), (1.0, 7.0), (0.1, None), (0.0, 3.0), (1.0, 1e5)))


@pytest.mark.parametrize("wind, gamma, depth, chop, patch", CORNERS)
def test_corners_of_the_parameter_box(device, wind, gamma, depth, chop, patch):
    ocean = Ocean(jonswap(wind, gamma, depth), size=32, patch=patch, chop=chop, cascades=2, device=device)
    for t in TIMES:
        assert_within_bounds(ocean, t)


@pytest.mark.parametrize("hs, tp", [(1e-6, 0.1), (30.0, 100.0), (14.0, 3.0)])
@pytest.mark.parametrize("spectrum", ["pierson-moskowitz", "jonswap"])
def test_seas_by_height_and_period(device, spectrum, hs, tp):
    sea = SeaState(spectrum=spectrum, hs=hs, tp=tp, gamma=7.0 if spectrum == "jonswap" else 3.3)
    patch = 8.0 * GRAVITY * tp**2 / (2 * np.pi)  # 8 deep-water peak wavelengths: 4 samples per peak wave
    for t in TIMES:
        assert_within_bounds(Ocean(sea, size=32, patch=patch, chop=3.0, device=device), t)


def test_the_largest_grid(each_device):  # ~40 s on two idle cores, mostly the plan; once per device
    # a short foam history keeps the first frame of 4096^2 to a few transforms
    foam = FoamSettings(warmup=0.2)
    ocean = Ocean(jonswap(60.0, 7.0, None), size=4096, patch=1e5, chop=3.0, foam=foam, device=each_device)
    assert_within_bounds(ocean, 1e9)
