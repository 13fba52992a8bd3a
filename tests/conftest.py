"""Every test that takes `device` runs on every usable OpenCL device (restrict with
WHITECAP_TEST_DEVICES=0:0,1:0). The kernel tests (STRATEGY_TESTS) run there with each FFT strategy the device
can run: groups everywhere, lanes on CPUs (whitecap.strategies); the service, bake, bench and
renderer tests over them run once per device, on its default strategy.

Tiers (pyproject's addopts run the fast one alone): `-m stress` the slow tests, marked in their modules or
named in STRESS_TIER below; `-m browser` every test that uses the `browser` fixture (Playwright driving
headless Chromium); `-m ""` all of them."""

import os

import pytest
from hypothesis import HealthCheck, settings

from whitecap.runtime import device_line, list_devices, usable_devices
from whitecap.strategies import runnable_strategies

LARGEST_TESTED_SIZE = 2048

settings.register_profile("ci", deadline=None, suppress_health_check=[HealthCheck.too_slow])
settings.load_profile("ci")

STRESS_TIER = (  # node-id prefixes of slow tests in modules that are otherwise fast
    "tests/test_opencl.py::test_large_grids_match_the_reference",
    "tests/bench/test_bench_command.py::test_quick_run",
    "tests/render/test_render_regression.py::test_the_numpy_renderer_passes_the_image_metrics",  # every view
)


@pytest.hookimpl(tryfirst=True)  # before the -m selection, which reads these markers
def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    for item in items:
        if "browser" in getattr(item, "fixturenames", ()):
            item.add_marker(pytest.mark.browser)
        if item.nodeid.startswith(STRESS_TIER):
            item.add_marker(pytest.mark.stress)


def opencl_devices() -> list:
    found = usable_devices()
    wanted = os.environ.get("WHITECAP_TEST_DEVICES")
    if wanted:
        found = [d for d in found if d.index in wanted.split(",")]
    return found


DEVICES = opencl_devices()


def pytest_report_header() -> list[str]:
    """Which devices the kernel tests run on, and why any other is left out."""
    tested = {d.index for d in DEVICES}
    lines = [f"OpenCL, tested: {d.label}" for d in DEVICES]
    for d in list_devices():
        if d.index not in tested:
            line = device_line(d)
            lines.append(f"OpenCL, left out: {line if line != d.label else f'{line}: not in WHITECAP_TEST_DEVICES'}")
    return lines


DEVICE_STRATEGIES = [(d.index, s) for d in DEVICES for s in runnable_strategies(d, LARGEST_TESTED_SIZE)]


@pytest.fixture(params=[d.index for d in DEVICES] or [None], ids=[d.index for d in DEVICES] or ["no-device"])
def each_device(request: pytest.FixtureRequest) -> str:
    """A device index with its default FFT strategy, for a test in a kernel-test module (STRATEGY_TESTS)
    that checks what lies over the kernels, not each strategy (elsewhere `device` is just that)."""
    if request.param is None:
        pytest.fail("no OpenCL device with fp64 found: install pocl-binary-distribution")
    return request.param


STRATEGY_TESTS = (  # node-id prefixes of the tests that check the kernels strategy by strategy
    "tests/test_opencl.py",
    "tests/test_runtime.py",
    "tests/test_foam.py",
    "tests/test_stability.py",
    "tests/stress/test_stress_extremes.py",
    "tests/stress/test_stress_foam.py",
    "tests/test_cli.py::test_info_names_the_fft_strategy",
)


def pytest_generate_tests(metafunc: pytest.Metafunc) -> None:
    if "device" not in metafunc.fixturenames:
        return
    if metafunc.definition.nodeid.startswith(STRATEGY_TESTS):
        lanes = DEVICE_STRATEGIES
        ids = [f"{d}-{s}" for d, s in lanes]
    else:
        lanes = [(d.index, None) for d in DEVICES]
        ids = [d for d, _ in lanes]
    metafunc.parametrize("device", lanes or [None], ids=ids or ["no-device"], indirect=True)


@pytest.fixture
def device(request: pytest.FixtureRequest, monkeypatch: pytest.MonkeyPatch) -> str:
    """A device index, with WHITECAP_FFT set to the strategy under test (kernel tests) or left unset (the
    device's default strategy)."""
    if request.param is None:
        pytest.fail("no OpenCL device with fp64 found: install pocl-binary-distribution")
    index, strategy = request.param
    if strategy is None:
        monkeypatch.delenv("WHITECAP_FFT", raising=False)
    else:
        monkeypatch.setenv("WHITECAP_FFT", strategy)
    return index
