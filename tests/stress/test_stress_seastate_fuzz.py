"""hypothesis on SeaState, in and beyond every field's range: each accepted sea gives finite fields on
the device at any patch and t; each rejected one says, in one line, which field is wrong."""

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st
from pydantic import ValidationError

from whitecap import Ocean, SeaState
from whitecap.config import describe_validation_error
from whitecap.settings import OUTPUTS

from stress_scale import scaled

pytestmark = pytest.mark.stress

FIELD_NAMES = set(SeaState.model_fields) | {"hs", "tp"}


RANGES = {  # the documented range of each numeric field
    "wind_speed": (0.0, 60.0), "fetch": (10.0, 1e7), "depth": (0.1, 1e5), "hs": (1e-6, 30.0), "tp": (0.1, 100.0),
    "gamma": (1.0, 7.0), "beaufort": (0.0, 12.0), "swell": (0.0, 1.0), "small_wave_cutoff": (0.0, 1e3),
    "loop_period": (1.0, 1e7),
}


def inside(name: str) -> st.SearchStrategy:
    lo, hi = RANGES[name]
    return st.floats(lo, hi)


def outside(name: str) -> st.SearchStrategy:
    lo, hi = RANGES[name]
    return st.one_of(st.floats(max_value=lo, exclude_max=True, allow_nan=False),
                     st.floats(min_value=hi, exclude_min=True, allow_nan=False),
                     st.sampled_from([math.nan, math.inf, -math.inf]))


def optional(**fields: st.SearchStrategy) -> dict:
    return {name: st.one_of(st.none(), strategy) for name, strategy in fields.items()}


common = {"wind_direction": st.floats(-1e4, 1e4), "gamma": inside("gamma"), "swell": inside("swell"),
          "spreading": st.sampled_from(["cos2", "cos2-symmetric", "donelan-banner", "hasselmann", "mitsuyasu"]),
          "capillary": st.booleans()}
by_wind = st.fixed_dictionaries(
    {"spectrum": st.sampled_from(["jonswap", "tma"]), "wind_speed": inside("wind_speed"), "fetch": inside("fetch"),
     "depth": inside("depth")},
    optional={**common, **optional(loop_period=inside("loop_period"))})
phillips = st.fixed_dictionaries(
    {"spectrum": st.just("phillips"), "wind_speed": inside("wind_speed")},
    optional={**common, "small_wave_cutoff": inside("small_wave_cutoff"), "depth": inside("depth")})
by_height = st.fixed_dictionaries(
    {"spectrum": st.sampled_from(["pierson-moskowitz", "jonswap"]), "hs": inside("hs"), "tp": inside("tp")},
    optional={**common, **optional(depth=inside("depth"), loop_period=inside("loop_period"))})
omegas = st.lists(st.floats(1e-3, 1e3), min_size=2, max_size=6, unique=True).map(sorted)
by_table = st.fixed_dictionaries(
    {"spectrum": st.just("table"),
     "table": omegas.flatmap(lambda w: st.lists(st.floats(0.0, 10.0), min_size=len(w), max_size=len(w))
                             .map(lambda s: [(a, b) for a, b in zip(w, s)])),
     "hs": inside("hs")})
valid = st.one_of(by_wind, phillips, by_height, by_table)


@st.composite
def broken(draw: st.DrawFn) -> dict:
    """A valid sea with one thing wrong: a field out of range, an unknown name, or a conflicting field."""
    values = dict(draw(valid))
    how = draw(st.sampled_from(["range", "name", "conflict"]))
    if how == "range":
        name = draw(st.sampled_from(sorted(RANGES)))
        values[name] = draw(outside(name))
    elif how == "name":
        values[draw(st.sampled_from(["spectrum", "spreading"]))] = "bogus"
    else:
        values.update(draw(st.sampled_from([{"beaufort": 5.0}, {"douglas": 4}, {"table": [(0.5, 1.0), (1.0, 0.0)]},
                                            {"tp": 8.0, "hs": None}])))
    return values


seas = st.one_of(valid, broken())


@settings(max_examples=scaled(60), deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture,
                                                                          HealthCheck.filter_too_much])
@given(values=seas, patch=st.floats(1.0, 1e5), t=st.floats(0.0, 1e9), chop=st.floats(0.0, 3.0))
def test_every_sea_is_finite_or_clearly_refused(device, values, patch, t, chop):
    try:
        sea = SeaState(**values)
    except ValidationError as error:
        line = describe_validation_error(error, "sea")
        assert "\n" not in line and any(name in line for name in FIELD_NAMES), line
        return
    try:
        ocean = Ocean(sea, size=16, patch=patch, chop=chop, device=device)
    except ValueError as error:  # a target Hs the grid cannot hold: refused by name, never a NaN
        assert str(error).startswith("hs:"), error
        return
    with ocean:
        frame = ocean.frame(t, OUTPUTS)
        for name in OUTPUTS:
            assert np.isfinite(frame.cascade(0)[name]).all(), (name, values)
