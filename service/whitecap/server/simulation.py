"""The oceans of a running service and the one worker thread that touches them.

Two oceans share the worker: `live` follows the shared clock forwards (its foam history stays warm)
and `archive` answers requests at explicit times, so random-access tiles never reset the live foam.
Each explicit-time request computes exactly the outputs it names: two outputs that share an FFT
pass round differently than one alone, and tiles must be the same bits in every process.
"""

import asyncio
import platform
from collections import OrderedDict
from collections.abc import Callable, Iterable, Mapping
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from typing import Any, TypeVar

import numpy as np

import whitecap
from whitecap.config import OceanConfig
from whitecap.ocean import Ocean
from whitecap.sea import SeaState

Demand = Mapping[int, frozenset[str]]  # cascade index -> outputs wanted of it
T = TypeVar("T")
ARCHIVE_CACHE = 8


def merge(demands: Iterable[Demand]) -> dict[int, frozenset[str]]:
    union: dict[int, frozenset[str]] = {}
    for demand in demands:
        for cascade, outputs in demand.items():
            union[cascade] = union.get(cascade, frozenset()) | outputs
    return dict(sorted(union.items()))


def covers(have: Demand, want: Demand) -> bool:
    return all(outputs <= have.get(cascade, frozenset()) for cascade, outputs in want.items())


@dataclass(frozen=True)
class SimFrame:
    """Float32 outputs per cascade of one time step. index is -1 for an explicit-t frame."""

    index: int
    t: float
    sea_version: int
    fields: Mapping[int, Mapping[str, np.ndarray]]
    patches: tuple[float, ...] = field(default=())

    @property
    def demand(self) -> dict[int, frozenset[str]]:
        return {cascade: frozenset(outputs) for cascade, outputs in self.fields.items()}


class Simulation:
    def __init__(self, config: OceanConfig, backend: str = "opencl", device: str | None = None) -> None:
        self.backend, self.device = backend, device
        self.configs = {0: config}  # by sea version; configs[v] is set before sea_version becomes v
        self.sea_version = 0
        self.live: Ocean | None = None
        self.archive: Ocean | None = None
        self.closed = False
        self._worker: ThreadPoolExecutor | None = None
        self._cache: OrderedDict[tuple, dict[str, np.ndarray]] = OrderedDict()
        self.stats = {"live_frames": 0, "archive_frames": 0, "archive_hits": 0}
        self.computed: dict[str, int] = {}  # "cascade:output" -> live frames that computed it

    async def open(self) -> None:
        self._worker = ThreadPoolExecutor(1, thread_name_prefix="whitecap-compute")
        await self.call(self._build, self.config.sea)

    async def call(self, fn: Callable[..., T], *args: Any) -> T:
        if self._worker is None:
            raise RuntimeError("the simulation is not open")
        return await asyncio.get_running_loop().run_in_executor(self._worker, fn, *args)

    async def close(self) -> None:
        if self._worker is not None:
            await self.call(self._release)
            self._worker.shutdown(wait=True)
            self._worker = None
        self.closed = True

    async def replace_sea(self, sea: SeaState) -> None:
        await self.call(self._replace, sea)

    @property
    def config(self) -> OceanConfig:
        return self.configs[self.sea_version]

    @property
    def cascade_count(self) -> int:
        return len(self.config.ocean.patches)

    @property
    def size(self) -> int:
        return self.config.ocean.size

    def ocean(self) -> Ocean:
        if self.live is None:
            raise RuntimeError("the simulation is not open")
        return self.live

    def engine_identity(self) -> dict[str, str]:
        """What, besides the config, decides a tile's bits."""
        backend = self.ocean().backend
        if backend.name == "opencl":
            info = backend.runtime.info
            device = f"{info.platform} / {info.name} / {backend.runtime.driver}"
        else:
            device = f"numpy {np.__version__} on {platform.machine()}"
        return {"backend": backend.name, "device": device, "whitecap": whitecap.__version__}

    # Everything below runs on the worker thread.

    def _build(self, sea: SeaState) -> None:
        """New oceans first, then the swap, so readers on the event loop never see none."""
        settings = self.config.ocean
        live = Ocean.from_settings(sea, settings, backend=self.backend, device=self.device)
        archive = Ocean.from_settings(sea, settings, backend=self.backend, device=self.device)
        old = (self.live, self.archive)
        self.live, self.archive = live, archive
        self._cache.clear()
        for ocean in old:
            if ocean is not None:
                ocean.close()

    def _replace(self, sea: SeaState) -> None:
        self._build(sea)
        version = self.sea_version + 1
        self.configs[version] = OceanConfig(sea, self.config.ocean)
        self.sea_version = version

    def _release(self) -> None:
        for ocean in (self.live, self.archive):
            if ocean is not None:
                ocean.close()
        self.live = self.archive = None
        self._cache.clear()

    def compute_live(self, t: float, demand: Demand, index: int) -> SimFrame:
        ocean = self.ocean()
        fields = {c: _float32(ocean.frame(t, tuple(sorted(outs)), cascades=(c,), index=index).cascades[0])
                  for c, outs in demand.items()}
        self.stats["live_frames"] += 1
        for c, outs in demand.items():
            for name in outs:
                key = f"{c}:{name}"
                self.computed[key] = self.computed.get(key, 0) + 1
        return SimFrame(index, t, self.sea_version, fields, ocean.patches)

    def compute_at(self, t: float, demand: Demand) -> SimFrame:
        """Outputs at an explicit time; each cascade computes exactly its outputs (cached)."""
        if self.archive is None:
            raise RuntimeError("the simulation is not open")
        fields = {}
        for cascade, outputs in demand.items():
            key = (float(t), cascade, tuple(sorted(outputs)))
            if key in self._cache:
                self._cache.move_to_end(key)
                self.stats["archive_hits"] += 1
            else:
                frame = self.archive.frame(t, key[2], cascades=(cascade,), index=-1)
                self._cache[key] = _float32(frame.cascades[0])
                self.stats["archive_frames"] += 1
                while len(self._cache) > ARCHIVE_CACHE:
                    self._cache.popitem(last=False)
            fields[cascade] = self._cache[key]
        return SimFrame(-1, float(t), self.sea_version, fields, self.archive.patches)


def _float32(outputs: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
    return {name: np.asarray(array, np.float32) for name, array in outputs.items()}
