"""The configurations one bench run times: whitecap on each OpenCL device and on the float64
reference, across N, cascades, outputs and normals method, and the peers at each N."""

from dataclasses import dataclass

from whitecap.settings import OUTPUTS

OUTPUT_SETS: dict[str, tuple[str, ...]] = {
    "height": ("height",),
    "height+displacement": ("height", "displacement"),
    "frame": ("height", "displacement", "normal", "jacobian"),  # the full frame the speed targets time
    "all": OUTPUTS,  # the frame and foam
}
NORMALS = ("finite-difference", "spectral")
SIZES = (128, 256, 512, 1024, 2048)
WHITECAP, REFERENCE = "whitecap", "whitecap float64"
# whitecap with the work-group FFT (the GPU strategy, and the CPU one before the lanes FFT) beside the
# default, for the full frame and height-only at one cascade
WHITECAP_GROUPS = "whitecap groups-FFT"
GROUPS_OUTPUTS = ("height", "frame")


def normals_label(normals: str | None) -> str:
    return {"finite-difference": "fd", "spectral": "spectral", None: "-"}[normals]


def uses_normals(outputs: str) -> bool:
    return any(name in OUTPUT_SETS[outputs] for name in ("normal", "jacobian", "foam"))


@dataclass(frozen=True)
class Case:
    implementation: str  # WHITECAP, WHITECAP_GROUPS, REFERENCE or a peer's name
    device: str  # an OpenCL device index ("0:0") or "cpu"
    size: int
    cascades: int
    outputs: str  # a key of OUTPUT_SETS
    normals: str | None  # None where the outputs do not depend on it

    @property
    def label(self) -> str:
        return (f"{self.implementation} {self.device} N={self.size} c={self.cascades} {self.outputs} "
                f"{normals_label(self.normals)}")


@dataclass(frozen=True)
class Grid:
    sizes: tuple[int, ...] = SIZES
    cascades: tuple[int, ...] = (1, 3)
    outputs: tuple[str, ...] = tuple(OUTPUT_SETS)
    normals: tuple[str, ...] = NORMALS
    devices: tuple[str, ...] = ()  # OpenCL device indices
    reference: bool = True  # time the float64 backend too (one cascade, no foam: its history is costly)
    peers: bool = True
    groups: bool = True  # also time WHITECAP_GROUPS

    def cases(self, size: int) -> list[Case]:
        """Every whitecap case of one N: the OpenCL devices, then the float64 backend."""
        cases = [
            Case(WHITECAP, device, size, cascades, outputs, normals)
            for device in self.devices
            for cascades in self.cascades
            for outputs, normals in self._output_normals()
        ]
        if self.groups:
            cases += [
                Case(WHITECAP_GROUPS, device, size, 1, outputs, normals)
                for device in self.devices
                for outputs, normals in self._output_normals()
                if outputs in GROUPS_OUTPUTS and normals in (None, "finite-difference")
            ]
        if self.reference:
            cases += [
                Case(REFERENCE, "cpu", size, 1, outputs, normals)
                for outputs, normals in self._output_normals() if "foam" not in OUTPUT_SETS[outputs]
            ]
        return cases

    def _output_normals(self) -> list[tuple[str, str | None]]:
        return [(o, n) for o in self.outputs for n in (self.normals if uses_normals(o) else (None,))]


QUICK_SIZES = (256, 512)
QUICK_OUTPUTS = ("height", "frame")


def quick_grid(devices: tuple[str, ...]) -> Grid:
    """Under a minute on two cores: the speed targets at 256 and 512 (one cascade and three), both normals,
    the peers."""
    return Grid(QUICK_SIZES, (1, 3), QUICK_OUTPUTS, NORMALS, devices, reference=False)
