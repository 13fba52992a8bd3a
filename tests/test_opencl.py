"""Each kernel stage against the float64 reference, on every OpenCL device, with tolerances per dtype."""

import os

import numpy as np
import pytest

from helpers import rms_angle_degrees, rms_relative
from whitecap import opencl, strategies
from whitecap.errors import WhitecapError
from whitecap.ocean import Ocean
from whitecap.runtime import choose_device
from whitecap.strategies import LANES, STRATEGIES, choose_strategy, packed_h0, runnable_strategies
from whitecap.sea import SeaState
from whitecap.settings import OUTPUTS, FoamSettings

HEIGHT_RMS = 1e-6  # of sigma_h; measured 1.6e-7 at N=256 on PoCL
NORMAL_RMS_DEG = 0.01  # measured 5e-6 degrees
JACOBIAN_ABS = 1e-5  # measured 5e-7
SEAS = {
    "jonswap": SeaState(spectrum="jonswap", wind_speed=15.0, fetch=100e3),
    "phillips": SeaState(spectrum="phillips", wind_speed=20.0, wind_direction=30.0),
    "tma": SeaState(spectrum="tma", wind_speed=18.0, fetch=60e3, depth=8.0),
}


def pair(device, sea, **kw):
    settings = {"size": 64, "patch": 500.0, "seed": 11, "chop": 1.2, **kw}
    return Ocean(sea, backend="reference", **settings), Ocean(sea, backend="opencl", device=device, **settings)


def assert_close(a, b):
    sigma = a.height.std() if "height" in a.outputs else 1.0
    if "height" in a.outputs:
        assert b.height.dtype == np.float32
        assert rms_relative(a.height, b.height, sigma) <= HEIGHT_RMS
    if "displacement" in a.outputs:
        assert rms_relative(a.displacement, b.displacement, a.displacement[..., 2].std()) <= HEIGHT_RMS
    if "normal" in a.outputs:
        assert rms_angle_degrees(a.normal, b.normal) <= NORMAL_RMS_DEG
    if "jacobian" in a.outputs:
        assert np.abs(a.jacobian - b.jacobian).max() <= JACOBIAN_ABS
    if "foam" in a.outputs:
        assert np.abs(a.foam - b.foam).max() <= JACOBIAN_ABS


@pytest.mark.parametrize("size", [16, 64, 256])
@pytest.mark.parametrize("normals", ["spectral", "finite-difference"])
@pytest.mark.parametrize("sea", sorted(SEAS))
def test_every_output_matches_the_reference(device, size, normals, sea):
    # a short foam history: its length is test_foam_history_matches_the_reference_over_many_steps's subject
    ref, cl = pair(device, SEAS[sea], size=size, normals=normals, foam=FoamSettings(warmup=0.2))
    for t in (0.0, 9.5):
        assert_close(ref.frame(t, OUTPUTS), cl.frame(t, OUTPUTS))


@pytest.mark.parametrize("t", [10.0, 1e7, 1e9])
def test_the_error_does_not_grow_with_time(device, t):
    ref, cl = pair(device, SEAS["jonswap"], size=128)
    a, b = ref.frame(t, ("height",)), cl.frame(t, ("height",))
    assert rms_relative(a.height, b.height, a.height.std()) <= HEIGHT_RMS


@pytest.mark.parametrize("outputs", [("height",), ("displacement",), ("normal",), ("jacobian",), ("foam",),
                                     ("height", "foam"), ("normal", "jacobian")])
def test_each_output_alone_matches_the_reference(device, outputs):
    ref, cl = pair(device, SEAS["phillips"])
    a, b = ref.frame(4.0, outputs), cl.frame(4.0, outputs)
    assert set(b.cascade(0)) == set(outputs)
    assert_close(a, b)


def test_large_grids_match_the_reference(device):
    # a short foam history: the grid's size is under test here; the history's length is the foam tests' subject
    ref, cl = pair(device, SEAS["jonswap"], size=1024, patch=2000.0, foam=FoamSettings(warmup=0.2))
    assert_close(ref.frame(3.0, OUTPUTS), cl.frame(3.0, OUTPUTS))


