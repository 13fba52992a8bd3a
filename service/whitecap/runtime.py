"""The OpenCL host runtime: device choice, context and queue, program builds and their cache."""

import math
import os
import sys
import threading
from dataclasses import dataclass
from functools import cached_property
from importlib import resources
from pathlib import Path

import numpy as np
import pyopencl as cl

_STAGES = ("normals.cl", "foam.cl", "surface.cl")
# The sources of each FFT strategy's program (whitecap.opencl.fft_strategy).
PROGRAM_SOURCES = {"groups": ("evolve.cl", "fft_groups.cl", *_STAGES), "lanes": ("evolve.cl", "fft_lanes.cl", *_STAGES)}
HOST_MEMORY_KEPT = 6  # recycled output blocks per size
KERNEL_SOURCES = tuple(dict.fromkeys(name for sources in PROGRAM_SOURCES.values() for name in sources))


class NoDeviceError(RuntimeError):
    pass


class KernelBuildError(RuntimeError):
    def __init__(self, files: tuple[str, ...], options: list[str], log: str) -> None:
        super().__init__(f"building {', '.join(files)} with {' '.join(options)} failed:\n{log}")
        self.files, self.options, self.log = files, options, log


def kernel_dir() -> Path:
    """The folder of the installed .cl sources and headers (package data of whitecap.kernels)."""
    return Path(str(resources.files("whitecap.kernels")))


def cache_dir() -> Path:
    if "WHITECAP_CACHE_DIR" in os.environ:
        return Path(os.environ["WHITECAP_CACHE_DIR"])
    base = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache"))
    return base / "whitecap" / "kernels"


@dataclass(frozen=True)
class DeviceInfo:
    index: str  # "platform:device"
    platform: str
    name: str
    kind: str  # "gpu" | "cpu" | "other"
    fp64: bool
    device: cl.Device

    @property
    def label(self) -> str:
        return f"{self.index} {self.name} ({self.platform}, {self.kind}{', fp64' if self.fp64 else ''})"


def _kind(device: cl.Device) -> str:
    if device.type & cl.device_type.GPU:
        return "gpu"
    return "cpu" if device.type & cl.device_type.CPU else "other"


def list_devices() -> list[DeviceInfo]:
    try:
        platforms = cl.get_platforms()
    except cl.Error:
        return []
    found = []
    for p, platform in enumerate(platforms):
        try:
            devices = platform.get_devices()
        except cl.Error:
            continue
        for d, device in enumerate(devices):
            fp64 = bool(device.double_fp_config) or "cl_khr_fp64" in device.extensions
            found.append(DeviceInfo(f"{p}:{d}", platform.name, device.name.strip(), _kind(device), fp64, device))
    return found


def choose_device(spec: str | None = None) -> tuple[DeviceInfo, str]:
    """The device to use and why. spec (or WHITECAP_DEVICE): "P:D", "gpu", "cpu" or part of a name."""
    spec = spec or os.environ.get("WHITECAP_DEVICE") or None
    found = list_devices()
    if not found:
        raise NoDeviceError(
            "no OpenCL device found: install an OpenCL driver, e.g. `pip install pocl-binary-distribution`"
        )
    usable = [d for d in found if d.fp64]
    if spec is None:
        for kind in ("gpu", "cpu", "other"):
            for d in usable:
                if d.kind == kind:
                    return d, f"default: the first {kind} device with fp64"
        raise NoDeviceError(_no_fp64(found))
    wanted = spec.strip().lower()
    for d in found:
        if wanted in (d.index, d.kind) or wanted in d.name.lower() or wanted in d.platform.lower():
            if not d.fp64:
                raise NoDeviceError(_no_fp64([d]))
            return d, f"chosen by device={spec!r}"
    labels = "; ".join(d.label for d in found)
    raise NoDeviceError(f"device={spec!r} matches no OpenCL device; found: {labels}")


def _no_fp64(devices: list[DeviceInfo]) -> str:
    labels = "; ".join(d.label for d in devices)
    return f"whitecap needs an OpenCL device with fp64 for the double-precision wave phase; found: {labels}"


@dataclass
class _DeviceContext:
    """What every engine on one device shares: the context and the programs built in it."""

    context: cl.Context
    programs: dict[tuple, cl.Program]
    lock: threading.Lock


_CONTEXTS: dict[str, _DeviceContext] = {}
_CONTEXTS_LOCK = threading.Lock()


def _device_context(info: DeviceInfo) -> _DeviceContext:
    """One context per device for the process: a context costs native memory that its release does not
    give back, and an engine opens one per sea change in the service."""
    with _CONTEXTS_LOCK:
        if info.index not in _CONTEXTS:
            _CONTEXTS[info.index] = _DeviceContext(cl.Context([info.device]), {}, threading.Lock())
        return _CONTEXTS[info.index]


