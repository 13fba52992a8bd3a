"""The OpenCL oceans a bench run times, shared by the output sets of one (device, N, cascades): a
spectrum plan of 2048^2 takes seconds to build, so each is built once per normals method."""

import gc

from whitecap.bench.references import settings_at
from whitecap.config import OceanConfig
from whitecap.ocean import Ocean
from whitecap.opencl import OpenCLBackend


def open_ocean(config: OceanConfig, device: str, size: int, cascades: int, normals: str,
               profiling: bool = False, strategy: str | None = None) -> Ocean:
    settings = settings_at(config, size, cascades, normals)
    if not profiling and strategy is None:
        return Ocean.from_settings(config.sea, settings, device=device)
    # Ocean has no profiling or FFT-strategy switch: build it on the float64 backend (cheap to make),
    # then swap in an OpenCL backend with them.
    ocean = Ocean.from_settings(config.sea, settings, backend="reference")
    ocean.backend = OpenCLBackend(ocean.plan, device, profiling=profiling, strategy=strategy)
    return ocean


class Oceans:
    """Oceans of the current (device, N, cascades), one per normals method; asking for another group
    closes the previous one's."""

    def __init__(self, config: OceanConfig, profiling: bool = False) -> None:
        self.config, self.profiling = config, profiling
        self._group: tuple[str, int, int] | None = None
        self._oceans: dict[tuple[str, str | None], Ocean] = {}

    def get(self, device: str, size: int, cascades: int, normals: str, strategy: str | None = None) -> Ocean:
        if self._group != (device, size, cascades):
            self.close()
            self._group = (device, size, cascades)
        key = (normals, strategy)
        if key not in self._oceans:
            self._oceans[key] = open_ocean(self.config, device, size, cascades, normals, self.profiling, strategy)
        return self._oceans[key]

    def close(self) -> None:
        for ocean in self._oceans.values():
            ocean.close()
        self._oceans.clear()
        gc.collect()

    def __enter__(self) -> "Oceans":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