def test_cascades_match_the_reference(device):
    ref, cl = pair(device, SEAS["jonswap"], cascades=3, size=32)
    a, b = ref.frame(2.0, OUTPUTS), cl.frame(2.0, OUTPUTS)
    for c in range(3):
        fa, fb = a.cascade(c), b.cascade(c)
        sigma = fa["height"].std()
        assert rms_relative(fa["height"], fb["height"], sigma) <= HEIGHT_RMS
        assert rms_angle_degrees(fa["normal"], fb["normal"]) <= NORMAL_RMS_DEG
        assert np.abs(fa["jacobian"] - fb["jacobian"]).max() <= JACOBIAN_ABS


def test_foam_history_matches_the_reference_over_many_steps(device):
    ref, cl = pair(device, SeaState(spectrum="jonswap", wind_speed=30.0, fetch=300e3), chop=2.0)
    for t in np.arange(0.0, 12.0, 0.4):
        a, b = ref.frame(t, ("foam",)), cl.frame(t, ("foam",))
        assert np.abs(a.foam - b.foam).max() <= JACOBIAN_ABS
    assert a.foam.max() > 0.05  # the test sea really foams


@pytest.mark.parametrize("normals", ["spectral", "finite-difference"])
def test_an_output_is_the_same_bits_whatever_else_is_requested(device, normals):
    _, cl = pair(device, SEAS["jonswap"], normals=normals)
    everything = cl.frame(6.0, OUTPUTS)
    for name in ("height", "displacement", "normal", "jacobian"):
        assert np.array_equal(cl.frame(6.0, (name,)).cascade(0)[name], everything.cascade(0)[name]), name


def test_a_height_only_frame_launches_fewer_kernels_and_transforms(device):
    _, cl = pair(device, SEAS["jonswap"])
    before = cl.backend.launches
    cl.frame(1.0, ("height",))
    fused = cl.backend.strategy.name == "lanes"  # the last FFT pass writes the height itself
    assert cl.backend.launches - before == (2 if fused else 3)
    before = cl.backend.launches
    cl.frame(1.0, ("height", "normal"))
    assert cl.backend.launches - before == 3
    assert cl.backend._packing(("h",)).packing.planes == 1


def test_the_strategy_follows_the_device_and_the_environment(device, monkeypatch):
    info, _ = choose_device(device)
    chosen = os.environ["WHITECAP_FFT"]
    assert choose_strategy(info, 256).name == chosen
    monkeypatch.delenv("WHITECAP_FFT")
    assert choose_strategy(info, 256).name == ("lanes" if info.kind == "cpu" else "groups")
    assert choose_strategy(info, 256, "groups").name == "groups"
    assert runnable_strategies(info, 256)[0] == choose_strategy(info, 256).name
    monkeypatch.setenv("WHITECAP_FFT", "radix-3")
    with pytest.raises(WhitecapError, match="WHITECAP_FFT: must be one of groups, lanes"):
        choose_strategy(info, 256)


