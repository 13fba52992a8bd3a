"""The OpenCL host runtime: device choice, context and queue, program builds and their cache."""

import math
import os
import threading
import warnings
import weakref
from dataclasses import dataclass
from functools import cached_property
from importlib import resources
from pathlib import Path

import numpy as np
import pyopencl as cl

from whitecap.drivers import PROBE_SOURCE, refusal, register_environment_drivers
from whitecap.errors import KernelBuildError, NoDeviceError

register_environment_drivers()  # before the ICD loader's first platform query
# pyopencl reads this unguarded where its kernel cache fails (a KeyError in place of its own fallback:
# a warning and a build from source)
os.environ.setdefault("PYOPENCL_CACHE_FAILURE_FATAL", "")

KINDS = ("gpu", "cpu", "other")  # the default's order of preference
PREFERRED_CPU_PLATFORM = "Portable Computing Language"  # PoCL, where another CPU driver is there too
HOST_MEMORY_KEPT = 6  # free output blocks kept per size for reuse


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

    @property
    def driver(self) -> str:
        return f"{self.platform} {self.device.driver_version}"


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


def usable_devices(found: list[DeviceInfo] | None = None) -> list[DeviceInfo]:
    """The devices with fp64 whose compiler builds a kernel, in the default's order of preference."""
    return [d for d in _preferred(list_devices() if found is None else found) if compiler_refusal(d) is None]


def _preferred(found: list[DeviceInfo]) -> list[DeviceInfo]:
    """Those with fp64, GPUs first, then CPUs (PoCL before another driver), then the rest."""
    return sorted((d for d in found if d.fp64), key=lambda d: (KINDS.index(d.kind), d.platform != PREFERRED_CPU_PLATFORM))


def choose_device(spec: str | None = None) -> tuple[DeviceInfo, str]:
    """The device to use and why. spec (or WHITECAP_DEVICE): "P:D", "gpu", "cpu" or part of a name; of
    several it matches, the first usable in the default's order. Only the devices tried are probed."""
    spec = spec or os.environ.get("WHITECAP_DEVICE") or None
    found = list_devices()
    if not found:
        raise NoDeviceError(
            "no OpenCL device found: install an OpenCL driver, e.g. `pip install pocl-binary-distribution`"
        )
    if spec is None:
        chosen = _first_usable(found)
        if chosen is None:
            raise NoDeviceError(_none_usable(found))
        return chosen, f"default: the first {chosen.kind} device with fp64"
    wanted = spec.strip().lower()
    matching = [d for d in found
                if wanted in (d.index, d.kind) or wanted in d.name.lower() or wanted in d.platform.lower()]
    if not matching:
        labels = "; ".join(d.label for d in found)
        raise NoDeviceError(f"device={spec!r} matches no OpenCL device; found: {labels}")
    if not any(d.fp64 for d in matching):
        raise NoDeviceError(_no_fp64(matching))
    chosen = _first_usable(matching)
    if chosen is None:
        raise NoDeviceError(f"device={spec!r} matches no device whose compiler builds whitecap's kernels: "
                            f"{_refusals(matching)}")
    return chosen, f"chosen by device={spec!r}"


def _first_usable(found: list[DeviceInfo]) -> DeviceInfo | None:
    """The first in the default's order whose compiler builds; those after it are not probed."""
    return next((d for d in _preferred(found) if compiler_refusal(d) is None), None)


def _refusals(found: list[DeviceInfo]) -> str:
    return "; ".join(f"{d.label}: {compiler_refusal(d)}" for d in _preferred(found))


_REFUSALS: dict[str, str | None] = {}
_PROBING = threading.Lock()  # apart from the devices' build locks: a probe never waits on a frame's build


def compiler_refusal(info: DeviceInfo) -> str | None:
    """Why the device's compiler cannot build whitecap's kernels (one line), or None where it can: a
    one-line fp64 kernel, built once per device for the process."""
    if info.index in _REFUSALS:
        return _REFUSALS[info.index]
    with _PROBING:
        if info.index not in _REFUSALS:
            try:
                build_source(_device_context(info).context, PROBE_SOURCE, [])
                _REFUSALS[info.index] = None
            except cl.Error as error:  # a context it cannot open, or a build it refuses
                _REFUSALS[info.index] = refusal(str(error), info.driver)
        return _REFUSALS[info.index]


def device_line(info: DeviceInfo, probe: bool = True) -> str:
    """The device's label, and why it is passed over where it is; without probe, only a refusal already
    known (a request that must not wait on a build: the service's /v1/info)."""
    if not info.fp64:
        refused: str | None = "no fp64"
    else:
        refused = compiler_refusal(info) if probe else _REFUSALS.get(info.index)
    return info.label if refused is None else f"{info.label}: not usable: {refused}"


