"""One bench run: every case of the grid timed and compared with the float64 references."""

import importlib.util
from collections.abc import Callable, Iterator
from dataclasses import dataclass

from pydantic import ValidationError

from whitecap.bench.errors import Errors, resolution_errors, same_grid_errors
from whitecap.bench.grid import OUTPUT_SETS, REFERENCE, WHITECAP_GROUPS, Case, Grid
from whitecap.bench.oceans import Oceans
from whitecap.bench.peers import Peer
from whitecap.bench.references import ERROR_OUTPUTS, References
from whitecap.bench.timing import Budget, Timing, measure
from whitecap.config import OceanConfig, describe_validation_error
from whitecap.ocean import Frame
from whitecap.plan import CascadePlan

FRAME_RATE = 60.0  # timed frames step t by 1/60 s, as a renderer would


@dataclass(frozen=True)
class Result:
    case: Case
    timing: Timing | None
    launches: float | None  # OpenCL launches per timed frame (mean, foam steps included)
    errors: Errors  # against the float64 reference at the same N (same normals method)
    resolution: Errors  # against the float64 spectral reference at 2N (one cascade only)
    note: str = ""


@dataclass(frozen=True)
class Plan:
    config: OceanConfig
    grid: Grid
    peers: tuple[Peer, ...]
    budget: Budget
    t: float = 100.0  # s: time of the compared frame and of the first timed one
    quick: bool = False  # smaller profile and throughput runs too


@dataclass(frozen=True)
class Subject:
    """What a case times: its frame function and, on OpenCL, its launch counter."""

    compute: Callable[[float], Frame]
    launches: Callable[[], int] | None = None


def run(plan: Plan, progress: Callable[[str], None] = lambda line: None) -> list[Result]:
    references = References(plan.config, plan.t)
    results: list[Result] = []
    with Oceans(plan.config) as oceans:
        for size in sorted(plan.grid.sizes):
            references.drop_below(size)
            for case, opener in _cases(plan, references, oceans, size):
                progress(case.label)
                results.append(_measure(plan, references, case, opener))
    return results


def _cases(plan: Plan, references: References, oceans: Oceans,
           size: int) -> Iterator[tuple[Case, Callable[[], Subject]]]:
    for case in plan.grid.cases(size):
        yield case, lambda case=case: _open_whitecap(references, oceans, case)
    if plan.grid.peers:
        cascade = references.ocean(size, "finite-difference", 1).plan.cascades[0]
        for peer in plan.peers:
            case = Case(peer.name, peer.device, size, 1, "frame", "finite-difference")
            yield case, lambda peer=peer: _open_peer(peer, cascade, plan.config.ocean.chop)


def _open_whitecap(references: References, oceans: Oceans, case: Case) -> Subject:
    outputs = OUTPUT_SETS[case.outputs]
    normals = case.normals or "spectral"
    if case.implementation == REFERENCE:
        reference = references.ocean(case.size, normals, case.cascades)
        return Subject(lambda t: reference.frame(t, outputs))
    strategy = "groups" if case.implementation == WHITECAP_GROUPS else None
    ocean = oceans.get(case.device, case.size, case.cascades, normals, strategy)
    return Subject(lambda t: ocean.frame(t, outputs), lambda: ocean.backend.launches)


def _open_peer(peer: Peer, cascade: CascadePlan, chop: float) -> Subject:
    return Subject(peer.build(cascade, chop))


def _measure(plan: Plan, references: References, case: Case, opener: Callable[[], Subject]) -> Result:
    """One case; a case that fails (a kernel that does not build, a peer library without a working
    backend) becomes a row that says why, and the run goes on."""
    try:
        subject = opener()
        errors, resolution = _errors(references, case, subject.compute(plan.t))
        counter = subject.launches
        at_start: list[int] = []
        timing = measure(lambda i: subject.compute(plan.t + i / FRAME_RATE), plan.budget,
                         started=(lambda: at_start.append(counter())) if counter else None)
    except Exception as error:
        return Result(case, None, None, Errors(), Errors(), f"failed: {one_line(error)}")
    per_frame = (counter() - at_start[0]) / timing.repeats if counter else None
    return Result(case, timing, per_frame, errors, resolution)


def _errors(references: References, case: Case, frame: Frame) -> tuple[Errors, Errors]:
    reference = references.frame(case.size, case.normals or "spectral", case.cascades, ERROR_OUTPUTS)
    resolution = resolution_errors(references.truth(case.size), frame) if case.cascades == 1 else Errors()
    return same_grid_errors(reference, frame), resolution


def installed(module: str) -> bool:
    """Whether `module` can be imported here, without importing it."""
    try:
        return importlib.util.find_spec(module) is not None
    except (ImportError, ValueError):
        return False


def one_line(error: BaseException) -> str:
    if isinstance(error, ValidationError):
        return describe_validation_error(error)
    text = str(error).strip().splitlines()
    return f"{type(error).__name__}: {text[0]}" if text else type(error).__name__
