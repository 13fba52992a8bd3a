"""Property tests: every accepted SeaState is finite everywhere; every rejected one says why."""

import itertools
import math

import numpy as np
import pydantic
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from whitecap.sea import SeaState
from whitecap.sea.constants import GRAVITY

SPECTRA = ["phillips", "pierson-moskowitz", "jonswap", "tma", "table"]
SPREADINGS = ["cos2", "cos2-symmetric", "donelan-banner", "hasselmann", "mitsuyasu"]
_K = np.concatenate([[0.0], np.geomspace(1e-4, 1e4, 41)])
_ANGLES = np.linspace(-np.pi, np.pi, 12, endpoint=False)
KX, KY = (np.outer(_K, f(_ANGLES)) for f in (np.cos, np.sin))
OMEGA = np.concatenate([[0.0], np.geomspace(1e-4, 1e4, 41)])
FAST = settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])

BAD = {
    "spectrum": ["bretschneider", 3],
    "wind_speed": [-1.0, 60.5, math.nan, math.inf, "fast"],
    "wind_direction": [math.nan, math.inf, -math.inf],
    "fetch": [0.0, 9.0, 2e7, math.nan, -5.0],
    "depth": [0.0, 0.05, 2e5, math.nan, -math.inf],
    "hs": [0.0, -1.0, 30.5, math.nan, math.inf],
    "tp": [0.0, 0.05, 150.0, math.nan],
    "gamma": [0.5, 7.5, math.nan],
    "beaufort": [-0.5, 12.5, math.nan],
    "douglas": [-1, 10, 3.5],
    "spreading": ["cos3", None],
    "swell": [-0.1, 1.5, math.nan],
    "phillips_amplitude": [-1e-3, 2.0, math.nan],
    "small_wave_cutoff": [-0.1, 2e3, math.inf],
    "capillary": ["sometimes"],
    "loop_period": [0.0, 0.5, 1e8, math.nan],
    "table": [[(math.nan, 1.0), (1.0, 1.0)], [(0.5, -1.0), (1.0, 1.0)], [(1.0, 1.0)], [(0.0, 1.0), (1.0, 1.0)], "x"],
}


def assert_finite(sea: SeaState) -> None:
    psi = sea.directional_spectrum(KX, KY)
    s = sea.omega_spectrum(OMEGA)
    assert np.isfinite(psi).all() and np.all(psi >= 0.0) and np.all(psi[0] == 0.0)
    assert np.isfinite(s).all() and np.all(s >= 0.0)
    assert all(math.isfinite(v) and v >= 0.0 for v in (sea.hs, sea.m0, sea.tp, sea.peak_omega))
    if sea.target_hs is not None:
        assert sea.hs == sea.target_hs


def maybe(strategy: st.SearchStrategy) -> st.SearchStrategy:
    return st.one_of(st.none(), strategy)


@st.composite
def valid_inputs(draw: st.DrawFn) -> dict:
    """Coherent settings across the whole accepted range, extremes included."""
    spectrum = draw(st.sampled_from(SPECTRA))
    values: dict = {"spectrum": spectrum, "spreading": draw(st.sampled_from(SPREADINGS)),
                    "swell": draw(st.floats(0.0, 1.0)), "capillary": draw(st.booleans()),
                    "wind_direction": draw(st.floats(-1e6, 1e6)),
                    "depth": draw(st.floats(0.1, 1e5) if spectrum == "tma" else maybe(st.floats(0.1, 1e5))),
                    "gamma": draw(st.floats(1.0, 7.0)), "loop_period": draw(maybe(st.floats(1.0, 1e7)))}
    wind = draw(st.sampled_from(["wind_speed", "beaufort"]))
    speed = draw(st.floats(0.0, 60.0) if wind == "wind_speed" else st.floats(0.0, 12.0))
    if spectrum == "table":
        omega = sorted(set(draw(st.lists(st.floats(1e-3, 1e3), min_size=2, max_size=6, unique=True))))
        scaled = draw(st.booleans())  # hs scales any table; without it, S <= 0.05 keeps Hs <= 30 m
        values["table"] = [(w, draw(st.floats(0.0, 1e6 if scaled else 0.05))) for w in omega]
        energy = any(s > 1e-200 for _, s in values["table"])
        values["hs"] = draw(st.floats(1e-6, 30.0)) if scaled and energy else None
    elif spectrum == "phillips" or draw(st.booleans()):
        values[wind] = draw(st.floats(0.01, 60.0) if wind == "wind_speed" else st.floats(0.5, 12.0))
        u10 = values[wind] if wind == "wind_speed" else 0.836 * values[wind] ** 1.5
        values["hs"] = draw(maybe(st.floats(1e-6, 30.0)))
        values["phillips_amplitude"] = draw(st.floats(0.0, 1.0))
        # l up to 10 L keeps e^{−2l/L} (the Phillips energy left) far above underflow
        values["small_wave_cutoff"] = min(draw(st.floats(0.0, 10.0)) * u10 * u10 / GRAVITY, 1e3)
        if spectrum in ("jonswap", "tma"):
            values["fetch"] = draw(st.floats(10.0, 1e7))
    else:
        values["hs"], values["tp"] = draw(st.floats(1e-6, 30.0)), draw(st.floats(0.1, 100.0))
        values[wind] = draw(maybe(st.just(speed)))
    return {key: value for key, value in values.items() if value is not None}


@FAST
@given(valid_inputs())
def test_every_accepted_sea_is_finite_everywhere(values):
    assert_finite(SeaState(**values))


@FAST
@given(st.dictionaries(st.sampled_from(sorted(BAD)), st.one_of(
    st.floats(allow_nan=True, allow_infinity=True), st.integers(-3, 12), st.sampled_from(SPECTRA + SPREADINGS),
    st.lists(st.tuples(st.floats(), st.floats()), max_size=3), st.none())))
def test_arbitrary_inputs_are_accepted_finite_or_rejected_by_validation(values):
    try:
        sea = SeaState(**values)
    except pydantic.ValidationError:
        return
    assert_finite(sea)


@FAST
@given(valid_inputs(), st.sampled_from(sorted(BAD)), st.data())
def test_a_bad_field_is_rejected_by_name(values, field, data):
    bad = data.draw(st.sampled_from(BAD[field]))
    with pytest.raises(pydantic.ValidationError) as caught:
        SeaState(**{**values, field: bad})
    assert field in str(caught.value)


@pytest.mark.stress
def test_extreme_settings_sweep():
    """U 0…60, depth 0.1…∞, γ 1…7, every spectrum × spreading, with and without swell."""
    for u, depth, gamma, spectrum, spreading, swell in itertools.product(
        (0.0, 1e-3, 0.3, 60.0), (0.1, None), (1.0, 7.0), SPECTRA, SPREADINGS, (0.0, 1.0)):
        wind = {"wind_speed": u} if spectrum != "table" else {"table": [(1e-3, 1e6), (1e3, 0.0)], "hs": 30.0}
        fetch = {"fetch": 10.0 if gamma == 7.0 else 1e7} if spectrum in ("jonswap", "tma") else {}
        sea = SeaState(spectrum=spectrum, depth=depth or (0.1 if spectrum == "tma" else None), gamma=gamma,
                       spreading=spreading, swell=swell, capillary=gamma == 7.0, **wind, **fetch)
        assert_finite(sea)
