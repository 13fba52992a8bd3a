"""whitecap bench --profile: OpenCL launches per frame and device time per stage, from the events of a
profiling queue (Runtime(profiling=True) keeps each command's event under its stage name)."""

import math
import time
from collections import defaultdict
from collections.abc import Callable
from dataclasses import dataclass

from whitecap.bench.grid import OUTPUT_SETS, WHITECAP, Case, normals_label
from whitecap.bench.oceans import Oceans
from whitecap.bench.run import one_line
from whitecap.bench.table import Table, ms
from whitecap.config import OceanConfig
from whitecap.ocean import Ocean

NS = 1e-9


@dataclass(frozen=True)
class Profile:
    """Means over the profiled frames: foam lattice steps come every few frames, and a mean counts
    their share (a median would hide them)."""

    case: Case
    frames: int
    launches: float  # per frame
    stages_ms: dict[str, float]  # device time of each stage per frame
    device_ms: float  # all the frame's commands
    wall_ms: float  # Ocean.frame under the profiling queue
    host_ms: float  # wall - device: launch overhead, host work and waits
    note: str = ""  # why a case could not be profiled


def profile_case(ocean: Ocean, case: Case, t: float, frames: int, warmup: int = 2) -> Profile:
    """Launches and device time per stage of `frames` frames of the case's outputs on a profiling ocean."""
    outputs = OUTPUT_SETS[case.outputs]
    runtime = ocean.backend.runtime
    if not runtime.profiling:
        raise ValueError("profile_case needs an ocean on a profiling queue (bench.oceans.open_ocean(profiling=True))")
    for i in range(warmup):
        ocean.frame(t + i / 60.0, outputs)
    runtime.queue.finish()
    runtime.events.clear()
    launches = ocean.backend.launches
    start = time.perf_counter()
    for i in range(warmup, warmup + frames):
        ocean.frame(t + i / 60.0, outputs)
    wall = (time.perf_counter() - start) * 1e3 / frames
    runtime.queue.finish()
    stages: dict[str, float] = defaultdict(float)
    for stage, event in runtime.events:
        stages[stage] += (event.profile.end - event.profile.start) * NS * 1e3 / frames
    runtime.events.clear()
    launches = (ocean.backend.launches - launches) / frames
    device = sum(stages.values())
    return Profile(case, frames, launches, dict(stages), device, wall, wall - device)


def profile_all(config: OceanConfig, cases: list[Case], t: float, frames: int,
                progress: Callable[[str], None]) -> list[Profile]:
    """Every one-cascade whitecap OpenCL case (the stages repeat per cascade), oceans shared as in the run."""
    profiles = []
    with Oceans(config, profiling=True) as oceans:
        for case in cases:
            if case.implementation == WHITECAP and case.cascades == 1:
                progress(f"profile {case.label}")
                try:
                    ocean = oceans.get(case.device, case.size, case.cascades, case.normals or "spectral")
                    profiles.append(profile_case(ocean, case, t, frames))
                except Exception as error:  # e.g. a kernel that no longer builds: the row says so
                    profiles.append(Profile(case, 0, math.nan, {}, math.nan, math.nan, math.nan, one_line(error)))
    return profiles


def profile_table(profiles: list[Profile], per_stage: bool = True) -> Table:
    """per_stage: a column per stage (bench.md); without, the terminal's short table."""
    found = {s for p in profiles for s in p.stages_ms} if per_stage else set()
    stages = sorted(found, key=lambda s: -max(p.stages_ms.get(s, 0.0) for p in profiles))  # costliest first
    headers = ("device", "N", "outputs", "normals", "launches/frame", *(f"{s} ms" for s in stages),
               "device ms", "wall ms", "host+idle ms")

    def row(p: Profile) -> tuple[str, ...]:
        case = (p.case.device, str(p.case.size), p.case.outputs, normals_label(p.case.normals))
        if p.note:
            return (*case, f"failed: {p.note}", *("",) * (len(headers) - 5))
        return (*case, f"{p.launches:.1f}", *(ms(p.stages_ms.get(s)) for s in stages), ms(p.device_ms),
                ms(p.wall_ms), ms(p.host_ms))

    rows = tuple(row(p) for p in profiles)
    notes = ("Per frame, means over the profiled frames (foam lattice steps included where foam is an output),"
             " from OpenCL profiling events (a queue with PROFILING_ENABLE).",
             "wall ms: Ocean.frame under the profiling queue; host+idle = wall − device time (launch overhead,"
             " host work, waits).",
             *(() if per_stage else ("Device time per stage: bench.md.",)))
    title = "Profile: launches and device time " + ("per stage" if per_stage else "per frame")
    return Table(title, headers, rows, notes)