def test_a_strategy_whose_kernels_outgrow_local_memory_is_not_chosen(device, monkeypatch):
    info, _ = choose_device(device)
    lanes = STRATEGIES["lanes"](info, 256)
    per_line = max(lanes.local_memory().values()) // 256  # as the built kernels report it
    too_big = 1 << (info.device.local_mem_size // per_line).bit_length()
    assert max(STRATEGIES["lanes"](info, too_big).local_memory().values()) > info.device.local_mem_size
    monkeypatch.delenv("WHITECAP_FFT")
    assert choose_strategy(info, too_big).name == "groups"
    with pytest.raises(WhitecapError, match="needs .* bytes of local memory"):
        choose_strategy(info, too_big, "lanes")


@pytest.mark.parametrize("outputs", [OUTPUTS, ("height",), ("normal", "foam")])
def test_cascades_in_batches_are_the_same_bits_as_in_one_launch(device, monkeypatch, outputs):
    _, whole = pair(device, SEAS["jonswap"], cascades=3, size=32)
    monkeypatch.setattr(opencl, "BATCH_BYTES", 1)  # one cascade per launch
    _, batched = pair(device, SEAS["jonswap"], cascades=3, size=32)
    assert (whole.backend.batch, batched.backend.batch) == (3, 1)
    for cascades in ((0, 1, 2), (1, 2), (0, 2)):
        a, b = whole.frame(2.0, outputs, cascades), batched.frame(2.0, outputs, cascades)
        for c in cascades:
            for name in outputs:
                assert np.array_equal(a.cascade(c)[name], b.cascade(c)[name]), (c, name)


@pytest.mark.parametrize("outputs", [("height",), ("normal", "jacobian")])
def test_a_frame_transforms_only_its_chosen_cascades(device, monkeypatch, outputs):
    _, ocean = pair(device, SEAS["jonswap"], cascades=3, size=32)
    whole = ocean.frame(2.0, outputs)
    transformed: set[int] = set()
    transform = opencl.OpenCLBackend._transform

    def recording(self, t, first, count, *args, **kwargs):
        transformed.update(range(first, first + count))
        return transform(self, t, first, count, *args, **kwargs)

    monkeypatch.setattr(opencl.OpenCLBackend, "_transform", recording)
    apart = ocean.frame(2.0, outputs, (0, 2))
    assert transformed == {0, 2}
    for c in (0, 2):
        for name in outputs:
            assert np.array_equal(apart.cascade(c)[name], whole.cascade(c)[name]), (c, name)


def test_stores_that_bypass_the_caches_give_the_same_bits(each_device, monkeypatch):
    """The large grids' streamed stores (lanes strategy), tried at a small N."""
    sea, settings = SEAS["jonswap"], {"size": 64, "patch": 500.0, "cascades": 2}
    plain = Ocean(sea, device=each_device, **settings)
    monkeypatch.setattr(strategies, "STREAM_FROM", 64)
    streamed = Ocean(sea, device=each_device, **settings)
    if streamed.backend.strategy.name == "lanes":
        assert streamed.backend.strategy.defines()["WC_STREAM"] == 1
    for outputs in (OUTPUTS, ("height", "displacement", "normal", "jacobian")):
        for half in (False, True):
            a, b = plain.frame(3.0, outputs, half=half), streamed.frame(3.0, outputs, half=half)
            for c in (0, 1):
                for name in outputs:
                    assert np.array_equal(a.cascade(c)[name], b.cascade(c)[name]), (c, name, half)


def test_coarse_cascades_skip_the_lines_beyond_their_band(device):
    ref, cl = pair(device, SEAS["jonswap"], cascades=3, size=128)
    reach = opencl.cascade_grids(cl.plan)["reach"]
    assert max(reach[:2]) < 128 // 4  # most lines of the coarse cascades' transforms are zero
    for c in range(3):
        outputs = ("height", "displacement", "normal", "jacobian")
        assert_close(ref.frame(2.0, outputs, (c,)), cl.frame(2.0, outputs, (c,)))


def test_a_returned_frame_is_not_overwritten_by_the_next(device):
    _, cl = pair(device, SEAS["jonswap"])
    first = cl.frame(1.0, OUTPUTS)
    kept = {name: first.cascade(0)[name].copy() for name in first.outputs}
    cl.frame(9.0, OUTPUTS)
    for name, values in kept.items():
        assert np.array_equal(first.cascade(0)[name], values), name


def test_the_lanes_layout_of_h0_holds_each_component_in_runs_of_lanes_per_column_block():
    rng = np.random.default_rng(3)
    h0 = rng.standard_normal((16, 16)) + 1j * rng.standard_normal((16, 16))
    minus = rng.standard_normal((16, 16)) + 1j * rng.standard_normal((16, 16))
    flat = packed_h0(h0, minus, LANES).reshape(-1)
    y, x = 5, 11
    start = ((x // LANES * 16 + y) * 4) * LANES + x % LANES
    components = flat[start:start + 4 * LANES:LANES]
    assert np.array_equal(components, np.float32([h0[y, x].real, h0[y, x].imag, minus[y, x].real, minus[y, x].imag]))


@pytest.mark.parametrize("normals", ["spectral", "finite-difference"])
def test_half_outputs_are_the_float_outputs_rounded_to_nearest_even(device, normals):
    _, cl = pair(device, SEAS["jonswap"], normals=normals)
    full = cl.frame(4.0, OUTPUTS)
    halves = cl.frame(4.0, OUTPUTS, half=True)
    for name in OUTPUTS:
        got = halves.cascade(0)[name]
        assert got.dtype == np.float16, name
        assert np.array_equal(got, full.cascade(0)[name].astype(np.float16)), name
