"""Where a bake's time goes, stage by stage: the bake's own FrameBaker (and manifest saves at the bake's
cadence) timed by its stage clock, in this process, for each codec of the bake rows."""

import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from whitecap.bench.run import one_line
from whitecap.bench.table import Table, ms
from whitecap.config import OceanConfig

FRAMES = {True: 8, False: 30}  # by quick
WARMUP = 3
FIRST = 600  # frame index of the first profiled frame: foam long since warmed up


@dataclass(frozen=True)
class BakeProfile:
    compression: str
    frames: int
    stages_ms: dict[str, float]  # per frame, summed over the threads that ran the stage
    wall_ms: float  # per frame, the whole pipeline
    cpu_ms: float  # per frame, every thread of the process
    host_half_ms: float  # what float16 rounding on the host would cost; the kernel makes half instead
    compute_cpu_ms: float = float("nan")  # per frame, the engine alone (no writer busy), every thread
    writers: int = 0
    note: str = ""


def profile_bake(config: OceanConfig, device: str, compression: str, quick: bool, size: int = 512) -> BakeProfile:
    from whitecap.bake.manifest import Manifest
    from whitecap.bake.options import BakeJob, BakeOptions
    from whitecap.bake.run import manifest_saver
    from whitecap.bake.stages import StageClock
    from whitecap.bake.worker import FrameBaker
    from whitecap.bench.bake import FPS, bake_config

    frames = FRAMES[quick]
    options = BakeOptions(frames=FIRST + frames, fps=FPS, precision="half", compression=compression)
    try:
        with tempfile.TemporaryDirectory(prefix="whitecap-bench-profile-") as folder:
            clock = StageClock()
            job = BakeJob.of(bake_config(config, size), options, folder, device)
            baker, manifest = FrameBaker(job, clock), Manifest(job.parameters, options.frames, "bench")
            try:
                list(baker.bake_many(range(FIRST - WARMUP, FIRST)))
                host_half = _host_half_ms(baker, FIRST)
                clock.seconds.clear()
                start, start_cpu = time.perf_counter(), time.process_time()
                with manifest_saver(manifest, Path(folder), clock) as record:
                    for r in baker.bake_many(range(FIRST, FIRST + frames)):
                        record(r)
                wall, cpu = time.perf_counter() - start, time.process_time() - start_cpu
                stages = dict(clock.seconds)
                compute_cpu = _compute_cpu_ms(baker, FIRST + frames, frames)
            finally:
                baker.close()
    except Exception as error:
        return BakeProfile(compression, 0, {}, float("nan"), float("nan"), float("nan"), note=one_line(error))
    per_frame = {stage: 1e3 * s / frames for stage, s in stages.items()}
    return BakeProfile(compression, frames, per_frame, 1e3 * wall / frames, 1e3 * cpu / frames, host_half,
                       compute_cpu, baker.writers)


def _compute_cpu_ms(baker, first: int, frames: int) -> float:
    """The engine's CPU per frame, every thread (PoCL's included), with the writer threads idle."""
    start = time.process_time()
    for index in range(first, first + frames):
        baker.compute(index)
    return 1e3 * (time.process_time() - start) / frames


def _host_half_ms(baker, index: int) -> float:
    frame = baker.ocean.frame(baker.options.time(index), baker.options.outputs, index=index)
    arrays = [a for c in range(len(frame.patches)) for a in frame.cascade(c).values()]
    start = time.perf_counter()
    for a in arrays:
        a.astype(np.float16)
    return 1e3 * (time.perf_counter() - start)


def bake_profile_table(profiles: list[BakeProfile]) -> Table:
    from whitecap.bake.stages import STAGES

    headers = ("stage", *(f"{p.compression} ms/frame" for p in profiles))
    body = [(stage, *(ms(p.stages_ms.get(stage, 0.0)) if not p.note else "-" for p in profiles)) for stage in STAGES]
    body += [("sum of the stages", *(ms(sum(p.stages_ms.values())) for p in profiles)),
             ("wall per frame (the stages overlap)", *(ms(p.wall_ms) for p in profiles)),
             ("CPU per frame, every thread", *(ms(p.cpu_ms) for p in profiles)),
             ("of it the engine's (computed alone)", *(ms(p.compute_cpu_ms) for p in profiles))]
    notes = (f"The bake's own pipeline in this process ({', '.join(str(p.frames) for p in profiles)} frames after "
             f"{WARMUP} of warm-up), timed by its stage clock: seconds in each stage per frame, summed over the "
             "threads that ran it (compute on the calling thread, the rest on "
             f"{profiles[0].writers if profiles else '-'} writer threads: one per usable core and one more), so the "
             "stages add up to more than the wall time.",
             "compute: Ocean.frame with half from the kernel (rounding on the host would add "
             f"{ms(profiles[0].host_half_ms) if profiles else '-'} ms); channels: one plane per channel; folder "
             "fsync: once per 0.2 s for every file renamed since; manifest: saves every 0.5 s, as a bake does.",
             *(f"{p.compression}: failed: {p.note}" for p in profiles if p.note))
    return Table("Bake profile: where a 512² frame's time goes", headers, tuple(body), notes)
