"""Blender's own Ocean bake beside whitecap's: timed where bpy is installed, else the row says why, and
the target falls back to a published timing, saying so."""

from whitecap.bench.blender import INSTALL, blender_bake, blender_python
from whitecap.bench.targets import FALLBACK_BLENDER_BAKE_S, device_targets, targets_table
from whitecap.bench.throughput import Throughput, blender_at_target


def test_blenders_bake_is_timed_where_bpy_is_installed_and_names_bpy_where_not():
    bake = blender_bake(resolution=8, frames=6)
    assert bake.size == 64
    if blender_python():
        assert bake.fps is not None and bake.fps > 0, bake.detail
        assert bake.detail.startswith("Blender ") and "half ZIP" in bake.detail
    else:
        assert bake.fps is None and bake.detail == f"not available: bpy is not installed here ({INSTALL})"


def test_the_bake_target_is_judged_against_the_blender_rate_it_is_given():
    measured_blender = 40.0
    [bake] = [t for t in device_targets([], "cpu", bake_fps=300.0, blender_fps=measured_blender) if "bake" in t.name]
    assert bake.met is False and bake.limit == "≥ 400.0 fps" and "7.5× Blender" in bake.measured
    [bake] = [t for t in device_targets([], "cpu", bake_fps=300.0, blender_fps=None) if "bake" in t.name]
    assert bake.limit == f"≥ {10 / FALLBACK_BLENDER_BAKE_S:.1f} fps" and bake.met is (300.0 >= 10 / FALLBACK_BLENDER_BAKE_S)


def test_the_targets_table_says_where_blenders_number_came_from():
    row = "Blender bake 484², disp + normal + foam, half EXR (zip)"
    measured = targets_table([], ("cpu",), bake_fps=None, blender=Throughput(row, "cpu", 10.0, "timed"))
    assert "100 ms per frame at 484², timed in this run (bpy)" in measured.notes[-1]
    failed = targets_table([], ("cpu",), bake_fps=None,
                           blender=Throughput(row, "cpu", None, "failed: 3 of 40 frames"))
    fallback_ms = f"{FALLBACK_BLENDER_BAKE_S * 1e3:.0f} ms"
    assert f"{fallback_ms} per frame at 484², Blender 4.2 timed on a 2-vCPU Zen 1 (this run: failed: 3 of 40 frames)" \
        in failed.notes[-1]
    not_run = targets_table([], ("cpu",), bake_fps=None, blender=blender_at_target(()))
    assert "(this run: no throughput rows)" in not_run.notes[-1]
