"""Frames per second end to end: `whitecap bake` to half-float EXR, Blender's Ocean bake beside it
(whitecap.bench.blender), and `whitecap serve` to 1 and 8 WebSocket subscribers, each measured
through its public entry point when that part is installed."""

import os
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from whitecap.bench.blender import TARGET_SIZE, blender_bakes
from whitecap.bench.references import settings_at
from whitecap.bench.run import Plan, installed, one_line
from whitecap.bench.table import Table, ms
from whitecap.config import OceanConfig
from whitecap.settings import OUTPUTS

if TYPE_CHECKING:
    from whitecap.bake import BakeOptions

BAKE_SIZE = 512  # the grid of the bake-against-Blender target
SERVICE_SIZE = 512
TARGET_COMPRESSION = "zip"  # the default, and Blender's: the bake target's row
BAKE_COMPRESSIONS = (TARGET_COMPRESSION, "rle", "none")
SUBSCRIBERS = (1, 8)
STREAM_CHANNELS = ("height", "displacement", "normal", "foam")
FAST = 240.0  # Hz: subscribers ask for this, so the tick rate is bound by the compute, not by a rate


@dataclass(frozen=True)
class Throughput:
    what: str
    device: str
    fps: float | None  # None: not measured
    detail: str


def bake_fps_at_target(rows: tuple[Throughput, ...]) -> float | None:
    for row in rows:
        if row.what.startswith(f"bake {BAKE_SIZE}²") and row.what.endswith(f"({TARGET_COMPRESSION})") and row.fps is not None:
            return row.fps
    return None


def blender_at_target(rows: tuple[Throughput, ...]) -> Throughput | None:
    """The Blender row the bake target is judged by (measured or saying why not), if the run has one."""
    for row in rows:
        if row.what.startswith(f"Blender bake {TARGET_SIZE}²"):
            return row
    return None


def _missing(module: str) -> str | None:
    return None if installed(module) else f"not available: {module} is not installed here"


def _bake_options(frames: int, compression: str) -> "BakeOptions":
    from whitecap.bake import BakeOptions

    return BakeOptions(frames=frames, fps=60.0, outputs=OUTPUTS, precision="half", compression=compression)


def measure_throughput(plan: Plan, progress: Callable[[str], None]) -> list[Throughput]:
    rows = []
    for device in plan.grid.devices:
        progress(f"bake throughput on {device}")
        for compression in BAKE_COMPRESSIONS[:1] if plan.quick else BAKE_COMPRESSIONS:
            rows.append(bake_throughput(plan.config, device, frames=6 if plan.quick else 20, compression=compression))
        if not plan.quick:
            rows.append(codec_throughput(plan.config, device, compression=TARGET_COMPRESSION))
        for count in SUBSCRIBERS:
            progress(f"service throughput on {device}, {count} subscribers")
            rows.append(service_throughput(plan.config, device, count, seconds=2.0 if plan.quick else 8.0))
    progress("Blender's Ocean bake")
    rows += [Throughput(f"Blender bake {b.size}², disp + normal + foam, half EXR ({TARGET_COMPRESSION})", "cpu", b.fps,
                        b.detail)
             for b in blender_bakes(plan.quick)]
    return rows


def bake_config(config: OceanConfig, size: int) -> OceanConfig:
    return OceanConfig(config.sea, settings_at(config, size, 1, config.ocean.normals))


def bake_throughput(config: OceanConfig, device: str, frames: int, size: int = BAKE_SIZE,
                    compression: str = "zip") -> Throughput:
    """Marginal frames/s of a serial bake (all outputs, half EXR): two bakes of F and 3F frames,
    2F / (t(3F) - t(F)), so start-up (context, programs, foam history) cancels."""
    what = f"bake {size}², all outputs, half EXR ({compression})"
    if reason := _missing("whitecap.bake"):
        return Throughput(what, device, None, reason)
    from whitecap.bake import bake

    job = bake_config(config, size)
    try:
        with tempfile.TemporaryDirectory(prefix="whitecap-bench-bake-") as folder:
            def seconds(count: int) -> float:
                options = _bake_options(count, compression)
                start = time.perf_counter()
                bake(job, options, Path(folder) / str(count), device=device, progress=False)
                return time.perf_counter() - start

            seconds(2)  # warm the kernel cache and the EXR writer
            short, long = seconds(frames), seconds(3 * frames)
    except Exception as error:
        return Throughput(what, device, None, f"failed: {one_line(error)}")
    if long <= short:
        return Throughput(what, device, None,
                          f"too noisy: {3 * frames} frames took {long:.2f} s, {frames} took {short:.2f} s")
    fps = 2 * frames / (long - short)
    return Throughput(what, device, fps, f"{1e3 / fps:.1f} ms/frame marginal; {3 * frames} frames in {long:.2f} s "
                                         f"end to end ({3 * frames / long:.1f} fps)")


