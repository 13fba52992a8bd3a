"""The bake rows: `whitecap bake` timed as a user runs it, the disk's own bound beside it, and the bake's
stages timed by its own clock."""

import re

import pytest

from whitecap.bake.stages import STAGES
from whitecap.bench.bake import BAKE_SIZE, bake_what, ceiling_note, cli_bake, disk_bound
from whitecap.bench.bake_profile import bake_profile_table, profile_bake
from whitecap.bench.codecs import codec_what
from whitecap.bench.throughput import Throughput
from whitecap.config import load_config
from whitecap.cores import usable_cores


def test_the_stage_profile_times_every_stage_of_the_bakes_own_pipeline(device):
    profile = profile_bake(load_config(None), device, "zip", quick=True, size=64)
    assert profile.note == "" and profile.frames > 0
    assert {"compute", "channels", "encode", "hash", "write", "fsync", "rename"} <= set(profile.stages_ms)
    assert set(profile.stages_ms) <= set(STAGES)
    assert all(v > 0 for v in profile.stages_ms.values()) and profile.wall_ms > 0 and profile.cpu_ms > 0
    assert 0 < profile.compute_cpu_ms < profile.cpu_ms  # the engine alone costs less than engine and files
    assert profile.writers == usable_cores() + 1
    table = bake_profile_table([profile])
    assert [row[0] for row in table.rows][:len(STAGES)] == list(STAGES)


def test_the_disk_bound_writes_and_fsyncs_files_of_the_bakes_size():
    row = disk_bound(200_000, "0:0", files=3)
    assert row.fps is not None and row.fps > 0 and re.search(r"3 files of 0.20 MB, one after another, (direct|buffered) as the bake", row.detail)
    assert disk_bound(None, "0:0").fps is None


@pytest.mark.stress
def test_the_bake_row_watches_the_command_after_its_start_up(device):
    row = cli_bake(load_config(None), device, "zip", frames=3, size=32)
    assert row.fps is not None and row.fps > 0, row.detail
    assert row.bytes_per_frame > 0 and (row.cpu_ms is None or row.cpu_ms > 0)
    assert row.detail.startswith("`whitecap bake` in a child process, 12 frames, watched after its first 3")


def test_the_ceilings_follow_from_the_rows_cpu_per_frame():
    cores = usable_cores()
    rows = (Throughput(bake_what("zip"), "0:0", 20.0, "", cpu_ms=80.0),
            Throughput(codec_what("zip"), "0:0", cores / 0.060, "", cpu_ms=60.0),
            Throughput(bake_what("none"), "0:0", 50.0, "", cpu_ms=20.0),
            Throughput(f"disk write + fsync only, {BAKE_SIZE}² frame's bytes", "0:0", 200.0, ""))
    note = ceiling_note(rows, "0:0")
    assert "zip vs its codec at most 0.75× (the encode is 60 of the 80 ms of CPU" in note
    assert f"none vs the disk at most {cores * 50 / 200:.2f}× ({cores} cores / 20 ms" in note
    assert ceiling_note(rows[:1], "0:0") == "" and ceiling_note(rows, "1:0") == ""
