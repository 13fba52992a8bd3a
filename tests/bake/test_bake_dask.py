"""Distributed bakes write what the serial bake writes, byte for byte, manifest included."""

import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest
from bake_helpers import assert_baked, bake_args, bake_beside, run_bake, tree


def test_two_local_workers_bake_the_same_bytes_as_one_process(tmp_path, device):
    args = bake_args(device, "--cascades", "2", "--start", "100", frames=13)
    serial = bake_beside(tmp_path / "serial", *args)
    dask = run_bake(tmp_path / "dask", *args, "--workers", "2")
    assert dask.returncode == 0, dask.stderr
    assert_baked(serial)
    assert tree(tmp_path / "dask") == tree(tmp_path / "serial")


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _wait_for_port(port: int, timeout: float) -> None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        with socket.socket() as s:
            if s.connect_ex(("127.0.0.1", port)) == 0:
                return
        time.sleep(0.1)
    raise TimeoutError(f"nothing listens on 127.0.0.1:{port}")


@pytest.fixture
def scheduler(tmp_path):
    """A Dask scheduler and one two-thread worker on the loopback address, as a cluster would run them."""
    dask = str(Path(sys.executable).with_name("dask"))
    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    logs = open(tmp_path / "dask.log", "w")
    processes = [subprocess.Popen([dask, "scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard"],
                                  stdout=logs, stderr=logs)]
    try:
        _wait_for_port(port, 60)
        processes.append(subprocess.Popen([dask, "worker", address, "--nthreads", "2", "--no-dashboard", "--no-nanny",
                                           "--host", "127.0.0.1"], stdout=logs, stderr=logs))
        yield address
    finally:
        for p in reversed(processes):  # the worker first, while its scheduler still answers its goodbye
            p.terminate()
            try:
                p.wait(timeout=5)
            except subprocess.TimeoutExpired:  # a worker can hang in its graceful close: the cluster is ours
                p.kill()
                p.wait()
        logs.close()


def test_an_existing_cluster_bakes_the_same_bytes(tmp_path, device, scheduler):
    args = bake_args(device, frames=9)
    serial = bake_beside(tmp_path / "serial", *args)
    remote = run_bake(tmp_path / "remote", *args, "--scheduler", scheduler)
    assert remote.returncode == 0, remote.stderr
    assert_baked(serial)
    assert tree(tmp_path / "remote") == tree(tmp_path / "serial")


def test_an_unreachable_scheduler_exits_2_with_one_line(tmp_path):
    address = f"tcp://127.0.0.1:{_free_port()}"
    out = run_bake(tmp_path, *bake_args(None, "--backend", "reference", frames=1), "--scheduler", address)
    assert out.returncode == 2 and out.stderr.count("\n") == 1 and f"Dask scheduler at {address}" in out.stderr
    assert "refused" in out.stderr
