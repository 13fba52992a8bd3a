"""Real services for the server tests: `whitecap serve` in a subprocess on a free loopback port, ready
once /v1/health answers; the clients are whitecap_client, installed with whitecap."""

import os
from pathlib import Path

import pytest
from service_process import SEA, ServiceProcess


@pytest.fixture(scope="session")
def service_pool(tmp_path_factory: pytest.TempPathFactory):
    """Long-lived services shared by read-only tests, one per (device, FFT strategy, arguments): the
    child inherits WHITECAP_FFT, which the device fixture sets."""
    started: dict[tuple, ServiceProcess] = {}

    def get(device: str, *args: str) -> ServiceProcess:
        key = (device, os.environ.get("WHITECAP_FFT"), args)
        if key not in started:
            started[key] = ServiceProcess.start(tmp_path_factory.mktemp("service"), device, *args)
        return started[key]

    yield get
    for process in started.values():
        process.stop()


@pytest.fixture
def start_service(tmp_path: Path):
    """Services of one test, stopped (and checked to stop cleanly) at its end."""
    started: list[ServiceProcess] = []

    def start(device: str, *args: str, sea: tuple[str, ...] = SEA) -> ServiceProcess:
        process = ServiceProcess.start(tmp_path / f"service{len(started)}", device, *args, sea=sea)
        started.append(process)
        return process

    yield start
    for process in started:
        process.stop()


@pytest.fixture
def shared_service(service_pool, device: str) -> ServiceProcess:
    """N = 32, two cascades: for tests that only read."""
    return service_pool(device, "--size", "32", "--cascades", "2", "--patch", "400")
