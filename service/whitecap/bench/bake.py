"""The bake rows: `whitecap bake` as a user runs it, beside the two bounds it is held to (the codec's:
cores / the CPU one encode costs; the disk's: write + fsync of the same bytes, no EXR), and the
targets that compare them and Blender's own bake from the same run."""

import os
import resource
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

from whitecap.bake.options import DEFAULT_COMPRESSION
from whitecap.bench.blender import TARGET_SIZE
from whitecap.bench.references import config_at
from whitecap.bench.run import installed, one_line
from whitecap.bench.table import ms
from whitecap.bench.targets import Target
from whitecap.bench.throughput import Throughput
from whitecap.config import OceanConfig

BAKE_SIZE = 512
BOUND_COMPRESSION = "zip"  # the codec whose bound the bake is held to: the costliest per byte of the lossless ones
BAKE_COMPRESSIONS = (DEFAULT_COMPRESSION, BOUND_COMPRESSION, "none")
FRAMES = {True: 6, False: 20}  # by quick: the shorter of the two bakes; the longer has three times as many
CODEC_BOUND, DISK_BOUND = 0.9, 0.8  # the bake's share of its bound, at least
BLENDER_FPS_RATIO, BLENDER_CPU_RATIO = 4.0, 0.3  # frames/s at least this times Blender's, CPU per frame at most
DISK_FILES = 40
FPS = 60.0


@dataclass(frozen=True)
class _Run:
    seconds: float  # wall, the whole command
    cpu_s: float  # the child's user + system time
    bytes_per_frame: float


def bake_what(compression: str, size: int = BAKE_SIZE) -> str:
    return f"bake {size}², all outputs, half EXR ({compression})"


def bake_config(config: OceanConfig, size: int) -> OceanConfig:
    return config_at(config, size, 1)


def cli_bake(config: OceanConfig, device: str, compression: str, frames: int, size: int = BAKE_SIZE) -> Throughput:
    """What a user's `whitecap bake` gets: the command in a child process (all outputs, --half), run for F
    and 3F frames; frames/s 2F / (t(3F) − t(F)) and CPU per frame the same difference of the child's
    user + system time, so its start-up (interpreter, OpenCL programs, foam history) cancels."""
    from whitecap.bench.service import toml_text  # the service bench's imports (httpx, websockets) only here

    what = bake_what(compression, size)
    if not installed("OpenEXR"):
        return Throughput(what, device, None, "not available: OpenEXR is not installed here")
    try:
        with tempfile.TemporaryDirectory(prefix="whitecap-bench-bake-") as folder:
            toml = Path(folder) / "ocean.toml"
            toml.write_text(toml_text(bake_config(config, size).as_dict()))

            def run(count: int) -> _Run:
                return _run_command(Path(folder) / str(count), toml, device, compression, count)

            run(2)  # the kernel cache warm, as a user's second bake finds it
            short, long = run(frames), run(3 * frames)
    except Exception as error:
        return Throughput(what, device, None, f"failed: {one_line(error)}")
    if long.seconds <= short.seconds:
        return Throughput(what, device, None, f"too noisy: {3 * frames} frames took {long.seconds:.2f} s, "
                                              f"{frames} took {short.seconds:.2f} s",
                          bytes_per_frame=long.bytes_per_frame)
    fps = 2 * frames / (long.seconds - short.seconds)
    cpu_ms = 1e3 * (long.cpu_s - short.cpu_s) / (2 * frames)
    return Throughput(what, device, fps,
                      f"`whitecap bake` in a child process, marginal of {frames} and {3 * frames} frames: "
                      f"{1e3 / fps:.1f} ms/frame, {ms(cpu_ms)} ms of CPU per frame, "
                      f"{long.bytes_per_frame / 1e6:.2f} MB per frame; {3 * frames} frames in {long.seconds:.2f} s "
                      f"end to end", cpu_ms=cpu_ms, bytes_per_frame=long.bytes_per_frame)


def _run_command(out: Path, config: Path, device: str, compression: str, frames: int) -> _Run:
    command = [sys.executable, "-m", "whitecap.cli", "bake", str(out), "--config", str(config), "--frames",
               str(frames), "--fps", str(FPS), "--half", "--compression", compression, "--device", device, "--quiet"]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    done = subprocess.run(command, capture_output=True, text=True)
    seconds = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if done.returncode != 0:
        raise RuntimeError((done.stderr.strip().splitlines() or [f"exit status {done.returncode}"])[-1])
    files = [p for p in out.rglob("*.exr") if ".whitecap-partial" not in p.parts]
    cpu = (after.ru_utime + after.ru_stime) - (before.ru_utime + before.ru_stime)
    return _Run(seconds, cpu, sum(p.stat().st_size for p in files) / frames)


