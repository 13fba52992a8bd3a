"""Numerical stability at the parameter extremes (CI-sized): every output finite, bounds hold."""

import itertools

import numpy as np
import pytest

from whitecap import Ocean, SeaState
from whitecap.settings import OUTPUTS, FoamSettings

WINDS = [0.0, 0.5, 60.0]
PATCHES = [1.0, 100e3]
DEPTHS = [0.1, None]
TIMES = [0.0, 1e9]


@pytest.mark.parametrize("wind, patch, depth", list(itertools.product(WINDS, PATCHES, DEPTHS)))
def test_extreme_seas_give_finite_fields(device, wind, patch, depth):
    spectrum = "tma" if depth else "jonswap"
    sea = SeaState(spectrum=spectrum, wind_speed=wind, fetch=1e5, depth=depth)
    o = Ocean(sea, size=16, patch=patch, chop=3.0, backend="opencl", device=device)
    bound = o.report().height_bound
    for t in TIMES:
        f = o.frame(t, OUTPUTS)
        for name in OUTPUTS:
            assert np.all(np.isfinite(f.cascade(0)[name])), name
        assert np.abs(f.height).max() <= bound * (1 + 1e-6) + 1e-30
        assert f.foam.min() >= 0.0 and f.foam.max() <= 1.0


@pytest.mark.stress
@pytest.mark.parametrize("size", [16, 2048])
def test_grid_size_extremes_give_finite_fields(device, size):
    sea = SeaState(spectrum="jonswap", wind_speed=60.0, fetch=1e6)
    foam = FoamSettings(warmup=0.2)  # a short history: the grid's size is under test, not the history's length
    o = Ocean(sea, size=size, patch=5000.0, chop=3.0, cascades=2, foam=foam, backend="opencl", device=device)
    f = o.frame(1e9, OUTPUTS)
    for c in range(2):
        for name in OUTPUTS:
            assert np.all(np.isfinite(f.cascade(c)[name])), (c, name)
