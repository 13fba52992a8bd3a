"""The files of a bench run: bench.md (Markdown tables), bench.json (every number), bench.png (the plot),
and the same tables for the terminal."""

import dataclasses
import json
import textwrap
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from whitecap.bake.options import DEFAULT_COMPRESSION
from whitecap.bench.bake import BAKE_COMPRESSIONS
from whitecap.bench.bake_profile import BakeProfile, bake_profile_table, profile_bake
from whitecap.bench.codecs import Codec, codec_table, measure_codecs
from whitecap.bench.foam import FoamRun, foam_table, measure_foam, plot_foam
from whitecap.bench.latency import Latency, latency_table
from whitecap.bench.machine import Machine, describe
from whitecap.bench.plot import plot
from whitecap.bench.profile import Profile, profile_all, profile_table
from whitecap.bench.report import results_table
from whitecap.bench.run import Plan, Result
from whitecap.bench.sea import describe_run
from whitecap.bench.summary import summary_table
from whitecap.bench.table import TERMINAL_WIDTH, Table
from whitecap.bench.targets import targets_table
from whitecap.bench.throughput import Throughput, measure_following, measure_throughput, throughput_table
from whitecap.runtime import DeviceInfo

PROFILE_FRAMES = {True: 5, False: 20}  # by quick


@dataclass(frozen=True)
class Extras:
    """What a run adds beside the grid: skipped peers, the profile, the throughput, the foam rows and the
    several displays' latencies (a leader and its followers)."""

    missing: tuple[str, ...]
    profiles: tuple[Profile, ...]
    throughput: tuple[Throughput, ...]
    foam: FoamRun | None = None
    codecs: tuple[Codec, ...] | str = ()  # every EXR codec on a baked frame; a sentence where it failed
    bake_profiles: tuple[BakeProfile, ...] = ()  # the bake's stages, per codec of the bake rows
    displays: tuple[Latency, ...] = ()

    @classmethod
    def collect(cls, plan: Plan, results: list[Result], missing: list[str], profile: bool, throughput: bool,
                progress: Callable[[str], None], foam: bool = False) -> "Extras":
        profiles = (profile_all(plan.config, [r.case for r in results], plan.t, PROFILE_FRAMES[plan.quick], progress)
                    if profile else [])
        rows = measure_throughput(plan, progress) if throughput else ()
        displays = measure_following(plan, progress) if throughput else ()
        coverage = measure_foam(plan.config.ocean, plan.grid.devices[0], plan.quick, progress) if foam else None
        codecs, stages = (), ()
        if throughput:
            device = plan.grid.devices[0]
            progress(f"EXR codecs and the bake's stages on {device}")
            codecs = measure_codecs(plan.config, device, plan.quick)
            stages = tuple(profile_bake(plan.config, device, c, plan.quick) for c in BAKE_COMPRESSIONS)
        return cls(tuple(missing), tuple(profiles), tuple(rows), coverage,
                   codecs if isinstance(codecs, str) else tuple(codecs), stages, tuple(displays))


def tables(plan: Plan, results: list[Result], extras: Extras, terminal: bool = False) -> list[Table]:
    """bench.md's tables, or (terminal) the short report: the summary, the targets, short throughput."""
    targets = targets_table(results, plan.grid.devices, extras.throughput, extras.displays)
    summary = summary_table(results)
    not_run = tuple(f"not run: {m}" for m in extras.missing)
    summary = dataclasses.replace(summary, notes=summary.notes + not_run)
    found = [summary, targets]
    if not terminal:
        found.append(results_table(results))
    if extras.profiles:
        found.append(profile_table(list(extras.profiles), per_stage=not terminal))
    if extras.throughput:
        found.append(throughput_table(list(extras.throughput), details=not terminal))
    if extras.displays and not terminal:
        found.append(latency_table(list(extras.displays)))
    if extras.bake_profiles and not terminal:
        found.append(bake_profile_table(list(extras.bake_profiles)))
    if extras.codecs and not terminal:
        found.append(codec_table(list(extras.codecs) if not isinstance(extras.codecs, str) else extras.codecs,
                                 DEFAULT_COMPRESSION))
    if extras.foam:
        found.append(foam_table(extras.foam))
    return found


def write_outputs(folder: Path, plan: Plan, results: list[Result], extras: Extras, devices: list[DeviceInfo]) -> str:
    """Writes the three files; returns the terminal text."""
    machine = describe(devices)
    folder.mkdir(parents=True, exist_ok=True)
    sea = describe_run(plan.config, plan.t)
    header = ["# whitecap bench", "", *(f"- {line}" for line in machine.lines()), f"- sea: {sea}", ""]
    (folder / "bench.md").write_text("\n".join([*header, *(t.markdown() for t in tables(plan, results, extras))]))
    (folder / "bench.json").write_text(json.dumps(_json(plan, results, extras, machine), indent=1))
    plot(results, machine, sea, folder / "bench.png")
    written = "bench.md (every configuration), bench.json and bench.png"
    if extras.foam:
        plot_foam(extras.foam, folder / "foam.png")
        written += " and foam.png (coverage against Monahan)"
    lines = [textwrap.fill(line, TERMINAL_WIDTH, subsequent_indent="  ")
             for line in (*machine.short_lines(), f"sea: {sea}")]
    return "\n".join([*lines, "", *(t.terminal() for t in tables(plan, results, extras, terminal=True)),
                      textwrap.fill(f"wrote {written} in {folder}", TERMINAL_WIDTH)])


def _json(plan: Plan, results: list[Result], extras: Extras, machine: Machine) -> dict:
    def result(r: Result) -> dict:
        timing = r.timing and {"median_ms": r.timing.median_ms, "min_ms": r.timing.min_ms,
                               "max_ms": r.timing.max_ms, "repeats": r.timing.repeats, "stable": r.timing.stable}
        return {"case": dataclasses.asdict(r.case), "timing": timing, "launches": r.launches,
                "errors": dataclasses.asdict(r.errors), "resolution": dataclasses.asdict(r.resolution),
                "note": r.note}

    return {"machine": dataclasses.asdict(machine), "sea": describe_run(plan.config, plan.t),
            "config": plan.config.as_dict(), "t": plan.t,
            "results": [result(r) for r in results], "not_run": list(extras.missing),
            "profiles": [dataclasses.asdict(p) for p in extras.profiles],
            "throughput": [dataclasses.asdict(t) for t in extras.throughput],
            "foam": dataclasses.asdict(extras.foam) if extras.foam else None,
            "codecs": extras.codecs if isinstance(extras.codecs, str) else [dataclasses.asdict(c) for c in extras.codecs],
            "bake_profile": [dataclasses.asdict(p) for p in extras.bake_profiles],
            "displays": [d.as_dict() for d in extras.displays]}
