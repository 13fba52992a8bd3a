"""Ocean: a sea state on a grid, computed per frame by a chosen backend."""

import functools
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from whitecap.backend import Backend
from whitecap.errors import WhitecapError
from whitecap.limits import time_in_range, time_range_text
from whitecap.foam import FoamClock, FoamMix
from whitecap.plan import OceanPlan, build_plan
from whitecap.report import SeaReport, sea_report
from whitecap.sea import SeaState
from whitecap.settings import OceanSettings, parse_outputs
from whitecap.surface import bilinear


@dataclass(frozen=True)
class Frame:
    """The outputs of one time step; arrays indexed [iy, ix], x and y horizontal, z up."""

    t: float
    index: int
    cascades: tuple[dict[str, np.ndarray], ...]
    patches: tuple[float, ...]
    outputs: frozenset[str] = field(default_factory=frozenset)
    ids: tuple[int, ...] = ()  # the cascade index of each entry of `cascades`

    def __getattr__(self, name: str) -> np.ndarray:
        if name in ("height", "displacement", "normal", "jacobian", "foam"):
            try:
                return self.cascades[0][name]
            except KeyError:
                raise AttributeError(f"{name} was not among the requested outputs {sorted(self.outputs)}") from None
        raise AttributeError(name)

    def cascade(self, index: int) -> dict[str, np.ndarray]:
        """The fields of cascade `index` (an index into the ocean's cascades, not into this frame's)."""
        return self.cascades[(self.ids or tuple(range(len(self.cascades)))).index(index)]

    def sample(self, name: str, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """An output at world positions, summed over cascades: bilinear on each periodic tile."""
        total = 0.0
        for fields, patch in zip(self.cascades, self.patches):
            total = total + bilinear(fields[name], patch, np.asarray(x, float), np.asarray(y, float))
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

    def frame(
        self, t: float, outputs: tuple[str, ...] | str = ("height",), cascades: tuple[int, ...] | None = None,
        index: int | None = None, half: bool = False,
    ) -> Frame:
        """The outputs of the chosen cascades at t; half: as float16 (rounded to nearest even), made by the
        engine, which is quicker than converting afterwards."""
        wanted = parse_outputs(outputs)
        chosen = tuple(range(len(self.plan.cascades))) if cascades is None else tuple(cascades)
        if not time_in_range(t):
            raise WhitecapError("t", f"{time_range_text()}, got {t!r}")
        if any(not 0 <= c < len(self.plan.cascades) for c in chosen):
            raise WhitecapError("cascades", f"must be indices below {len(self.plan.cascades)}, got {chosen!r}")
        mix = self._advance_foam(t) if "foam" in wanted else None
        results = self.backend.compute_frame(float(t), chosen, wanted, mix, half)
        self._frames += 1
        frame_index = self._frames - 1 if index is None else index
        return Frame(float(t), frame_index, tuple(results), tuple(self.patches[c] for c in chosen), wanted, chosen)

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
