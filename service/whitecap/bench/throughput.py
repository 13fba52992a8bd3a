"""Frames per second end to end: `whitecap bake` to half-float EXR, Blender's Ocean bake beside it
(whitecap.bench.blender), and `whitecap serve` to 1, 8 and 32 WebSocket subscriber processes beside
the loopback socket's own bound (whitecap.bench.displays), each measured through its public entry
point when that part is installed."""

from collections.abc import Callable
from dataclasses import dataclass

from whitecap.bench.blender import TARGET_SIZE, blender_bakes
from whitecap.bench.latency import Latency
from whitecap.bench.run import Plan, installed, one_line
from whitecap.bench.table import Table


@dataclass(frozen=True)
class Throughput:
    what: str
    device: str
    fps: float | None  # None: not measured
    detail: str
    cpu_ms: float | None = None  # CPU time per frame, every thread of the process, where measured
    bytes_per_frame: float | None = None  # a bake's files
    latency_ticks: float | None = None  # a stream's frame latency p50, in the service's ticks


def blender_at_target(rows: tuple[Throughput, ...]) -> Throughput | None:
    """The Blender row the bake target is judged by (measured or saying why not), if the run has one."""
    for row in rows:
        if row.what.startswith(f"Blender bake {TARGET_SIZE}²"):
            return row
    return None


def _missing(module: str) -> str | None:
    return None if installed(module) else f"not available: {module} is not installed here"


def measure_throughput(plan: Plan, progress: Callable[[str], None]) -> list[Throughput]:
    from whitecap.bench.bake import bake_rows
    from whitecap.bench.blender import COMPRESSION

    rows = []
    for device in plan.grid.devices:
        progress(f"bake throughput on {device}")
        rows += bake_rows(plan.config, device, plan.quick)
        rows += _displays(plan, device, progress)
    progress("Blender's Ocean bake")
    rows += [Throughput(f"Blender bake {b.size}², disp + normal + foam, half EXR ({COMPRESSION})", "cpu", b.fps,
                        b.detail, cpu_ms=b.cpu_ms)
             for b in blender_bakes(plan.quick)]
    return rows


def _displays(plan: Plan, device: str, progress: Callable[[str], None]) -> list[Throughput]:
    what = "stream, subscriber processes"
    if reason := _missing("whitecap.server"):
        return [Throughput(what, device, None, reason)]
    from whitecap.bench.displays import SUBSCRIBERS, measure_displays

    try:
        return measure_displays(plan.config, device, SUBSCRIBERS[:2] if plan.quick else SUBSCRIBERS,
                                seconds=2.0 if plan.quick else 5.0, progress=progress)
    except Exception as error:
        return [Throughput(what, device, None, f"failed: {one_line(error)}")]


def measure_following(plan: Plan, progress: Callable[[str], None]) -> list[Latency]:
    """A leader and its followers on each device: sea and clock changes through them, point queries on
    them (whitecap.bench.displays). Not in a quick run: three services to start."""
    what = "a leader and its followers"
    if plan.quick:
        return []
    if reason := _missing("whitecap.server"):
        return [Latency(what, device, (), reason) for device in plan.grid.devices]
    from whitecap.bench.displays import measure_following as following

    rows = []
    for device in plan.grid.devices:
        try:
            rows += following(plan.config, device, progress=progress)
        except Exception as error:
            rows.append(Latency(what, device, (), f"failed: {one_line(error)}"))
    return rows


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
    ("bake", "bake: `whitecap bake` as a user runs it, in a child process, watched after its first frames (start-up "
             "excluded): frames/s from the files' write times, CPU per frame from the child's CPU time as they appear."),
    ("disk", "disk: write + fsync of files the size of the uncompressed bake's, one after another, no EXR: the "
             "disk's own bound for that bake."),
    ("stream", "stream: frames each subscriber process received (the slowest one), asking for 60 Hz, on one "
               "window; latency: UTC at receipt - the frame's t on the service's wall clock."),
    ("loopback", "loopback socket: the same messages to as many reader processes, each to every reader before the "
                 "next, nothing computed nor parsed: the bound the socket itself sets on this machine."),
    ("EXR", "EXR encode only: not a measured rate but a bound, cores / the CPU time (every thread of the process) "
            "that one encode of a baked frame's file costs."),
    ("Blender", f"Blender: its Ocean bake through bpy, marginal rate from the files' times and CPU per frame from "
                f"its process's CPU time between them; {TARGET_SIZE}² is the grid the bake targets are judged by."),
)
