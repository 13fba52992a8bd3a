"""One bench run: every case of the grid timed and compared with the float64 references."""

import gc
from collections.abc import Callable, Iterator
from dataclasses import dataclass

from whitecap.bench.errors import Errors, resolution_errors, same_grid_errors
from whitecap.bench.grid import OUTPUT_SETS, REFERENCE, Case, Grid
from whitecap.bench.peers import Peer
from whitecap.bench.references import References, settings_at
from whitecap.bench.timing import Budget, Timing, measure
from whitecap.config import OceanConfig
from whitecap.ocean import Frame, Ocean
from whitecap.plan import CascadePlan

ERROR_OUTPUTS = ("height", "normal", "jacobian")
FRAME_RATE = 60.0  # timed frames step t by 1/60 s, as a renderer would


@dataclass(frozen=True)
class Result:
    case: Case
    timing: Timing | None
    launches: float | None  # OpenCL launches per timed frame (mean, foam steps included)
    errors: Errors  # against the float64 reference at the same N (same normals method)
    resolution: Errors  # against the float64 spectral reference at 2N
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


class Oceans:
    """The OpenCL oceans of one (device, N, cascades), shared by its output sets (a spectrum plan of
    2048^2 takes seconds to build); the previous group's are closed when the next one is asked for."""

    def __init__(self, config: OceanConfig) -> None:
        self.config = config
        self._group: tuple[str, int, int] | None = None
        self._oceans: dict[str, Ocean] = {}

    def get(self, device: str, size: int, cascades: int, normals: str) -> Ocean:
        if self._group != (device, size, cascades):
            self.close()
            self._group = (device, size, cascades)
        if normals not in self._oceans:
            settings = settings_at(self.config, size, cascades, normals)
            self._oceans[normals] = Ocean.from_settings(self.config.sea, settings, device=device)
        return self._oceans[normals]

    def close(self) -> None:
        for ocean in self._oceans.values():
            ocean.close()
        self._oceans.clear()
        gc.collect()


def run(plan: Plan, progress: Callable[[str], None] = lambda line: None) -> list[Result]:
    references = References(plan.config, plan.t)
    oceans = Oceans(plan.config)
    results: list[Result] = []
    try:
        for size in sorted(plan.grid.sizes):
            references.drop_below(size)
            for case, opener in _cases(plan, references, oceans, size):
                progress(case.label)
                results.append(_measure(plan, references, case, opener))
    finally:
        oceans.close()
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
    ocean = oceans.get(case.device, case.size, case.cascades, normals)
    return Subject(lambda t: ocean.frame(t, outputs), lambda: ocean.backend.launches)


def _open_peer(peer: Peer, cascade: CascadePlan, chop: float) -> Subject:
    return Subject(peer.build(cascade, chop))


def _measure(plan: Plan, references: References, case: Case, opener: Callable[[], Subject]) -> Result:
    try:
        subject = opener()
    except Exception as error:  # e.g. a peer library that installs but cannot run on this device
        return Result(case, None, None, Errors(), Errors(), f"failed to start: {one_line(error)}")
    errors, resolution = _errors(references, case, subject.compute(plan.t))
    counter = subject.launches
    at_start: list[int] = []
    timing = measure(lambda i: subject.compute(plan.t + i / FRAME_RATE), plan.budget,
                     started=(lambda: at_start.append(counter())) if counter else None)
    per_frame = (counter() - at_start[0]) / timing.repeats if counter else None
    return Result(case, timing, per_frame, errors, resolution)


def _errors(references: References, case: Case, frame: Frame) -> tuple[Errors, Errors]:
    reference = references.frame(case.size, case.normals or "spectral", case.cascades, ERROR_OUTPUTS)
    return same_grid_errors(reference, frame), resolution_errors(references.truth(case.size, case.cascades), frame)


def one_line(error: BaseException) -> str:
    text = str(error).strip().splitlines()
    return f"{type(error).__name__}: {text[0]}" if text else type(error).__name__
