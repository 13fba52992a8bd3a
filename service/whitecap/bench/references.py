"""Float64 reference frames for the bench, each computed once per run and dropped when no longer needed."""

from whitecap.config import OceanConfig
from whitecap.ocean import Frame, Ocean
from whitecap.settings import OceanSettings

Key = tuple[int, str, int, tuple[str, ...]]  # size, normals, cascades, outputs
ERROR_OUTPUTS = ("height", "normal", "jacobian")  # what the error measures read


def settings_at(config: OceanConfig, size: int, cascades: int, normals: str) -> OceanSettings:
    return OceanSettings(**{**config.ocean.model_dump(), "size": size, "cascades": cascades, "normals": normals})


def config_at(config: OceanConfig, size: int, cascades: int) -> OceanConfig:
    """The run's sea and ocean on another grid (its own normals)."""
    return OceanConfig(config.sea, settings_at(config, size, cascades, config.ocean.normals))


class References:
    """Reference oceans and their frame at one time t, keyed by (size, normals, cascades, outputs)."""

    def __init__(self, config: OceanConfig, t: float) -> None:
        self.config, self.t = config, t
        self._oceans: dict[tuple[int, str, int], Ocean] = {}
        self._frames: dict[Key, Frame] = {}

    def ocean(self, size: int, normals: str, cascades: int) -> Ocean:
        key = (size, normals, cascades)
        if key not in self._oceans:
            settings = settings_at(self.config, size, cascades, normals)
            self._oceans[key] = Ocean.from_settings(self.config.sea, settings, backend="reference")
        return self._oceans[key]

    def frame(self, size: int, normals: str, cascades: int, outputs: tuple[str, ...]) -> Frame:
        key = (size, normals, cascades, tuple(sorted(outputs)))
        if key not in self._frames:
            self._frames[key] = self.ocean(size, normals, cascades).frame(self.t, outputs)
        return self._frames[key]

    def truth(self, size: int) -> Frame:
        """The resolution reference of a one-cascade N: 2N, spectral normals."""
        return self.frame(2 * size, "spectral", 1, ERROR_OUTPUTS)

    def drop_below(self, size: int) -> None:
        """Forget everything of grids smaller than size (the run goes up in N)."""
        self._oceans = {k: v for k, v in self._oceans.items() if k[0] >= size}
        self._frames = {k: v for k, v in self._frames.items() if k[0] >= size}
