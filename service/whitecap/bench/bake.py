"""The bake rows: `whitecap bake` as a user runs it, beside the two bounds it is held to (the codec's:
cores / the CPU one encode costs; the disk's: write + fsync of the same bytes, no EXR), and the
targets that compare them and Blender's own bake from the same run."""

import os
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
from whitecap.bench.timing import cpu_per_frame_ms, files_rate
from whitecap.config import OceanConfig
from whitecap.cores import usable_cores

BAKE_SIZE = 512
BOUND_COMPRESSION = "zip"  # the codec whose bound the bake is held to: the costliest per byte of the lossless ones
BAKE_COMPRESSIONS = (DEFAULT_COMPRESSION, BOUND_COMPRESSION, "none")
FRAMES = {True: 6, False: 20}  # by quick: frames a bake is given to start up before it is watched
WATCHED = 4  # a bake runs this many times FRAMES
POLL_S = 0.01
CODEC_BOUND, DISK_BOUND = 0.9, 0.8  # the bake's share of its bound, at least
BLENDER_FPS_RATIO, BLENDER_CPU_RATIO = 4.0, 0.3  # frames/s at least this times Blender's, CPU per frame at most
DISK_FILES = 40
FPS = 60.0


def bake_what(compression: str, size: int = BAKE_SIZE) -> str:
    return f"bake {size}², all outputs, half EXR ({compression})"


def bake_config(config: OceanConfig, size: int) -> OceanConfig:
    return config_at(config, size, 1)


def cli_bake(config: OceanConfig, device: str, compression: str, frames: int, size: int = BAKE_SIZE) -> Throughput:
    """What a user's `whitecap bake` gets: the command in a child process (all outputs, --half) baking
    WATCHED * F frames. Frames/s from the files' write times and CPU per frame from the child's CPU time
    sampled as the files appear, both after its first F frames, so its start-up (interpreter, OpenCL
    programs, foam history) is left out."""
    from whitecap.bench.service import toml_text  # the service bench's imports (httpx, websockets) only here

    what = bake_what(compression, size)
    if not installed("OpenEXR"):
        return Throughput(what, device, None, "not available: OpenEXR is not installed here")
    try:
        with tempfile.TemporaryDirectory(prefix="whitecap-bench-bake-") as folder:
            toml = Path(folder) / "ocean.toml"
            toml.write_text(toml_text(bake_config(config, size).as_dict()))
            # a first bake warms the kernel cache, as a user's second bake finds it
            _watched(Path(folder) / "warm", toml, device, compression, 2, 0)
            run = _watched(Path(folder) / "bake", toml, device, compression, WATCHED * frames, frames)
    except Exception as error:
        return Throughput(what, device, None, f"failed: {one_line(error)}")
    if run.fps is None:
        return Throughput(what, device, None, f"too few frames seen: {run.detail}", bytes_per_frame=run.bytes_per_frame)
    cpu = "" if run.cpu_ms is None else (f", {ms(run.cpu_ms)} ms of CPU per frame ({run.cpu_ms * run.fps / 1e3:.2f} "
                                         f"of {usable_cores()} cores busy)")
    return Throughput(what, device, run.fps,
                      f"`whitecap bake` in a child process, {WATCHED * frames} frames, watched after its first "
                      f"{frames}: {1e3 / run.fps:.1f} ms/frame{cpu}, {run.bytes_per_frame / 1e6:.2f} MB per frame; "
                      f"{run.seconds:.2f} s end to end", cpu_ms=run.cpu_ms, bytes_per_frame=run.bytes_per_frame)


@dataclass(frozen=True)
class _Run:
    seconds: float  # wall, the whole command
    fps: float | None  # from the files' write times after the first `skip`
    cpu_ms: float | None  # per frame, the child's CPU (every thread) between samples after the first `skip`
    bytes_per_frame: float
    detail: str = ""