def disk_bound(bytes_per_frame: float | None, device: str, files: int = DISK_FILES) -> Throughput:
    """The disk's own rate for such a bake: files of the same size written and fsynced one after
    another into a fresh folder, no EXR, no hash, no rename."""
    what = f"disk write + fsync only, {BAKE_SIZE}² frame's bytes"
    if not bytes_per_frame:
        return Throughput(what, device, None, "not measured: the uncompressed bake gave no size")
    data = os.urandom(int(bytes_per_frame))
    with tempfile.TemporaryDirectory(prefix="whitecap-bench-disk-") as folder:
        start = time.perf_counter()
        for i in range(files):
            with open(Path(folder) / f"{i}.bin", "wb", buffering=0) as f:
                f.write(data)
                os.fsync(f.fileno())
        seconds = (time.perf_counter() - start) / files
    return Throughput(what, device, 1.0 / seconds, f"{files} files of {len(data) / 1e6:.2f} MB, one after another: "
                                                   f"{ms(1e3 * seconds)} ms each, timed beside the bakes")


def bake_rows(config: OceanConfig, device: str, quick: bool) -> list[Throughput]:
    """The bakes of each codec (the default's alone when quick), the codec bound, the disk bound."""
    from whitecap.bench.codecs import codec_bound

    rows = [cli_bake(config, device, c, FRAMES[quick]) for c in (BAKE_COMPRESSIONS[:1] if quick else BAKE_COMPRESSIONS)]
    rows.append(codec_bound(config, device, BOUND_COMPRESSION))
    sizes = [r.bytes_per_frame for r in rows if r.what == bake_what("none")]  # known even where its rate is not
    if not quick:
        rows.append(disk_bound(sizes[0] if sizes else None, device))
    return rows


def _find(rows: list[Throughput] | tuple[Throughput, ...], what: str) -> Throughput | None:
    return next((r for r in rows if r.what.startswith(what) and r.fps is not None), None)


def _share(name: str, part: Throughput | None, whole: Throughput | None, limit: float) -> Target:
    if not (part and whole and part.fps and whole.fps):
        return Target(name, "-", f"≥ {limit}×", None)
    ratio = part.fps / whole.fps
    return Target(name, f"{ratio:.2f}× ({part.fps:.1f} / {whole.fps:.1f} fps)", f"≥ {limit}×", ratio >= limit)


def _cpu_share(name: str, bake: Throughput | None, blender: Throughput | None, limit: float) -> Target:
    if not (bake and blender and bake.cpu_ms and blender.cpu_ms):
        return Target(name, "-", f"≤ {limit}×", None)
    ratio = bake.cpu_ms / blender.cpu_ms
    return Target(name, f"{ratio:.2f}× ({ms(bake.cpu_ms)} / {ms(blender.cpu_ms)} ms)", f"≤ {limit}×", ratio <= limit)


def bake_targets(rows: tuple[Throughput, ...], device: str) -> list[Target]:
    """The zip and uncompressed bakes against their bounds, and the default bake against Blender's bake
    at its nearest grid, all from this run."""
    from whitecap.bench.codecs import codec_what

    own = [r for r in rows if r.device == device]
    default, blender = _find(own, bake_what(DEFAULT_COMPRESSION)), _find(rows, f"Blender bake {TARGET_SIZE}²")
    return [
        _share(f"bake {BAKE_SIZE}² zip vs codec bound", _find(own, bake_what(BOUND_COMPRESSION)),
               _find(own, codec_what(BOUND_COMPRESSION)), CODEC_BOUND),
        _share(f"bake {BAKE_SIZE}² none vs disk bound", _find(own, bake_what("none")),
               _find(own, "disk write + fsync only"), DISK_BOUND),
        _share(f"bake vs Blender {TARGET_SIZE}², frames/s", default, blender, BLENDER_FPS_RATIO),
        _cpu_share(f"bake vs Blender {TARGET_SIZE}², CPU/frame", default, blender, BLENDER_CPU_RATIO),
    ]


def blender_note(rows: tuple[Throughput, ...]) -> str:
    """Where the Blender targets' numbers came from, or why they are not measured."""
    from whitecap.bench.throughput import blender_at_target

    blender = blender_at_target(rows)
    if blender is None:
        return f"Blender: not measured (this run has no throughput rows); its bake at {TARGET_SIZE}² is the yardstick."
    if blender.fps is None:
        return f"Blender at {TARGET_SIZE}²: {blender.detail}."
    cpu = "" if blender.cpu_ms is None else f", {ms(blender.cpu_ms)} ms of CPU"
    return f"Blender: {1e3 / blender.fps:.0f} ms per frame{cpu} at {TARGET_SIZE}², timed in this run (bpy)."
