"""Blender's own Ocean bake beside whitecap's: timed where bpy is installed (frames/s and CPU per frame),
else the row says why; the bake targets compare rows of the same run, and say which they lack."""

import pytest

from whitecap.bench.bake import bake_targets, blender_note
from whitecap.bench.blender import INSTALL, blender_bake, blender_python
from whitecap.bench.throughput import Throughput

BLENDER = "Blender bake 484², disp + normal + foam, half EXR (zip)"


def test_blenders_bake_is_timed_where_bpy_is_installed_and_names_bpy_where_not():
    bake = blender_bake(resolution=10, frames=8)  # long enough for its CPU to be read between two frames
    assert bake.size == 100
    if blender_python():
        assert bake.fps is not None and bake.fps > 0, bake.detail
        assert bake.cpu_ms is not None and bake.cpu_ms > 0, bake.detail
        assert bake.detail.startswith("Blender ") and "half ZIP" in bake.detail and "ms of CPU per frame" in bake.detail
    else:
        assert bake.fps is None and bake.detail == f"not available: bpy is not installed here ({INSTALL})"


def _rows(blender_fps: float | None, blender_cpu: float | None) -> tuple[Throughput, ...]:
    return (Throughput("bake 512², all outputs, half EXR (rle)", "0:0", 40.0, "", cpu_ms=45.0),
            Throughput("bake 512², all outputs, half EXR (zip)", "0:0", 40.0, "", cpu_ms=90.0),
            Throughput("EXR encode only, 512², all outputs, half (zip)", "0:0", 42.0, "", cpu_ms=47.0),
            Throughput("bake 512², all outputs, half EXR (none)", "0:0", 70.0, ""),
            Throughput("disk write + fsync only, 512² frame's bytes", "0:0", 100.0, ""),
            Throughput(BLENDER, "cpu", blender_fps, "timed" if blender_fps else "failed: 3 of 40 frames",
                       cpu_ms=blender_cpu))


def test_the_bake_targets_are_ratios_of_rows_of_the_same_run():
    codec, disk, fps, cpu = bake_targets(_rows(blender_fps=9.0, blender_cpu=120.0), "0:0")
    assert codec.met is True and codec.measured.startswith("0.95×") and codec.limit == "≥ 0.9×"
    assert disk.met is False and disk.measured.startswith("0.70×") and disk.limit == "≥ 0.8×"
    assert fps.met is True and fps.measured.startswith("4.44×") and fps.limit == "≥ 4.0×"
    assert cpu.met is False and cpu.measured.startswith("0.38×") and cpu.limit == "≤ 0.3×"
    assert "111 ms per frame, 120 ms of CPU at 484², timed in this run" in blender_note(_rows(9.0, 120.0))


@pytest.mark.parametrize("rows", [(), _rows(None, None)])
def test_a_bake_target_without_its_rows_is_not_measured(rows):
    targets = bake_targets(rows, "0:0")
    blender = targets[2:]
    assert all(t.met is None and t.measured == "-" for t in (targets if not rows else blender))
    assert ("no throughput rows" if not rows else "failed: 3 of 40 frames") in blender_note(rows)
