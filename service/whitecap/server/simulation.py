"""The oceans of a running service, each with the one worker thread that touches it.

`live` follows the shared clock forwards (its foam history stays warm) and `archive` answers
requests at explicit times, so random-access tiles never reset the live foam nor wait for it.
Each explicit-time request computes exactly the outputs it names: two outputs that share an FFT
pass round differently than one alone, and tiles must be the same bits in every process.
"""

import asyncio
import dataclasses
from collections import OrderedDict
from collections.abc import Callable, Iterable, Mapping
from concurrent.futures import ThreadPoolExecutor
from typing import Any, TypeVar

import numpy as np

import whitecap
from whitecap.config import OceanConfig
from whitecap.ocean import Frame, Ocean, shared_plan
from whitecap.sea import SeaState

Demand = Mapping[int, frozenset[str]]  # cascade index -> outputs wanted of it
T = TypeVar("T")
ARCHIVE_CACHE = 8
KEPT_VERSIONS = 8  # sea versions whose config a frame still in flight may name


def merge(demands: Iterable[Demand]) -> dict[int, frozenset[str]]:
    union: dict[int, frozenset[str]] = {}
    for demand in demands:
        for cascade, outputs in demand.items():
            union[cascade] = union.get(cascade, frozenset()) | outputs
    return dict(sorted(union.items()))


def covers(have: Demand, want: Demand) -> bool:
    return all(outputs <= have.get(cascade, frozenset()) for cascade, outputs in want.items())


class Lane:
    """One worker thread and the ocean that only it touches."""

    def __init__(self, name: str) -> None:
        self.worker = ThreadPoolExecutor(1, thread_name_prefix=f"whitecap-compute-{name}")
        self.ocean: Ocean | None = None
        self.version = 0  # the sea version of `ocean`

    async def call(self, fn: Callable[..., T], *args: Any) -> T:
        return await asyncio.get_running_loop().run_in_executor(self.worker, fn, *args)

    def swap(self, ocean: Ocean | None, version: int) -> None:
        old, self.ocean, self.version = self.ocean, ocean, version
        if old is not None:
            old.close()