def _none_usable(found: list[DeviceInfo]) -> str:
    if not any(d.fp64 for d in found):
        return _no_fp64(found)
    return f"no OpenCL device here builds whitecap's kernels: {_refusals(found)}"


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


def build_program(info: DeviceInfo, sources: tuple[str, ...], defines: dict[str, int]) -> cl.Program:
    """The program built from the kernel files (joined; each also builds alone) with the defines, once per
    device for the process."""
    shared = _device_context(info)
    key = (sources, tuple(sorted(defines.items())))
    with shared.lock:
        if key not in shared.programs:
            shared.programs[key] = _build(shared.context, sources, defines)
        return shared.programs[key]


def _build(context: cl.Context, sources: tuple[str, ...], defines: dict[str, int]) -> cl.Program:
    folder = kernel_dir()
    source = "\n".join((folder / name).read_text() for name in sources)
    options = [f"-I{folder}", *(f"-D{k}={v}" for k, v in sorted(defines.items()))]
    try:
        return build_source(context, source, options)
    except cl.RuntimeError as error:
        raise KernelBuildError(sources, options, str(error)) from None


def build_source(context: cl.Context, source: str, options: list[str]) -> cl.Program:
    """A build through the kernel cache. A build that succeeds says nothing: some compilers log their
    progress and vectoriser remarks on success, which pyopencl would raise as a CompilerWarning."""
    cache = cache_dir()
    cache.mkdir(parents=True, exist_ok=True)
    with _QUIET, warnings.catch_warnings():
        warnings.simplefilter("ignore", cl.CompilerWarning)
        # another process writing the same entry meanwhile: pyopencl drops it and builds anew
        warnings.filterwarnings("ignore", "PyOpenCL encountered an invalid info file", UserWarning)
        return cl.Program(context, source).build(options=options, cache_dir=str(cache))


_QUIET = threading.Lock()  # the warnings filters are the process's: one build changes them at a time


class HostMemory:
    """Aligned host blocks lent to the arrays a frame returns. Each loan is a fresh memoryview over a block,
    the base of every array made from it (views of views included); the block comes back for reuse when
    the last of them is gone (weakref.finalize on the loan), never while one is alive. Reuse spares a fresh
    allocation's page faults and zeroing."""

    def __init__(self, align: int, kept: int = HOST_MEMORY_KEPT) -> None:
        self.align, self.kept = align, kept
        self._free: dict[int, list[np.ndarray]] = {}  # nbytes: blocks no array holds

    def lend(self, shape: tuple[int, ...], dtype: type) -> np.ndarray:
        nbytes = np.dtype(dtype).itemsize * math.prod(shape)
        free = self._free.setdefault(nbytes, [])
        try:
            block = free.pop()
        except IndexError:
            block = np.empty(nbytes + self.align, np.uint8)
        start = -block.ctypes.data % self.align
        array = np.frombuffer(memoryview(block)[start:start + nbytes], dtype)
        loan = array.base  # numpy's own memoryview, under every array made from this one
        weakref.finalize(loan, self._give_back, nbytes, block).atexit = False
        return array.reshape(shape)

    def _give_back(self, nbytes: int, block: np.ndarray) -> None:
        free = self._free.setdefault(nbytes, [])
        if len(free) < self.kept:
            free.append(block)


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
        self.host_memory = HostMemory(max(info.device.mem_base_addr_align // 8, 64))

    def record(self, stage: str, event: cl.Event) -> cl.Event:
        """Keeps a command's event for per-stage timing (whitecap bench --profile); a no-op unless profiling."""
        if self.profiling:
            self.events.append((stage, event))
        return event

    def upload(self, array: np.ndarray) -> cl.Buffer:
        flags = cl.mem_flags.READ_ONLY | cl.mem_flags.COPY_HOST_PTR
        return cl.Buffer(self.context, flags, hostbuf=np.ascontiguousarray(array))

    @cached_property
    def shares_host_memory(self) -> bool:
        """Whether kernels can write straight into host arrays (a CPU device: no copy back)."""
        return bool(self.info.device.host_unified_memory)

    def host_output(self, shape: tuple[int, ...], dtype: type) -> np.ndarray:
        """A host array, aligned for the device, for kernels to write through host_buffer; read it after
        mapped_for_reading. Its memory is lent by host_memory."""
        return self.host_memory.lend(shape, dtype)

    def host_buffer(self, array: np.ndarray) -> cl.Buffer:
        """A buffer over a host_output array's memory (or a contiguous part of it)."""
        return cl.Buffer(self.context, cl.mem_flags.WRITE_ONLY | cl.mem_flags.USE_HOST_PTR, hostbuf=array)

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
