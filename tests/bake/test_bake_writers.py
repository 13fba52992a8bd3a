"""The bake's writer pool follows the cores the process may use, so that every core can encode (the
codec bound the bench holds a bake to is usable cores / an encode's CPU), and its memory stays bounded."""

import os
import subprocess
import sys
import textwrap

import pytest

from whitecap.bake.worker import IN_FLIGHT_BYTES, writer_threads
from whitecap.cores import quota_cores, usable_cores

WRITERS_OF_A_BAKE = textwrap.dedent("""
    import dataclasses, os, sys, tempfile
    if sys.argv[1] == "one":
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})
    from whitecap.bake.options import BakeJob, BakeOptions
    from whitecap.bake.worker import FrameBaker
    from whitecap.config import load_config
    from whitecap.cores import usable_cores
    with tempfile.TemporaryDirectory() as folder:
        job = BakeJob.of(load_config(None), BakeOptions(frames=1, fps=30, precision="half"), folder, sys.argv[2])
        job = dataclasses.replace(job, processes_per_host=int(sys.argv[3]))
        baker = FrameBaker(job)
        print(usable_cores(), baker.writers)
        baker.close()
""")


def _writers_of_a_bake(cores: str, device: str, processes_per_host: int = 1) -> tuple[int, int]:
    done = subprocess.run([sys.executable, "-c", WRITERS_OF_A_BAKE, cores, device, str(processes_per_host)],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    used, writers = done.stdout.split()
    return int(used), int(writers)


@pytest.mark.skipif(not hasattr(os, "sched_setaffinity"), reason="needs CPU affinity")
def test_a_bake_pinned_to_one_core_runs_two_writers_and_one_on_every_core_gets_one_more(device):
    assert _writers_of_a_bake("one", device) == (1, 2)
    assert _writers_of_a_bake("all", device) == (usable_cores(), usable_cores() + 1)
    # two Dask workers on the host: each pool takes half of its cores
    assert _writers_of_a_bake("all", device, 2) == (usable_cores(), max(2, usable_cores() // 2 + 1))


def test_the_writer_pool_holds_frames_within_its_memory_and_never_fewer_than_two_writers():
    small = 512 * 512 * 8 * 2
    assert [writer_threads(small, cores) for cores in (1, 2, 16, 64)] == [2, 3, 17, 63]
    assert writer_threads(small, 16, IN_FLIGHT_BYTES // 8) == 7  # a host's memory shared by 8 processes
    huge = IN_FLIGHT_BYTES // 13
    assert writer_threads(huge, 64) == 3  # 3 writers: 4 frames in flight and 3 writers' planes, files, buffers
    assert writer_threads(huge + 1, 64) == 2
    assert writer_threads(IN_FLIGHT_BYTES, 64) == 2


@pytest.mark.skipif(not hasattr(os, "sched_setaffinity"), reason="needs CPU affinity")
def test_usable_cores_are_the_affinity_not_the_machines_count():
    before = os.sched_getaffinity(0)
    try:
        os.sched_setaffinity(0, {min(before)})
        assert usable_cores() == 1
    finally:
        os.sched_setaffinity(0, before)
    assert usable_cores() == len(before)


def _cgroup(tmp_path, membership: str, files: dict[str, str]):
    (tmp_path / "cgroup").write_text(membership)
    for name, text in files.items():
        (tmp_path / "fs" / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / "fs" / name).write_text(text)
    return quota_cores(tmp_path / "cgroup", tmp_path / "fs")


@pytest.mark.parametrize("membership, files, cores", [
    ("0::/job/bake\n", {"job/bake/cpu.max": "150000 100000\n"}, 2),  # v2, rounded up
    ("0::/job/bake\n", {"job/bake/cpu.max": "max 100000\n"}, None),
    ("0::/docker/abc\n", {"cpu.max": "200000 100000\n"}, 2),  # a container sees its own cgroup as the root
    ("4:memory:/m\n1:cpu,cpuacct:/job\n", {"cpu,cpuacct/job/cpu.cfs_quota_us": "300000\n",
                                         "cpu,cpuacct/job/cpu.cfs_period_us": "100000\n"}, 3),  # v1
    ("1:cpu,cpuacct:/job\n", {"cpu,cpuacct/job/cpu.cfs_quota_us": "-1\n",
                              "cpu,cpuacct/job/cpu.cfs_period_us": "100000\n"}, None),
    ("0::/\n", {}, None),
])
def test_a_cgroup_cpu_quota_caps_the_usable_cores(tmp_path, membership, files, cores):
    assert _cgroup(tmp_path, membership, files) == cores