class Runtime:
    """One in-order queue of its own on one device, in the device's shared context, with its built programs."""

    def __init__(self, info: DeviceInfo, profiling: bool = False) -> None:
        self.info = info
        self._shared = _device_context(info)
        self.context = self._shared.context
        properties = cl.command_queue_properties.PROFILING_ENABLE if profiling else 0
        self.queue = cl.CommandQueue(self.context, properties=properties)
        self.profiling = profiling
        self.events: list[tuple[str, cl.Event]] = []  # (stage, event) of each command, when profiling
        self._host_memory: dict[int, list[np.ndarray]] = {}  # nbytes: blocks host_output may recycle

    def record(self, stage: str, event: cl.Event) -> cl.Event:
        """Keeps a command's event for per-stage timing (whitecap bench --profile); a no-op unless profiling."""
        if self.profiling:
            self.events.append((stage, event))
        return event

    def program(self, sources: tuple[str, ...], defines: dict[str, int]) -> cl.Program:
        """The program built from the sources with the defines, once per device for the process."""
        key = (sources, tuple(sorted(defines.items())))
        with self._shared.lock:
            if key not in self._shared.programs:
                self._shared.programs[key] = self._build(sources, defines)
            return self._shared.programs[key]

    def _build(self, sources: tuple[str, ...], defines: dict[str, int]) -> cl.Program:
        folder = kernel_dir()
        source = "\n".join((folder / name).read_text() for name in sources)
        options = [f"-I{folder}", *(f"-D{k}={v}" for k, v in sorted(defines.items()))]
        cache = cache_dir()
        cache.mkdir(parents=True, exist_ok=True)
        try:
            return cl.Program(self.context, source).build(options=options, cache_dir=str(cache))
        except cl.RuntimeError as error:
            raise KernelBuildError(sources, options, str(error)) from None

    def upload(self, array: np.ndarray) -> cl.Buffer:
        flags = cl.mem_flags.READ_ONLY | cl.mem_flags.COPY_HOST_PTR
        return cl.Buffer(self.context, flags, hostbuf=np.ascontiguousarray(array))

    @cached_property
    def shares_host_memory(self) -> bool:
        """Whether kernels can write straight into host arrays (a CPU device: no copy back)."""
        return bool(self.info.device.host_unified_memory)

    def host_output(self, shape: tuple[int, ...], dtype: type) -> tuple[np.ndarray, cl.Buffer]:
        """A host array, aligned for the device, and a buffer over its memory for a kernel to write;
        read it after mapped_for_reading. The memory is recycled from an earlier output once nothing
        holds any array over it any more (a fresh allocation would cost page faults and zeroing)."""
        align = max(self.info.device.mem_base_addr_align // 8, 64)
        nbytes = np.dtype(dtype).itemsize * math.prod(shape)
        raw = self._unused_host_memory(nbytes + align)
        start = -raw.ctypes.data % align
        array = raw[start:start + nbytes].view(dtype).reshape(shape)
        flags = cl.mem_flags.WRITE_ONLY | cl.mem_flags.USE_HOST_PTR
        return array, cl.Buffer(self.context, flags, hostbuf=array)

    def _unused_host_memory(self, nbytes: int) -> np.ndarray:
        pool = self._host_memory.setdefault(nbytes, [])
        for raw in pool:
            # Every array over raw's memory is a view whose base is raw; held only by the pool's list
            # and by this call's argument, raw has none left.
            if sys.getrefcount(raw) == 3:
                return raw
        raw = np.empty(nbytes, np.uint8)
        if len(pool) < HOST_MEMORY_KEPT:
            pool.append(raw)
        return raw

    def mapped_for_reading(self, buffer: cl.Buffer, array: np.ndarray) -> cl.Event:
        """Makes a host_output buffer's writes visible in its array (zero-copy where the driver allows)."""
        mapped, event = cl.enqueue_map_buffer(self.queue, buffer, cl.map_flags.READ, 0, array.shape, array.dtype,
                                              is_blocking=False)
        mapped.base.release(self.queue)
        return event

    def zeros(self, nbytes: int) -> cl.Buffer:
        buffer = cl.Buffer(self.context, cl.mem_flags.READ_WRITE, max(nbytes, 4))
        cl.enqueue_fill_buffer(self.queue, buffer, np.uint8(0), 0, max(nbytes, 4))
        return buffer

    @cached_property
    def driver(self) -> str:
        return self.info.device.driver_version