class Simulation:
    """The live ocean and the archive ocean compute on threads of their own, so that archive
    requests at explicit times never hold up the live loop's next tick."""

    def __init__(self, config: OceanConfig, backend: str = "opencl", device: str | None = None) -> None:
        self.backend, self.device = backend, device
        self.configs = {0: config}  # the last KEPT_VERSIONS, by sea version; set before sea_version is
        self.sea_version = 0
        self.closed = False
        self._live: Lane | None = None
        self._archive: Lane | None = None
        self._changing = asyncio.Lock()  # one sea change at a time, each its own version
        self._cache: OrderedDict[tuple, dict[str, np.ndarray]] = OrderedDict()
        self.stats = {"live_frames": 0, "live_half_frames": 0, "archive_frames": 0, "archive_hits": 0}
        self.computed: dict[str, int] = {}  # "cascade:output" -> live frames that computed it

    @property
    def live(self) -> Ocean | None:
        return None if self._live is None else self._live.ocean

    @property
    def archive(self) -> Ocean | None:
        return None if self._archive is None else self._archive.ocean

    async def open(self) -> None:
        self._live, self._archive = Lane("live"), Lane("archive")
        await self._install(self.config, 0)

    def _lanes(self) -> tuple[Lane, Lane]:
        if self._live is None or self._archive is None:
            raise RuntimeError("the simulation is not open")
        return self._live, self._archive

    async def call(self, fn: Callable[..., T], *args: Any) -> T:
        """fn on the live lane's thread."""
        return await self._lanes()[0].call(fn, *args)

    async def call_archive(self, fn: Callable[..., T], *args: Any) -> T:
        return await self._lanes()[1].call(fn, *args)

    async def close(self) -> None:
        if self._live is not None and self._archive is not None:
            for lane in (self._live, self._archive):
                await lane.call(lane.swap, None, self.sea_version)
                lane.worker.shutdown(wait=True)
            self._cache.clear()
            self._live = self._archive = None
        self.closed = True

    async def replace_sea(self, sea: SeaState, version: int | None = None,
                          built: tuple[Ocean, Ocean] | None = None) -> None:
        """The next sea version, or the one given (a follower numbers its seas as its leader does);
        built: the oceans that build_sea made for this sea."""
        async with self._changing:
            await self._install(OceanConfig(sea, self.config.ocean),
                                self.sea_version + 1 if version is None else version, built)

    async def build_sea(self, sea: SeaState) -> tuple[Ocean, Ocean]:
        """The oceans of a sea, ahead of its change (a follower builds while its leader does)."""
        return await self._build_both(OceanConfig(sea, self.config.ocean))

    async def discard(self, built: tuple[Ocean, Ocean]) -> None:
        for lane, ocean in zip(self._lanes(), built):
            await lane.call(ocean.close)

    async def _install(self, config: OceanConfig, version: int, built: tuple[Ocean, Ocean] | None = None) -> None:
        """The archive lane takes the new sea first; the live lane's swap bumps sea_version on its own
        thread, so that every live frame after it carries the new version, and none before it."""
        live, archive = self._lanes()
        new_live, new_archive = built or await self._build_both(config)
        await archive.call(self._swap_archive, new_archive, version)
        self.configs[version] = config
        while len(self.configs) > KEPT_VERSIONS:
            del self.configs[min(self.configs)]
        await live.call(self._swap_live, new_live, version)

    async def _build_both(self, config: OceanConfig) -> tuple[Ocean, Ocean]:
        """A new ocean on each lane, or none at all when the engine refuses the sea on either. Their
        one plan is built first, on the archive lane, while the live lane still ticks: two builds at
        once would each build it."""
        lanes = self._lanes()
        await lanes[1].call(shared_plan, config.sea, config.ocean)
        built = await asyncio.gather(*(lane.call(self._build, config) for lane in lanes), return_exceptions=True)
        failed = next((b for b in built if isinstance(b, BaseException)), None)
        if failed is not None:
            for lane, ocean in zip(lanes, built):
                if isinstance(ocean, Ocean):
                    await lane.call(ocean.close)
            raise failed
        return built[0], built[1]  # type: ignore[return-value]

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
        live = self.live
        if live is None:
            raise RuntimeError("the simulation is not open")
        return live

    def engine_identity(self) -> dict[str, str]:
        """What, besides the config, decides a tile's bits."""
        backend = self.ocean().backend
        return {"backend": backend.name, "device": backend.identity(), "whitecap": whitecap.__version__}

    # Everything below runs on a lane's thread.

    def _build(self, config: OceanConfig) -> Ocean:
        return Ocean.from_settings(config.sea, config.ocean, backend=self.backend, device=self.device)

    def _swap_archive(self, ocean: Ocean, version: int) -> None:
        self._lanes()[1].swap(ocean, version)
        self._cache.clear()

    def _swap_live(self, ocean: Ocean, version: int) -> None:
        self._lanes()[0].swap(ocean, version)
        self.sea_version = version

    def compute_live(self, t: float, demand: Demand, index: int, half: bool = False) -> Frame:
        """The live frame: float32, or half floats made by the engine where every consumer takes those."""
        lane = self._lanes()[0]
        ocean = lane.ocean
        assert ocean is not None
        frame = ocean.compute(t, demand, index=index, dtype=np.float16 if half else np.float32)
        self.stats["live_frames"] += 1
        self.stats["live_half_frames"] += half
        for c, outs in demand.items():
            for name in outs:
                key = f"{c}:{name}"
                self.computed[key] = self.computed.get(key, 0) + 1
        return dataclasses.replace(frame, sea_version=lane.version)

    def compute_at(self, t: float, demand: Demand) -> Frame:
        """Outputs at an explicit time; each cascade computes exactly its outputs (cached)."""
        lane = self._lanes()[1]
        ocean = lane.ocean
        if ocean is None:
            raise RuntimeError("the simulation is not open")
        keys = {c: (lane.version, float(t), c, tuple(sorted(outputs))) for c, outputs in demand.items()}
        missing = {cascade: outputs for cascade, outputs in demand.items() if keys[cascade] not in self._cache}
        self.stats["archive_hits"] += len(demand) - len(missing)
        if missing:
            computed = ocean.compute(t, missing, index=-1, dtype=np.float32)
            for cascade in missing:
                self._cache[keys[cascade]] = computed.cascade(cascade)
            self.stats["archive_frames"] += len(missing)
        fields = {}
        for cascade, key in keys.items():
            self._cache.move_to_end(key)
            fields[cascade] = self._cache[key]
        while len(self._cache) > ARCHIVE_CACHE:
            self._cache.popitem(last=False)
        return Frame(float(t), -1, fields, ocean.patches, lane.version)
