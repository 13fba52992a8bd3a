"""Ocean: a sea state on a grid, computed per frame by a chosen backend."""

import functools
from collections.abc import Collection, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from whitecap.backend import Backend
from whitecap.errors import WhitecapError
from whitecap.limits import time_in_range, time_range_text
from whitecap.foam import FoamClock, FoamMix
from whitecap.plan import OceanPlan, build_plan
from whitecap.report import SeaReport, sea_report
from whitecap.schema import OUTPUTS
from whitecap.sea import SeaState
from whitecap.settings import OceanSettings, parse_outputs
from whitecap.surface import bilinear


Demand = Mapping[int, Collection[str]]  # cascade index -> the outputs wanted of it


@dataclass(frozen=True)
class Frame:
    """The outputs of one time step, per cascade; arrays indexed [iy, ix], x and y horizontal, z up.

    `frame.height` (and every other output by name) is for a frame of one cascade; a frame of several
    says which: `frame.cascade(i)["height"]`, or `frame.sample("height", x, y)` for their sum."""

    t: float
    index: int  # -1 for a frame at an explicit time outside any sequence (the service's archive)
    fields: Mapping[int, Mapping[str, np.ndarray]]  # cascade index -> output -> array
    patches: tuple[float, ...]  # every cascade's patch side of the ocean, by cascade index
    sea_version: int = 0  # the service's number of the sea the frame was computed from

    @property
    def demand(self) -> dict[int, frozenset[str]]:
        return {cascade: frozenset(outputs) for cascade, outputs in self.fields.items()}

    @property
    def outputs(self) -> frozenset[str]:
        """The outputs computed of any cascade."""
        return frozenset().union(*self.fields.values())

    @property
    def half(self) -> bool:
        """Its arrays are half floats (the engine's rounding of its float32 samples)."""
        return any(a.dtype == np.float16 for outputs in self.fields.values() for a in outputs.values())

    def __getattr__(self, name: str) -> np.ndarray:
        if name not in OUTPUTS:
            raise AttributeError(name)
        if len(self.fields) != 1:
            raise AttributeError(f"frame.{name} is for a frame of one cascade; this one has cascades "
                                 f"{sorted(self.fields)}: use frame.cascade(i)[{name!r}] or "
                                 f"frame.sample({name!r}, x, y)")
        return self._output(next(iter(self.fields)), name)

    def cascade(self, index: int) -> Mapping[str, np.ndarray]:
        """The outputs of cascade `index` (an index into the ocean's cascades)."""
        if index not in self.fields:
            raise KeyError(f"cascade {index} is not in this frame, which has cascades {sorted(self.fields)}")
        return self.fields[index]

    def _output(self, cascade: int, name: str) -> np.ndarray:
        try:
            return self.fields[cascade][name]
        except KeyError:
            raise AttributeError(f"{name} was not among the requested outputs "
                                 f"{sorted(self.fields[cascade])}") from None

    def sample(self, name: str, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """An output at world positions, summed over cascades: bilinear on each periodic tile."""
        total = 0.0
        for cascade in self.fields:
            tile = self._output(cascade, name)
            total = total + bilinear(tile, self.patches[cascade], np.asarray(x, float), np.asarray(y, float))
        return np.asarray(total)


class Ocean:
    def __init__(
        self,
        sea: SeaState,
        size: int = 256,
        patch: float = 1000.0,
        seed: int = 0,
        chop: float = 1.0,
        cascades: int = 1,
        backend: str = "opencl",
        device: str | None = None,
        **settings: Any,
    ) -> None:
        self.settings = OceanSettings(size=size, patch=patch, seed=seed, chop=chop, cascades=cascades, **settings)
        self.sea = sea
        self.plan: OceanPlan = shared_plan(sea, self.settings)
        self.backend: Backend = make_backend(backend, self.plan, device)
        self.clock = FoamClock(self.settings.foam)
        self._foam_done: int | None = None
        self._frames = 0

    @classmethod
    def from_settings(cls, sea: SeaState, settings: OceanSettings, backend: str = "opencl",
                      device: str | None = None) -> "Ocean":
        return cls(sea, backend=backend, device=device, **settings.model_dump())

    @property
    def patches(self) -> tuple[float, ...]:
        return tuple(c.patch for c in self.plan.cascades)

    def report(self) -> SeaReport:
        return sea_report(self.plan)

    def compute(self, t: float, demand: Demand, index: int | None = None, dtype: type | None = None) -> Frame:
        """The outputs of each cascade of the demand at t, as one frame. dtype: None for the engine's own
        (float32 on OpenCL, float64 in the reference); float16 is made by the engine (rounded to
        nearest even), quicker than converting afterwards; any other is converted.

        Cascades that want the same outputs are computed together, in one launch sequence; each
        cascade gets the bits of exactly its own outputs, whatever else the demand asks for."""
        wanted = {int(cascade): parse_outputs(tuple(outputs)) for cascade, outputs in demand.items()}
        if not time_in_range(t):
            raise WhitecapError("t", f"{time_range_text()}, got {t!r}")
        count = len(self.plan.cascades)
        if not wanted or any(not 0 <= c < count for c in wanted):
            raise WhitecapError("cascades", f"must be indices below {count}, got {tuple(wanted)!r}")
        half = dtype is not None and np.dtype(dtype) == np.float16
        mix = self._advance_foam(t) if "foam" in wanted.get(0, ()) else None
        fields: dict[int, dict[str, np.ndarray]] = {}
        for outputs, cascades in _grouped(wanted).items():
            results = self.backend.compute_frame(float(t), cascades, outputs, mix if 0 in cascades else None, half)
            fields.update(zip(cascades, results))
        if dtype is not None and not half:
            fields = {c: {name: np.asarray(a, dtype) for name, a in f.items()} for c, f in fields.items()}
        self._frames += 1
        frame_index = self._frames - 1 if index is None else index
        return Frame(float(t), frame_index, {c: fields[c] for c in wanted}, self.patches)

    def frame(
        self, t: float, outputs: tuple[str, ...] | str = ("height",), cascades: tuple[int, ...] | None = None,
        index: int | None = None, half: bool = False,
    ) -> Frame:
        """The same outputs of the chosen cascades (default: every one) at t; half: as float16, made by
        the engine."""
        wanted = parse_outputs(outputs)
        chosen = range(len(self.plan.cascades)) if cascades is None else cascades
        return self.compute(t, dict.fromkeys(chosen, wanted), index, np.float16 if half else None)

    def _advance_foam(self, t: float) -> FoamMix:
        target = self.clock.lattice(t)
        for step in self.clock.steps(self._foam_done, target):
            self.backend.accumulate_foam(step.time, step.modes)
        self._foam_done = target
        return self.clock.mix(t)

    def close(self) -> None:
        self.backend.close()

    def __enter__(self) -> "Ocean":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def _grouped(demand: Mapping[int, frozenset[str]]) -> dict[frozenset[str], tuple[int, ...]]:
    """The cascades of the demand by the outputs they want."""
    groups: dict[frozenset[str], tuple[int, ...]] = {}
    for cascade, outputs in demand.items():
        groups[outputs] = (*groups.get(outputs, ()), cascade)
    return groups


@functools.lru_cache(maxsize=4)
def shared_plan(sea: SeaState, settings: OceanSettings) -> OceanPlan:
    """The plan of a sea on a grid, built once for the oceans that share them (the service's live and
    archive oceans, bench cases); plans are immutable, their foam calibration cached with them."""
    return build_plan(sea, settings)


def make_backend(name: str, plan: OceanPlan, device: str | None) -> Backend:
    if name == "reference":
        from whitecap.reference import ReferenceBackend

        return ReferenceBackend(plan)
    if name == "opencl":
        from whitecap.opencl import OpenCLBackend

        return OpenCLBackend(plan, device)
    raise WhitecapError("backend", f"must be 'opencl' or 'reference', got {name!r}")
