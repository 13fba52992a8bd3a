import math

import numpy as np
import pydantic
import pytest

from whitecap.sea import SeaState
from whitecap.sea.constants import GRAVITY
from whitecap.sea.dispersion import omega
from whitecap.sea.scales import DOUGLAS_HS

SPREADINGS = ["cos2", "cos2-symmetric", "donelan-banner", "hasselmann", "mitsuyasu"]


def cartesian(n: int = 128, patch: float = 400.0) -> tuple[np.ndarray, np.ndarray]:
    """Wave vectors (2π/patch)·(m, n), |m|, |n| < n/2: symmetric, with the origin."""
    k = np.arange(1 - n // 2, n // 2) * (2.0 * np.pi / patch)
    return np.meshgrid(k, k, indexing="ij")


def energy_by_direction(sea: SeaState) -> dict[str, float]:
    """Spectral energy in the ±x and ±y quarter-planes (|angle| < 45° about each axis)."""
    kx, ky = cartesian()
    psi = sea.directional_spectrum(kx, ky)
    return {
        "+x": float(psi[(kx > np.abs(ky))].sum()), "-x": float(psi[(-kx > np.abs(ky))].sum()),
        "+y": float(psi[(ky > np.abs(kx))].sum()), "-y": float(psi[(-ky > np.abs(kx))].sum()),
    }


def test_beaufort_mapping():
    assert SeaState(beaufort=12, fetch=1e5).wind_speed_u10 == pytest.approx(0.836 * 12**1.5, rel=1e-15)
    assert SeaState(beaufort=4, fetch=1e5).wind_speed_u10 == pytest.approx(6.6880, rel=1e-4)
    assert SeaState(wind_speed=7.5, fetch=1e5).wind_speed_u10 == 7.5
    assert SeaState(hs=1.0, tp=6.0).wind_speed_u10 is None
    same = SeaState(beaufort=6, fetch=3e4), SeaState(wind_speed=0.836 * 6**1.5, fetch=3e4)
    assert same[0].m0 == pytest.approx(same[1].m0, rel=1e-14)


def test_douglas_sets_a_target_height():
    assert DOUGLAS_HS == (0.0, 0.05, 0.3, 0.875, 1.875, 3.25, 5.0, 7.5, 11.5, 16.0)
    for degree in range(1, 10):
        sea = SeaState(douglas=degree, tp=9.0)
        assert sea.hs == DOUGLAS_HS[degree]
        assert sea.target_variance == pytest.approx((DOUGLAS_HS[degree] / 4.0) ** 2, rel=1e-15)
    windy = SeaState(douglas=5, wind_speed=12.0, fetch=2e5)  # wind sets the shape, Douglas the height
    assert windy.hs == 3.25 and windy.tp == pytest.approx(SeaState(wind_speed=12.0, fetch=2e5).tp)


def test_target_hs_is_met_exactly_and_wind_inputs_have_no_target():
    for spectrum in ("pierson-moskowitz", "jonswap"):
        sea = SeaState(spectrum=spectrum, hs=2.7, tp=8.5)
        assert sea.hs == 2.7 and sea.tp == pytest.approx(8.5, rel=1e-15) and sea.target_variance == (2.7 / 4) ** 2
    assert SeaState(spectrum="tma", hs=2.0, tp=10.0, depth=3.0).hs == 2.0
    assert SeaState(spectrum="phillips", wind_speed=10.0, hs=1.0).hs == 1.0
    wind = SeaState(wind_speed=10.0, fetch=1e5)
    assert wind.target_variance is None and wind.hs > 0.0


def test_wind_derived_peak_period():
    sea = SeaState(wind_speed=10.0, fetch=1e5)
    assert sea.peak_omega == pytest.approx(22.0 * (GRAVITY**2 / (10.0 * 1e5)) ** (1 / 3), rel=1e-14)
    assert sea.tp == pytest.approx(2.0 * math.pi / sea.peak_omega, rel=1e-15)
    w = np.linspace(0.5, 1.5, 20001) * sea.peak_omega
    assert w[np.argmax(sea.omega_spectrum(w))] == pytest.approx(sea.peak_omega, rel=1e-4)


@pytest.mark.parametrize("calm", [
    dict(wind_speed=0.0), dict(beaufort=0), dict(douglas=0), dict(spectrum="phillips", wind_speed=0.0),
    dict(spectrum="pierson-moskowitz", wind_speed=0.0, spreading="mitsuyasu"),
    dict(spectrum="phillips", wind_speed=10.0, phillips_amplitude=0.0),
    dict(spectrum="table", table=[(0.5, 0.0), (1.0, 0.0)]),
])
def test_calm_sea_is_flat_without_warnings(calm):
    sea = SeaState(**calm)
    kx, ky = cartesian()
    assert np.all(sea.directional_spectrum(kx, ky) == 0.0)
    assert np.all(sea.omega_spectrum(np.linspace(0.0, 50.0, 101)) == 0.0)
    assert (sea.hs, sea.m0, sea.tp, sea.peak_omega) == (0.0, 0.0, 0.0, 0.0)


@pytest.mark.parametrize("spreading", SPREADINGS)
def test_waves_travel_downwind(spreading):
    energy = energy_by_direction(SeaState(wind_speed=10.0, fetch=1e5, spreading=spreading))
    if spreading == "cos2-symmetric":
        assert energy["+x"] == pytest.approx(energy["-x"], rel=1e-12)
    else:
        assert energy["+x"] > 3.0 * energy["-x"]
    assert energy["+x"] > 3.0 * max(energy["+y"], energy["-y"])


def test_default_spreading_is_downwind():
    sea = SeaState(wind_speed=10.0, fetch=1e5)
    kx, ky = cartesian()
    psi = sea.directional_spectrum(kx, ky)
    assert sea.spreading == "donelan-banner"
    assert psi[kx > 0].sum() > 5.0 * psi[kx < 0].sum()


def test_cos2_has_no_upwind_energy():
    kx, ky = cartesian()
    for direction in (0.0, 90.0, 215.0):
        sea = SeaState(spectrum="phillips", wind_speed=12.0, spreading="cos2", wind_direction=direction)
        wx, wy = sea.wind_unit
        psi = sea.directional_spectrum(kx, ky)
        assert np.all(psi[kx * wx + ky * wy < -1e-12] == 0.0) and psi.sum() > 0.0


def test_wind_direction_90_sends_waves_along_plus_y():
    energy = energy_by_direction(SeaState(wind_speed=10.0, fetch=1e5, wind_direction=90.0))
    assert energy["+y"] == max(energy.values()) and energy["+y"] > 3.0 * energy["-y"]
    assert SeaState(wind_speed=10.0, fetch=1e5, wind_direction=90.0).wind_unit == pytest.approx((0.0, 1.0), abs=1e-15)
    kx, ky = cartesian()
    a = SeaState(wind_speed=10.0, fetch=1e5, wind_direction=-270.0).directional_spectrum(kx, ky)
    b = SeaState(wind_speed=10.0, fetch=1e5, wind_direction=90.0 + 3600.0).directional_spectrum(kx, ky)
    np.testing.assert_allclose(a, b, rtol=1e-9, atol=0.0)  # any finite angle, wrapped


def test_directional_spectrum_is_zero_at_the_origin_and_rotates_with_the_wind():
    sea = SeaState(wind_speed=10.0, fetch=1e5, wind_direction=30.0, spreading="mitsuyasu", swell=0.3)
    assert sea.directional_spectrum(0.0, 0.0) == 0.0
    k, t = 0.08, np.radians(30.0 + 20.0)
    mirrored = np.radians(30.0 - 20.0)
    assert sea.directional_spectrum(k * np.cos(t), k * np.sin(t)) == pytest.approx(
        sea.directional_spectrum(k * np.cos(mirrored), k * np.sin(mirrored)), rel=1e-12)


def test_dispersion_uses_depth_and_capillarity():
    k = np.geomspace(1e-3, 1e3, 50)
    sea = SeaState(wind_speed=10.0, fetch=1e5, depth=2.0, capillary=True, loop_period=100.0)
    np.testing.assert_array_equal(sea.dispersion(k), omega(k, 2.0, True))  # not quantised: the grid does that


def test_depth_changes_the_wavenumber_spectrum_but_not_the_energy(polar):
    deep = SeaState(wind_speed=10.0, fetch=1e5)
    shallow = SeaState(wind_speed=10.0, fetch=1e5, depth=3.0)
    assert shallow.m0 == deep.m0
    assert polar(shallow) == pytest.approx(deep.m0, rel=1e-3)
    k = np.array([0.1])
    assert shallow.directional_spectrum(k, 0 * k)[0] != pytest.approx(deep.directional_spectrum(k, 0 * k)[0], rel=0.05)


def test_inputs_are_read_back_under_their_public_names():
    sea = SeaState(spectrum="tma", hs=2.0, tp=9.0, depth=6.0, swell=0.2, table=None)
    dumped = sea.model_dump()
    assert dumped["hs"] == 2.0 and dumped["tp"] == 9.0 and "hs_input" not in dumped
    assert SeaState(**dumped) == sea
    assert SeaState.model_validate_json(sea.model_dump_json()) == sea
    with pytest.raises(pydantic.ValidationError, match="frozen"):
        sea.depth = 3.0  # type: ignore[misc]


@pytest.mark.parametrize("values,fields", [
    (dict(spectrum="jonswap", wind_speed=10.0), ["fetch"]),
    (dict(spectrum="tma", wind_speed=10.0, fetch=1e4), ["depth"]),
    (dict(spectrum="pierson-moskowitz"), ["wind_speed", "beaufort", "hs", "tp"]),
    (dict(spectrum="phillips"), ["wind_speed", "beaufort"]),
    (dict(wind_speed=5.0, beaufort=3, fetch=1e4), ["wind_speed", "beaufort"]),
    (dict(hs=1.0, douglas=3, tp=7.0), ["hs", "douglas"]),
    (dict(spectrum="jonswap", tp=7.0), ["tp", "hs", "douglas"]),
    (dict(spectrum="jonswap", hs=2.0), ["wind_speed", "tp"]),
    (dict(spectrum="table"), ["table"]),
    (dict(spectrum="jonswap", hs=1.0, tp=6.0, table=[(0.5, 1.0), (1.0, 0.0)]), ["table"]),
    (dict(spectrum="pierson-moskowitz", wind_speed=9.0, fetch=1e4), ["fetch"]),
    (dict(spectrum="phillips", wind_speed=9.0, hs=1.0, tp=6.0), ["tp"]),
    (dict(spectrum="jonswap", wind_speed=0.0, hs=2.0), ["wind_speed", "tp"]),
    (dict(spectrum="table", table=[(1.0, 1.0), (0.5, 1.0)]), ["table"]),
    (dict(spectrum="table", table=[(1.0, 1.0)]), ["table"]),
    (dict(spectrum="table", table=[(0.0, 1.0), (1.0, 1.0)]), ["table"]),
    (dict(spectrum="table", table=[(0.5, 0.0), (1.0, 0.0)], hs=1.0), ["table"]),
    (dict(spectrum="phillips", wind_speed=2.0, small_wave_cutoff=900.0, hs=1.0), ["small_wave_cutoff"]),
    (dict(wind_speed=10.0, fetch=1e4, colour="blue"), ["colour"]),
])
def test_inconsistent_inputs_name_their_fields(values, fields):
    with pytest.raises(pydantic.ValidationError) as caught:
        SeaState(**values)
    for field in fields:
        assert field in str(caught.value)


@pytest.mark.parametrize("values", [
    dict(spectrum="jonswap", hs=2.0, tp=8.0),
    dict(spectrum="pierson-moskowitz", hs=2.0, tp=8.0, spreading="mitsuyasu"),  # fully developed wave age
    dict(spectrum="tma", hs=2.0, tp=8.0, depth=5.0, spreading="hasselmann"),
    dict(spectrum="table", table=[(0.5, 1.0), (1.0, 0.0)], spreading="mitsuyasu"),
])
def test_no_wind_is_needed_with_hs_and_tp_or_a_table(values):
    sea = SeaState(**values)
    kx, ky = cartesian()
    psi = sea.directional_spectrum(kx, ky)
    assert np.isfinite(psi).all() and psi.sum() > 0.0


def test_a_table_sea_is_bounded_like_a_given_hs():
    from pydantic import ValidationError

    with pytest.raises(ValidationError, match=r"table: its Hs .* at most 30 m"):
        SeaState(spectrum="table", table=[(0.1, 1e6), (1.0, 1e6)])
    assert SeaState(spectrum="table", table=[(0.1, 1e6), (1.0, 1e6)], hs=3.0).hs == pytest.approx(3.0)
    assert SeaState(spectrum="table", table=[(0.5, 1.0), (1.0, 0.5)]).hs < 30.0
