"""Every kernel test runs on every usable OpenCL device (restrict with WHITECAP_TEST_DEVICES=0:0,1:0)."""

import os

import pytest
from hypothesis import HealthCheck, settings

from whitecap.runtime import list_devices

settings.register_profile("ci", deadline=None, suppress_health_check=[HealthCheck.too_slow])
settings.load_profile("ci")


def opencl_devices() -> list:
    found = [d for d in list_devices() if d.fp64]
    wanted = os.environ.get("WHITECAP_TEST_DEVICES")
    if wanted:
        found = [d for d in found if d.index in wanted.split(",")]
    return found


DEVICES = opencl_devices()


@pytest.fixture(params=[d.index for d in DEVICES] or [None], ids=[f"{d.index}-{d.kind}" for d in DEVICES] or ["no-device"])
def device(request: pytest.FixtureRequest) -> str:
    if request.param is None:
        pytest.fail("no OpenCL device with fp64 found: install pocl-binary-distribution")
    return request.param
