"""Blender's own Ocean bake, timed on this machine when `bpy` (Blender as a Python module) is installed.

Blender bakes the ocean modifier's cache (disp, normal and foam RGBA, half-float ZIP EXR) on a job
thread. The bake runs in a child process (bpy is large and owns process-wide state), and the rate is
taken from the files' modification times, so Blender's start-up and its first frame are left out, as
they are from whitecap's own bake. The grid of Blender's ocean is resolution² samples,
so 512² itself cannot be asked for: the bench bakes the grids on either side, 22² = 484 and 23² = 529.
"""

import json
import os
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass

from whitecap.bench.run import installed
from whitecap.bench.timing import cpu_per_frame_ms, files_rate

STALL_S = 30.0  # the child gives up once no frame has been finished for this long
RESOLUTIONS = (22, 23)  # Blender's grid is resolution² per side: 484 and 529 bracket 512
TARGET_SIZE = 484  # the bake target compares with Blender at 484²: the faster of the two, so the stricter
FRAMES = {True: 12, False: 40}  # by quick
TIMEOUT_S = 600
BLENDER_PYTHON = "WHITECAP_BLENDER_PYTHON"  # a Python whose `import bpy` works, where this one's does not
INSTALL = f"pip install 'whitecap[blender]', or set {BLENDER_PYTHON} to a Python with bpy"
COMPRESSION = "zip"  # Blender's own cache codec

# Runs in the child: argv = folder, resolution, frames, stall seconds. Prints one JSON line, then
# leaves at once (Blender's own shutdown is slow and has nothing to save). Blender writes a frame's
# disp, foam, then normal file: a normal file marks a frame as done but for its last bytes.
_SCRIPT = r"""
import glob, json, os, sys, time
import bpy
folder, resolution, frames = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.mesh.primitive_plane_add()
plane = bpy.context.active_object
ocean = plane.modifiers.new("Ocean", "OCEAN")
ocean.resolution, ocean.use_normals, ocean.use_foam = resolution, True, True
ocean.frame_start, ocean.frame_end, ocean.filepath = 1, frames, folder
with bpy.context.temp_override(object=plane, active_object=plane):
    bpy.ops.object.ocean_bake(modifier="Ocean")
pattern = os.path.join(folder, "normal_*.exr")
stall, count, progress, cpu = float(sys.argv[4]), 0, time.monotonic(), []
while count < frames and time.monotonic() - progress < stall:
    time.sleep(0.02)  # the bake's job thread has no completion hook outside Blender's event loop
    finished = len(glob.glob(pattern))
    if finished > count:
        count, progress = finished, time.monotonic()
        cpu.append((count, time.process_time()))  # every thread of Blender's process, this poll included
done = sorted(glob.glob(pattern))
# the newest file may still be being written, so its time is left out
stamps = [os.stat(p).st_mtime_ns for p in done[:-1]]
print(json.dumps({"version": bpy.app.version_string, "files": len(done), "stamps_ns": stamps, "cpu": cpu}),
      flush=True)
os._exit(0)
"""


@dataclass(frozen=True)
class BlenderBake:
    size: int  # samples per side
    fps: float | None  # None: not measured
    detail: str
    cpu_ms: float | None = None  # CPU per frame of Blender's process, between the first and last frames seen


def blender_bakes(quick: bool) -> list[BlenderBake]:
    """Both grids beside 512²; a quick run only the one the target is judged by."""
    resolutions = [r for r in RESOLUTIONS if r * r == TARGET_SIZE] if quick else RESOLUTIONS
    return [blender_bake(r, FRAMES[quick]) for r in resolutions]


def blender_python() -> str | None:
    """The interpreter that runs bpy: $WHITECAP_BLENDER_PYTHON, else this one where bpy is installed. bpy wheels
    pin numpy below 2, so bpy often lives in a virtual environment of its own."""
    return os.environ.get(BLENDER_PYTHON) or (sys.executable if installed("bpy") else None)


def blender_bake(resolution: int, frames: int) -> BlenderBake:
    size = resolution * resolution
    python = blender_python()
    if python is None:
        return BlenderBake(size, None, f"not available: bpy is not installed here ({INSTALL})")
    with tempfile.TemporaryDirectory(prefix="whitecap-bench-blender-") as folder:
        try:
            run = subprocess.run([python, "-c", _SCRIPT, folder, str(resolution), str(frames), str(STALL_S)],
                                 capture_output=True, text=True, timeout=TIMEOUT_S)
        except subprocess.TimeoutExpired:
            return BlenderBake(size, None, f"failed: no result in {TIMEOUT_S} s")
    report = _report(run.stdout)
    if run.returncode != 0 or report is None:
        last = (run.stderr.strip().splitlines() or [f"exit status {run.returncode}"])[-1]
        return BlenderBake(size, None, f"failed: {last}")
    stamps = report["stamps_ns"]
    fps = files_rate(stamps)
    if report["files"] < frames or fps is None:
        return BlenderBake(size, None, f"failed: {report['files']} of {frames} frames baked "
                                       f"(none for {STALL_S:g} s)")
    # from its first frame on (start-up left out), in time.process_time's steps, not clock ticks
    cpu_ms = cpu_per_frame_ms(report.get("cpu", []), time.get_clock_info("process_time").resolution)
    cpu = "" if cpu_ms is None else f", {cpu_ms:.1f} ms of CPU per frame"
    return BlenderBake(size, fps, f"Blender {report['version']} Ocean bake, disp + normal + foam RGBA half ZIP "
                                  f"(no fsync; whitecap's bake fsyncs every file); {1e3 / fps:.1f} ms/frame{cpu} "
                                  f"over {len(stamps)} frames", cpu_ms)


def _report(stdout: str) -> dict | None:
    for line in reversed(stdout.splitlines()):
        if line.startswith("{"):
            try:
                return json.loads(line)
            except json.JSONDecodeError:
                return None
    return None
