"""The sky and the air: Preetham's clear sky is blue overhead and warm by a low sun, the air veils the far
sea towards the horizon sky (blue light first), and the curved sea's horizon dips with altitude."""

import math

import numpy as np
import pytest

from whitecap.render.atmosphere import EARTH_RADIUS, aerial_perspective, haze_extinction, horizon_dip_sine, sea_distance
from whitecap.render.sky import Sun, sky_radiance

ZENITH = np.array([0.0, 0.0, 1.0])


def toward(elevation: float, azimuth: float = 0.0) -> np.ndarray:
    return Sun(elevation, azimuth).direction


def test_the_sky_is_blue_overhead_by_day_and_warm_by_a_low_sun():
    noon = sky_radiance(ZENITH, toward(60.0))
    assert noon[2] > 1.5 * noon[0] and noon[2] > noon[1] > noon[0], f"the zenith at noon is blue, got {noon}"
    afternoon = sky_radiance(toward(45.0, 180.0), toward(30.0))
    assert afternoon[2] > 1.5 * afternoon[0], f"the sky away from the sun is blue, got {afternoon}"
    sunset = sky_radiance(toward(4.0), toward(2.0))
    assert sunset[0] > 1.5 * sunset[2], f"the sky by a setting sun is warm, got {sunset}"
    assert sky_radiance(ZENITH, toward(2.0)).sum() < 0.5 * noon.sum(), "dusk is darker than noon"
    assert sky_radiance(ZENITH, toward(-8.0)).sum() == 0.0, "night falls past twilight"


def test_the_air_veils_the_far_sea_towards_the_horizon_sky_blue_first():
    sun, ray = toward(30.0), toward(-1.0, 90.0)
    sea = np.array([0.05, 0.1, 0.15])
    near, far = (aerial_perspective(sea, ray, np.array(d), sun, 3.0) for d in (0.0, 1e7))
    np.testing.assert_allclose(near, sea)
    np.testing.assert_allclose(far, sky_radiance(toward(0.0, 90.0), sun), rtol=1e-9)
    beta = haze_extinction(3.0)
    assert beta[2] > 2.0 * beta[0], "blue light is scattered out first"
    assert np.all(haze_extinction(5000.0) < beta), "air thins with height"


def test_the_horizon_dips_below_eye_level_with_altitude():
    assert math.degrees(math.asin(horizon_dip_sine(5000.0))) == pytest.approx(2.27, abs=0.01)
    assert math.degrees(math.asin(horizon_dip_sine(3.0))) == pytest.approx(0.0556, abs=0.001)
    assert horizon_dip_sine(0.0) == 0.0
    h = 50.0
    np.testing.assert_allclose(sea_distance(np.array([1.0]), h), [h], rtol=1e-9)
    grazing = sea_distance(np.array([horizon_dip_sine(h)]), h)
    np.testing.assert_allclose(grazing, [math.sqrt(h * (2.0 * EARTH_RADIUS + h))], rtol=1e-9)