def codec_throughput(config: OceanConfig, device: str, compression: str, size: int = BAKE_SIZE,
                     repeats: int = 15) -> Throughput:
    """The bake's ceiling set by the EXR codec alone: one baked frame's file encoded again and again
    on OpenEXR's thread pool, no compute, no disk. The CPU time an encode costs (every thread of the
    process, median) bounds any bake with this codec to cores / that time, however it overlaps work."""
    what = f"EXR encode only, {size}², all outputs, half ({compression})"
    if reason := _missing("whitecap.bake"):
        return Throughput(what, device, None, reason)
    import OpenEXR

    from whitecap import __version__
    from whitecap.bake.exr import encode
    from whitecap.bake.layout import frame_images
    from whitecap.bake.options import BakeJob
    from whitecap.bake.worker import FrameBaker

    try:
        options = _bake_options(1, compression)
        with tempfile.TemporaryDirectory(prefix="whitecap-bench-codec-") as folder:
            baker = FrameBaker(BakeJob.of(bake_config(config, size), options, folder, device))
            try:
                frame = baker.ocean.frame(options.time(0), options.outputs, index=0, half=True)
            finally:
                baker.close()
        [image] = frame_images(frame, options, baker.parameters, __version__)
        cpu, wall = [], []
        for _ in range(repeats):
            start, start_cpu = time.perf_counter(), time.process_time()
            data = encode(image, "half", compression)
            cpu.append(time.process_time() - start_cpu)
            wall.append(time.perf_counter() - start)
    except Exception as error:
        return Throughput(what, device, None, f"failed: {one_line(error)}")
    cores = len(os.sched_getaffinity(0))
    cpu_s, wall_s = sorted(cpu)[len(cpu) // 2], sorted(wall)[len(wall) // 2]
    return Throughput(what, device, cores / cpu_s,
                      f"{ms(1e3 * cpu_s)} ms of CPU per file ({len(data) / 1e6:.2f} MB), so at most this many "
                      f"frames/s on {cores} cores; {ms(1e3 * wall_s)} ms wall on OpenEXR's "
                      f"{OpenEXR.global_thread_count()} threads")


def service_throughput(config: OceanConfig, device: str, subscribers: int, seconds: float,
                       size: int = SERVICE_SIZE) -> Throughput:
    """Frames/s each of `subscribers` WebSocket clients receives from `whitecap serve` asking for
    height, displacement, normal and foam (f32, lod 0) as fast as the service can compute them."""
    what = f"service {size}², {subscribers} WS subscriber{'s' if subscribers > 1 else ''}"
    if reason := _missing("whitecap.server"):
        return Throughput(what, device, None, reason)
    from whitecap.bench.load import LoadSettings, run_load

    settings = LoadSettings(subscribers=subscribers, seconds=seconds, warmup=1.0, tile_clients=0, size=size,
                            rate=FAST, channels=STREAM_CHANNELS, lod=0, dtype="f32")
    try:
        report = run_load(config, device, settings)
    except Exception as error:
        return Throughput(what, device, None, f"failed: {one_line(error)}")
    if report.problems:
        return Throughput(what, device, None, f"failed: {report.problems[0]}")
    slowest, mean = report.fps
    return Throughput(what, device, slowest, f"slowest subscriber; mean {mean:.1f} fps over {seconds:g} s, "
                                             f"frame latency p50 {ms(report.frame_latency_ms[0])} ms, "
                                             f"{report.dropped} dropped")


def throughput_table(rows: list[Throughput], details: bool = True) -> Table:
    """details: each row's detail column (bench.md); without, the terminal's short table, whose notes
    say why an unmeasured row has no rate."""
    def rate(r: Throughput) -> str:
        return "-" if r.fps is None else f"{r.fps:.1f}"

    body = tuple((r.what, r.device, rate(r), *((r.detail,) if details else ())) for r in rows)
    kinds = {r.what.split()[0] for r in rows}
    notes = [note for kind, note in THROUGHPUT_NOTES if kind in kinds]
    if not details:
        notes += [f"{r.what}: {r.detail}" for r in rows if r.fps is None]
    headers = ("what", "device", "frames/s", *(("detail",) if details else ()))
    return Table("Throughput (frames/s)", headers, body, tuple(notes))


THROUGHPUT_NOTES = (  # (first word of the rows it speaks of, note)
    ("bake", "bake: marginal rate of a serial bake, start-up excluded."),
    ("service", "service: frames each subscriber received (the slowest one), asking for 240 Hz, after 1 s of "
                "warm-up."),
    ("EXR", "EXR encode only: not a measured rate but a bound, cores / the CPU time (every thread of the process) "
            "that one encode of a baked frame's file costs."),
    ("Blender", f"Blender: its Ocean bake through bpy, marginal rate from the files' times; {TARGET_SIZE}² is the "
                "grid the bake target is judged by."),
)