def _watched(out: Path, config: Path, device: str, compression: str, frames: int, skip: int) -> _Run:
    """One `whitecap bake` of `frames` frames, its folder and CPU time polled while it runs."""
    import psutil

    command = [sys.executable, "-m", "whitecap.cli", "bake", str(out), "--config", str(config), "--frames",
               str(frames), "--fps", str(FPS), "--half", "--compression", compression, "--device", device, "--quiet"]
    seen: list[tuple[int, float]] = []  # (finished frames, the child's CPU seconds) whenever more are finished
    with tempfile.TemporaryFile("w+") as errors:
        start = time.perf_counter()
        child = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=errors, text=True)
        process = psutil.Process(child.pid)
        while child.poll() is None:
            try:
                cpu = process.cpu_times()
            except psutil.Error:  # it has just ended
                break
            finished = len(_frame_files(out))
            if finished > (seen[-1][0] if seen else 0):
                seen.append((finished, cpu.user + cpu.system))
            time.sleep(POLL_S)  # a bench watching a child process; the child runs meanwhile
        seconds = time.perf_counter() - start
        if child.wait() != 0:
            errors.seek(0)
            raise RuntimeError((errors.read().strip().splitlines() or [f"exit status {child.returncode}"])[-1])
    files = _frame_files(out)
    stamps = sorted(p.stat().st_mtime_ns for p in files)[skip:]
    size = sum(p.stat().st_size for p in files) / frames
    fps = files_rate(stamps)
    if fps is None:
        return _Run(seconds, None, None, size, f"{len(stamps)} frames after the first {skip}")
    return _Run(seconds, fps, cpu_per_frame_ms([(n, c) for n, c in seen if n >= skip]), size)


def _frame_files(out: Path) -> list[Path]:
    """The frames' files renamed into place (partial files live in a folder below)."""
    return list(out.glob("*.exr"))


def disk_bound(bytes_per_frame: float | None, device: str, files: int = DISK_FILES) -> Throughput:
    """The disk's own rate for such a bake: files of the same size written and fsynced one after
    another into a fresh folder the way the bake writes them (whitecap.bake.files.write_durable), no
    EXR, no hash, no rename."""
    from whitecap.bake.files import write_durable

    what = f"disk write + fsync only, {BAKE_SIZE}² frame's bytes"
    if not bytes_per_frame:
        return Throughput(what, device, None, "not measured: the uncompressed bake gave no size")
    data = os.urandom(int(bytes_per_frame))
    with tempfile.TemporaryDirectory(prefix="whitecap-bench-disk-") as folder:
        start = time.perf_counter()
        ways = {write_durable(Path(folder) / f"{i}.bin", data) for i in range(files)}
        seconds = (time.perf_counter() - start) / files
    return Throughput(what, device, 1.0 / seconds, f"{files} files of {len(data) / 1e6:.2f} MB, one after another, "
                                                   f"{' and '.join(sorted(ways))} as the bake writes them: "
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


def _ratio(name: str, part: float | None, whole: float | None, limit: float, at_least: bool, unit: str) -> Target:
    """part / whole held to ≥ limit (at_least) or ≤ limit; "-" where either is not measured."""
    bound = f"{'≥' if at_least else '≤'} {limit}×"
    if not (part and whole):
        return Target(name, "-", bound, None)
    ratio = part / whole
    return Target(name, f"{ratio:.2f}× ({ms(part)} / {ms(whole)} {unit})", bound,
                  ratio >= limit if at_least else ratio <= limit)


def _share(name: str, part: Throughput | None, whole: Throughput | None, limit: float) -> Target:
    return _ratio(name, part and part.fps, whole and whole.fps, limit, True, "fps")


def _cpu_share(name: str, bake: Throughput | None, blender: Throughput | None, limit: float) -> Target:
    return _ratio(name, bake and bake.cpu_ms, blender and blender.cpu_ms, limit, False, "ms")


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


def ceiling_note(rows: tuple[Throughput, ...], device: str) -> str:
    """The most each bound target can read on this host, from the same rows: a bake's frames/s is at most
    cores / its CPU per frame, so against the codec bound (cores / an encode's CPU) it reads at most the
    encode's share of that CPU, and against the disk at most cores / CPU per frame / the disk's rate."""
    from whitecap.bench.codecs import codec_what

    own = [r for r in rows if r.device == device]
    zipped, codec = _find(own, bake_what(BOUND_COMPRESSION)), _find(own, codec_what(BOUND_COMPRESSION))
    plain, disk = _find(own, bake_what("none")), _find(own, "disk write + fsync only")
    cores, parts = usable_cores(), []
    if zipped and codec and zipped.cpu_ms and codec.cpu_ms:
        parts.append(f"{BOUND_COMPRESSION} vs its codec at most {codec.cpu_ms / zipped.cpu_ms:.2f}× (the encode is "
                     f"{ms(codec.cpu_ms)} of the {ms(zipped.cpu_ms)} ms of CPU a frame costs; the engine and the file "
                     f"path share the same {cores} cores)")
    if plain and disk and plain.cpu_ms:
        most = cores / (plain.cpu_ms * 1e-3)
        parts.append(f"none vs the disk at most {most / disk.fps:.2f}× ({cores} cores / {ms(plain.cpu_ms)} ms of CPU "
                     f"per frame = {most:.0f} frames/s, the disk {disk.fps:.0f})")
    return f"Ceilings on this host: {'; '.join(parts)}." if parts else ""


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
