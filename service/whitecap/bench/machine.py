"""What ran the bench: CPU, OpenCL devices, library versions and the date, for every output file."""

import datetime
import os
import platform
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path

from whitecap.backend import opencl_identity
from whitecap.runtime import DeviceInfo

LIBRARIES = ("whitecap", "numpy", "pyopencl", "pocl-binary-distribution", "pyfftw", "pyvkfft", "matplotlib", "bpy")


@dataclass(frozen=True)
class Machine:
    cpu: str
    cores: int
    devices: tuple[str, ...]  # OpenCL device labels with driver versions
    versions: tuple[tuple[str, str], ...]
    date: str  # UTC, ISO 8601

    def lines(self) -> list[str]:
        return [
            f"CPU: {self.cpu}, {self.cores} cores",
            *(f"OpenCL: {d}" for d in self.devices or ("none",)),
            "versions: " + ", ".join(f"{name} {version}" for name, version in self.versions),
            f"date: {self.date}",
        ]

    def short_lines(self) -> list[str]:
        """The terminal's: what ran it and when (library versions are in the files)."""
        return [f"CPU: {self.cpu}, {self.cores} cores; {self.date}",
                *(f"OpenCL: {d}" for d in self.devices or ("none",))]


def cpu_name() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def _version(name: str) -> str | None:
    try:
        return metadata.version(name)
    except metadata.PackageNotFoundError:
        return None


def describe(devices: list[DeviceInfo]) -> Machine:
    versions = [("python", platform.python_version())]
    versions += [(name, v) for name in LIBRARIES if (v := _version(name))]
    labels = tuple(opencl_identity(d.label, d.device.driver_version) for d in devices)
    now = datetime.datetime.now(datetime.timezone.utc).replace(microsecond=0).isoformat()
    return Machine(cpu_name(), os.cpu_count() or 1, labels, tuple(versions), now)
