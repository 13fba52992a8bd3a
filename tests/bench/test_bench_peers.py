"""The peers compute whitecap's frame the plain way: the float64 one is the reference's
finite-difference frame, the complex64 ones agree to float32 accuracy."""

import numpy as np
import pytest

from whitecap import Ocean, SeaState
from whitecap.bench.errors import same_grid_errors
from whitecap.bench.peers import PLAIN_OUTPUTS, FFTWTransform, NumpyTransform, Peer, available_peers
from whitecap.runtime import usable_devices

SEA = SeaState(spectrum="jonswap", wind_speed=14.0, fetch=8e4)
T = 25.0


@pytest.fixture(scope="module")
def reference():
    return Ocean(SEA, size=64, patch=500.0, chop=1.5, normals="finite-difference", backend="reference")


def errors_of(peer: Peer, reference: Ocean):
    frame = peer.build(reference.plan.cascades[0], reference.settings.chop)(T)
    assert frame.demand == {0: PLAIN_OUTPUTS}
    return same_grid_errors(reference.frame(T, tuple(PLAIN_OUTPUTS)), frame)


def test_numpy_float64_peer_is_the_reference_frame(reference):
    errors = errors_of(Peer("numpy float64", "cpu", np.complex128, NumpyTransform), reference)
    assert max(errors.values()) < 1e-12


def test_numpy_complex64_peer_agrees_to_float32(reference):
    errors = errors_of(Peer("numpy complex64", "cpu", np.complex64, NumpyTransform), reference)
    assert errors.height < 1e-4 and errors.normal_deg < 1e-3 and errors.jacobian < 1e-4
    assert errors.height > 1e-9  # it really ran in float32


def test_pyfftw_peer_agrees_when_installed(reference):
    pytest.importorskip("pyfftw")
    errors = errors_of(Peer("pyfftw", "cpu", np.complex64, FFTWTransform), reference)
    assert errors.height < 1e-4 and errors.jacobian < 1e-4


def test_every_available_peer_computes_the_frame(reference):
    peers, missing = available_peers(usable_devices())
    names = {p.name for p in peers}
    assert {"numpy float64", "numpy complex64"} <= names
    for line in missing:  # each absent peer says what it is and how to get it
        assert line.split(":")[0] in ("pyfftw", "pyvkfft")
    for peer in peers:
        try:
            plain = peer.build(reference.plan.cascades[0], reference.settings.chop)
        except Exception:  # pyvkfft may install without a working OpenCL build: the bench reports it
            continue
        errors = same_grid_errors(reference.frame(T, tuple(PLAIN_OUTPUTS)), plain(T))
        assert errors.height < 1e-4, peer.name
