"""The bench's error measures, and the claim behind the resolution error: the 2N grid holds the N
grid's modes (same seed) plus finer ones, so the difference at the N points is the finer modes alone."""

import numpy as np
import pytest

from whitecap import Ocean, SeaState
from whitecap.bench.errors import resolution_errors, rms_angle_degrees, rms_relative, same_grid_errors
from whitecap.plan import wave_numbers
from whitecap.reference import height_spectrum, synthesise

SEA = SeaState(spectrum="jonswap", wind_speed=12.0, fetch=5e4)
FRAME = ("height", "normal", "jacobian")


def test_angle_is_measured_by_atan2():
    z = np.array([[0.0, 0.0, 1.0]])
    tilted = np.array([[np.sin(1e-4), 0.0, np.cos(1e-4)]], np.float32)
    assert rms_angle_degrees(z, z) == 0.0
    assert rms_angle_degrees(z, np.array([[1.0, 0.0, 0.0]])) == pytest.approx(90.0)
    assert rms_angle_degrees(z, tilted) == pytest.approx(np.degrees(1e-4), rel=1e-3)  # acos would lose this


def test_height_error_is_relative_to_the_reference_sigma():
    reference = np.array([1.0, -1.0, 1.0, -1.0])
    assert rms_relative(reference, reference + 0.5) == pytest.approx(0.5)
    assert rms_relative(np.zeros(4), np.zeros(4)) == 0.0


def test_a_frame_has_no_error_against_itself():
    frame = Ocean(SEA, size=32, patch=300.0, backend="reference").frame(5.0, FRAME)
    assert same_grid_errors(frame, frame).values() == (0.0, 0.0, 0.0)


@pytest.mark.parametrize("size", [16, 64])
def test_resolution_error_is_the_finer_modes_alone(size):
    t = 40.0
    coarse = Ocean(SEA, size=size, patch=400.0, backend="reference")
    fine = Ocean(SEA, size=2 * size, patch=400.0, backend="reference")
    truth = fine.frame(t, FRAME)
    m, n, _, _ = wave_numbers(2 * size, 400.0)
    outside = (np.abs(m) >= size // 2) | (np.abs(n) >= size // 2)  # includes the N grid's zeroed Nyquist
    finer = synthesise(np.where(outside, height_spectrum(fine.plan.cascades[0], t), 0.0)).real[::2, ::2]
    frame = coarse.frame(t, FRAME)
    np.testing.assert_allclose(truth.height[::2, ::2] - frame.height, finer, atol=1e-12 * truth.height.std())
    expected = np.sqrt(np.mean(finer**2)) / truth.height[::2, ::2].std()
    assert resolution_errors(truth, frame).height == pytest.approx(expected, rel=1e-9)


def test_several_cascades_have_no_resolution_reference():
    coarse = Ocean(SEA, size=32, patch=400.0, cascades=3, backend="reference").frame(3.0, FRAME)
    truth = Ocean(SEA, size=64, patch=400.0, cascades=3, backend="reference").frame(3.0, FRAME)
    with pytest.raises(ValueError, match="one cascade"):
        resolution_errors(truth, coarse)
