"""whitecap bench --profile: OpenCL launches per frame and device time per stage, from the events of a
profiling queue (Runtime(profiling=True) keeps each command's event under its stage name)."""

import statistics
import time
from collections import defaultdict
from dataclasses import dataclass

from whitecap.bench.grid import OUTPUT_SETS, WHITECAP, Case, normals_label
from whitecap.bench.references import settings_at
from whitecap.bench.table import Table, ms
from whitecap.config import OceanConfig
from whitecap.ocean import Ocean
from whitecap.opencl import OpenCLBackend

NS = 1e-9


@dataclass(frozen=True)
class Profile:
    """Medians over the profiled frames."""

    case: Case
    frames: int
    launches: float  # per frame (mean: foam lattice steps come every few frames)
    stages_ms: dict[str, float]  # device time of each stage per frame
    device_ms: float  # all the frame's commands
    wall_ms: float  # Ocean.frame under the profiling queue
    host_ms: float  # wall - device: launch overhead, host work and waits


def profiled_ocean(config: OceanConfig, case: Case) -> Ocean:
    """An Ocean whose OpenCL backend runs on a profiling queue (built on a reference Ocean, whose
    float64 backend is cheap to make, then swapped for the profiling one)."""
    settings = settings_at(config, case.size, case.cascades, case.normals or "spectral")
    ocean = Ocean.from_settings(config.sea, settings, backend="reference")
    ocean.backend = OpenCLBackend(ocean.plan, case.device, profiling=True)
    return ocean


def profile_case(config: OceanConfig, case: Case, t: float, frames: int, warmup: int = 2) -> Profile:
    outputs = OUTPUT_SETS[case.outputs]
    with profiled_ocean(config, case) as ocean:
        runtime = ocean.backend.runtime
        for i in range(warmup):
            ocean.frame(t + i / 60.0, outputs)
        runtime.queue.finish()
        runtime.events.clear()
        launches = ocean.backend.launches
        walls, ends = [], []
        for i in range(warmup, warmup + frames):
            start = time.perf_counter()
            ocean.frame(t + i / 60.0, outputs)
            walls.append(time.perf_counter() - start)
            ends.append(len(runtime.events))
        runtime.queue.finish()
        per_frame = [_stage_times(runtime.events[a:b]) for a, b in zip([0, *ends], ends)]
        runtime.events.clear()
        launches = (ocean.backend.launches - launches) / frames
    stages = {s: statistics.median(f.get(s, 0.0) for f in per_frame) for s in {s for f in per_frame for s in f}}
    device = [sum(f.values()) for f in per_frame]
    return Profile(case, frames, launches, stages, statistics.median(device), statistics.median(walls) * 1e3,
                   statistics.median(w * 1e3 - d for w, d in zip(walls, device)))


def _stage_times(events: list) -> dict[str, float]:
    """ms per stage of one frame's (stage, event) pairs."""
    totals: dict[str, float] = defaultdict(float)
    for stage, event in events:
        totals[stage] += (event.profile.end - event.profile.start) * NS * 1e3
    return dict(totals)


def profile_cases(cases: list[Case]) -> list[Case]:
    """The one-cascade whitecap OpenCL cases (the stages repeat per cascade)."""
    return [c for c in cases if c.implementation == WHITECAP and c.cascades == 1]


def profile_table(profiles: list[Profile]) -> Table:
    stages = sorted({s for p in profiles for s in p.stages_ms}, key=lambda s: -max(p.stages_ms.get(s, 0) for p in profiles))
    headers = ("device", "N", "outputs", "normals", "launches/frame", *(f"{s} ms" for s in stages),
               "device ms", "wall ms", "host+idle ms")
    rows = tuple(
        (p.case.device, str(p.case.size), p.case.outputs, normals_label(p.case.normals),
         f"{p.launches:.1f}", *(ms(p.stages_ms.get(s)) for s in stages), ms(p.device_ms), ms(p.wall_ms),
         ms(p.host_ms))
        for p in profiles
    )
    notes = ("Per frame, medians over the profiled frames, from OpenCL profiling events (a queue with"
             " PROFILING_ENABLE); foam lattice steps are included where foam is an output.",
             "wall ms: Ocean.frame under the profiling queue; host+idle = wall − device time (launch overhead,"
             " host work, waits).")
    return Table("Profile: launches and device time per stage", headers, rows, notes)
