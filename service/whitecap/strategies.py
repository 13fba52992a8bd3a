"""The FFT strategies of the OpenCL engine, each one object: its kernel sources and -D defines, the layout
of h0 and omega its first pass reads, its launch geometry and typed arguments, and whether it fits a
device (from the local memory its built kernels report). choose_strategy is the one place a strategy is
chosen: by request, by WHITECAP_FFT, else the device's first that fits.

"groups" (fft_groups.cl): a work-group per line in local memory, the shape a GPU wants. "lanes"
(fft_lanes.cl): one work-item per WC_LANES lines with a line in each vector lane, for CPUs, where PoCL
runs a work-group's items one after another and vectorises explicit vector types far better than
work-item loops."""

import dataclasses
import functools
import os
from dataclasses import dataclass
from functools import cached_property
from typing import ClassVar

import numpy as np
import pyopencl as cl

from whitecap.errors import WhitecapError
from whitecap.fields import PAIRS
from whitecap.runtime import DeviceInfo, build_program
from whitecap.schema import kernel_defines

STAGE_SOURCES = ("foam.cl", "surface.cl")  # the passes after the FFT, the same for every strategy
WORK_GROUP = 256  # the groups strategy's work-items per line, at most
LANES = 8  # lines per work-item of the lanes strategy: float8, a 32-byte AVX register
STREAM_FROM = 1024  # the lanes strategy's N from which its stores of the spectrum and the outputs bypass the caches
ENV = "WHITECAP_FFT"


@dataclass(frozen=True)
class KernelArgs:
    """A kernel's arguments, fields in the kernel's order and named as its parameters; numpy scalar fields
    are coerced to their declared type."""

    def __post_init__(self) -> None:
        for name, kind in self.coerced():
            object.__setattr__(self, name, kind(getattr(self, name)))

    @classmethod
    @functools.cache
    def names(cls) -> tuple[str, ...]:
        return tuple(f.name for f in dataclasses.fields(cls))

    @classmethod
    @functools.cache
    def coerced(cls) -> tuple[tuple[str, type], ...]:
        return tuple((f.name, f.type) for f in dataclasses.fields(cls)
                     if isinstance(f.type, type) and issubclass(f.type, np.generic))

    @classmethod
    @functools.cache
    def scalar_dtypes(cls) -> tuple[np.dtype | None, ...]:
        """Each argument's scalar type (a numpy scalar type or a pyopencl.cltypes vector), None for a buffer."""
        return tuple(np.dtype(f.type) if isinstance(f.type, np.dtype) or (isinstance(f.type, type) and
                                                                          issubclass(f.type, np.generic))
                     else None for f in dataclasses.fields(cls))

    def values(self) -> tuple:
        return tuple(getattr(self, name) for name in self.names())


def typed_kernel(program: cl.Program, name: str, args: type[KernelArgs]) -> cl.Kernel:
    """The kernel with its scalar argument types declared, so that setting its arguments packs them
    directly (pyopencl's untyped path takes microseconds per scalar)."""
    kernel = cl.Kernel(program, name)
    kernel.set_scalar_arg_dtypes(args.scalar_dtypes())
    return kernel


@dataclass(frozen=True)
class Geometry:
    global_size: tuple[int, ...]
    local_size: tuple[int, ...] | None = None


def launch(queue: cl.CommandQueue, kernel: cl.Kernel, geometry: Geometry, args: KernelArgs) -> cl.Event:
    kernel.set_args(*args.values())
    return cl.enqueue_nd_range_kernel(queue, kernel, geometry.global_size, geometry.local_size)


@dataclass(frozen=True)
class Spectrum:
    """What a first pass reads: every cascade's h0 and omega (the strategy's layout), the cascade grids."""

    h0: cl.Buffer
    omega: cl.Buffer
    grids: cl.Buffer


@dataclass(frozen=True)
class EvolveArgs(KernelArgs):
    """Either strategy's first pass: evolve, pack and transform into the spectrum."""

    h0: cl.Buffer
    omega: cl.Buffer
    t: np.float64
    grids: cl.Buffer
    first: np.int32
    planes_count: np.int32
    weights: cl.Buffer
    twiddle: cl.Buffer
    spectrum: cl.Buffer


@dataclass(frozen=True)
class LanesColumnsArgs(EvolveArgs):
    hermitian: np.int32  # bit p: plane p is Hermitian


@dataclass(frozen=True)
class LanesRowsArgs(KernelArgs):
    spectrum: cl.Buffer
    grids: cl.Buffer
    first: np.int32
    hermitian: np.int32
    twiddle: cl.Buffer
    fields: cl.Buffer


@dataclass(frozen=True)
class LanesHeightArgs(KernelArgs):
    spectrum: cl.Buffer
    grids: cl.Buffer
    first: np.int32
    twiddle: cl.Buffer
    height: cl.Buffer
    as_half: np.int32


@dataclass(frozen=True)
class GroupsColumnsArgs(KernelArgs):
    spectrum: cl.Buffer
    grids: cl.Buffer
    first: np.int32
    planes_count: np.int32
    twiddle: cl.Buffer
    fields: cl.Buffer


@dataclass(frozen=True)
class Transform:
    """One FFT of `planes` packed planes of cascades first ... first + count - 1 (weights_g: their weights,
    hermitian: bit p where plane p holds one real field) from the spectrum through partial_g (the first
    pass's output) into fields_g, or, with height, straight into that output buffer (float16 when half)."""

    spectrum: Spectrum
    t: float
    first: int
    count: int
    planes: int
    hermitian: int
    weights_g: cl.Buffer
    partial_g: cl.Buffer
    fields_g: cl.Buffer
    height: cl.Buffer | None = None
    half: bool = False


def lane_blocks(values: np.ndarray, lanes: int) -> np.ndarray:
    """(N, N, ...) over (ky, kx) as the lanes strategy reads it: (N / lanes, N, ..., lanes), block g
    holding columns g lanes ... (g + 1) lanes - 1 for every row, lanes last (fft_lanes.cl)."""
    n = values.shape[0]
    grouped = values.reshape(n, n // lanes, lanes, *values.shape[2:])  # (ky, g, l, ...)
    return np.ascontiguousarray(np.moveaxis(np.moveaxis(grouped, 1, 0), 2, -1))  # (g, ky, ..., l)


def packed_h0(h0: np.ndarray, h0_minus_conj: np.ndarray, lanes: int = 1) -> np.ndarray:
    """(re h0(k), im h0(k), re conj(h0(-k)), im conj(h0(-k))) per k, as float4 (lanes 1), or in
    lane-group blocks (the lanes strategy's vector loads)."""
    packed = np.stack([h0.real, h0.imag, h0_minus_conj.real, h0_minus_conj.imag], axis=-1).astype(np.float32)
    return packed if lanes == 1 else lane_blocks(packed, lanes)


class FFTStrategy:
    """A strategy at one grid size N on one device."""

    name: ClassVar[str]
    source: ClassVar[str]  # the .cl file of its FFT passes
    lanes: ClassVar[int]  # adjacent values per work-item of the stage passes (complex.h's WC_LANES)
    kernel_args: ClassVar[dict[str, type[KernelArgs]]]  # its FFT kernels, each with its arguments' type

    def __init__(self, device: DeviceInfo, size: int) -> None:
        self.device, self.size = device, size

    @property
    def sources(self) -> tuple[str, ...]:
        return (self.source, *STAGE_SOURCES)

    def defines(self) -> dict[str, int]:
        n = self.size
        return {"WC_N": n, "WC_LOG2N": n.bit_length() - 1, "WC_LANES": self.lanes, **kernel_defines()}

    def program(self) -> cl.Program:
        return build_program(self.device, self.sources, self.defines())

    def work_group(self, kernel_name: str) -> int:
        """Work-items per work-group of that kernel's launches."""
        return 1

    def local_memory(self, program: cl.Program | None = None) -> dict[str, int]:
        """Bytes of local memory each FFT kernel needs, as its build reports (CL_KERNEL_LOCAL_MEM_SIZE); none
        of them takes local memory as an argument."""
        program, device = program or self.program(), self.device.device
        return {name: cl.Kernel(program, name).get_work_group_info(cl.kernel_work_group_info.LOCAL_MEM_SIZE, device)
                for name in self.kernel_args}

    def unfit(self) -> str | None:
        """Why the strategy cannot run on the device at this N, or None where it can."""
        try:
            program = self.program()
        except cl.Error as error:  # whitecap.runtime.KernelBuildError is one
            return f"its kernels do not build: {str(error).splitlines()[0]}"
        device = self.device.device
        for name, needed in self.local_memory(program).items():
            kernel = cl.Kernel(program, name)
            if needed > device.local_mem_size:
                return (f"the {self.name} FFT at N={self.size} needs {needed} bytes of local memory ({name}); "
                        f"{self.device.name} has {device.local_mem_size}")
            limit = kernel.get_work_group_info(cl.kernel_work_group_info.WORK_GROUP_SIZE, device)
            if self.work_group(name) > limit:
                return f"the {self.name} FFT at N={self.size} needs work-groups of {self.work_group(name)} ({name})"
        return None

    def layout(self, values: np.ndarray) -> np.ndarray:
        """A per-wave-vector (N, N, ...) table in the order the first pass reads it."""
        return values if self.lanes == 1 else lane_blocks(values, self.lanes)

    def fuses_height(self, outputs: frozenset[str]) -> bool:
        """Whether the last pass writes a height-only frame's output itself."""
        return False

    def bind(self, program: cl.Program) -> "BoundStrategy":
        raise NotImplementedError


class BoundStrategy:
    """A strategy's kernels, this engine's own objects (their arguments are its own)."""

    def __init__(self, strategy: FFTStrategy, program: cl.Program, twiddle_g: cl.Buffer) -> None:
        self.strategy, self.twiddle_g = strategy, twiddle_g
        self.kernels = {name: typed_kernel(program, name, args) for name, args in strategy.kernel_args.items()}

    def enqueue(self, queue: cl.CommandQueue, job: Transform) -> list[tuple[str, cl.Event]]:
        """The passes of one transform, each with its stage name."""
        raise NotImplementedError


class Lanes(FFTStrategy):
    name = "lanes"
    source = "fft_lanes.cl"
    lanes = LANES
    kernel_args = {"inverse_fft_columns_evolved_lanes": LanesColumnsArgs, "inverse_fft_rows_lanes": LanesRowsArgs,
                   "inverse_fft_rows_to_height_lanes": LanesHeightArgs}

    def defines(self) -> dict[str, int]:
        # from 1024², the spectrum and the outputs outgrow the caches: stream them (kernels/lanes.h)
        return {**super().defines(), "WC_PLANES": len(PAIRS), "WC_STREAM": int(self.size >= STREAM_FROM)}

    def fuses_height(self, outputs: frozenset[str]) -> bool:
        return outputs == frozenset({"height"})

    def bind(self, program: cl.Program) -> BoundStrategy:
        return BoundLanes(self, program, upload_twiddles(program, self.size))


class BoundLanes(BoundStrategy):
    def enqueue(self, queue: cl.CommandQueue, job: Transform) -> list[tuple[str, cl.Event]]:
        n, k = self.strategy.size, self.kernels
        groups = n // LANES
        every = job.hermitian == (1 << job.planes) - 1
        # Hermitian planes need only the columns kx <= N / 2 (fft_lanes.cl)
        columns = min(n // 2 // LANES + 1, groups) if every else groups
        s = job.spectrum
        first = launch(queue, k["inverse_fft_columns_evolved_lanes"], Geometry((columns, job.count), (1, 1)),
                       LanesColumnsArgs(s.h0, s.omega, job.t, s.grids, job.first, job.planes, job.weights_g,
                                        self.twiddle_g, job.partial_g, job.hermitian))
        if job.height is not None:
            second = launch(queue, k["inverse_fft_rows_to_height_lanes"], Geometry((groups // 2, job.count), (1, 1)),
                            LanesHeightArgs(job.partial_g, s.grids, job.first, self.twiddle_g, job.height, job.half))
            return [("fft pass 1 + evolve", first), ("fft pass 2 + height", second)]
        second = launch(queue, k["inverse_fft_rows_lanes"], Geometry((groups, job.planes, job.count), (1, 1, 1)),
                        LanesRowsArgs(job.partial_g, s.grids, job.first, job.hermitian, self.twiddle_g,
                                      job.fields_g))
        return [("fft pass 1 + evolve", first), ("fft pass 2", second)]


class Groups(FFTStrategy):
    name = "groups"
    source = "fft_groups.cl"
    lanes = 1
    kernel_args = {"inverse_fft_rows_evolved": EvolveArgs, "inverse_fft_columns": GroupsColumnsArgs}

    @cached_property
    def items_per_line(self) -> int:
        return min(self.size // 4, WORK_GROUP)

    @cached_property
    def column_batch(self) -> int:  # device queries: once per strategy, not per launch
        """Columns per work-group of the column pass: up to 8 (a 64-byte cache line of float2), as many
        as half the local memory and the work-group size allow."""
        batch, device = 8, self.device.device
        while batch > 1 and (batch * self.size * 8 > device.local_mem_size // 2
                             or batch * self.items_per_line > device.max_work_group_size):
            batch //= 2
        return batch

    def defines(self) -> dict[str, int]:
        return {**super().defines(), "WC_WG": self.items_per_line, "WC_COLUMNS": self.column_batch}

    def work_group(self, kernel_name: str) -> int:
        return self.items_per_line * (self.column_batch if kernel_name == "inverse_fft_columns" else 1)

    def bind(self, program: cl.Program) -> BoundStrategy:
        return BoundGroups(self, program, upload_twiddles(program, self.size))


class BoundGroups(BoundStrategy):
    def enqueue(self, queue: cl.CommandQueue, job: Transform) -> list[tuple[str, cl.Event]]:
        strategy: Groups = self.strategy  # type: ignore[assignment]
        n, k, wg, s = strategy.size, self.kernels, strategy.items_per_line, job.spectrum
        first = launch(queue, k["inverse_fft_rows_evolved"], Geometry((wg, n, job.count), (wg, 1, 1)),
                       EvolveArgs(s.h0, s.omega, job.t, s.grids, job.first, job.planes, job.weights_g,
                                      self.twiddle_g, job.partial_g))
        second = launch(queue, k["inverse_fft_columns"],
                        Geometry((n, wg, job.planes * job.count), (strategy.column_batch, wg, 1)),
                        GroupsColumnsArgs(job.partial_g, s.grids, job.first, job.planes, self.twiddle_g, job.fields_g))
        return [("fft pass 1 + evolve", first), ("fft pass 2", second)]


def twiddles(size: int) -> np.ndarray:
    """e^{+2 pi i j / N}, j < N, rounded once from float64."""
    return np.exp(2j * np.pi * np.arange(size) / size).astype(np.complex64)


def upload_twiddles(program: cl.Program, size: int) -> cl.Buffer:
    flags = cl.mem_flags.READ_ONLY | cl.mem_flags.COPY_HOST_PTR
    return cl.Buffer(program.context, flags, hostbuf=twiddles(size))


STRATEGIES: dict[str, type[FFTStrategy]] = {"groups": Groups, "lanes": Lanes}


def candidates(device: DeviceInfo) -> tuple[str, ...]:
    """The strategies worth running on the device, best first: lanes then groups on a CPU, groups elsewhere."""
    return ("lanes", "groups") if device.kind == "cpu" else ("groups",)


def runnable_strategies(device: DeviceInfo, size: int) -> tuple[str, ...]:
    """The candidates that fit the device at N = size."""
    return tuple(name for name in candidates(device) if STRATEGIES[name](device, size).unfit() is None)


def choose_strategy(device: DeviceInfo, size: int, requested: str | None = None) -> FFTStrategy:
    """requested (or WHITECAP_FFT) where it fits (else a WhitecapError naming it), else the device's first
    candidate that fits."""
    name = requested or os.environ.get(ENV) or None
    if name is not None:
        if name not in STRATEGIES:
            raise WhitecapError(ENV, f"must be one of {', '.join(STRATEGIES)}, got {name!r}")
        strategy = STRATEGIES[name](device, size)
        if reason := strategy.unfit():
            others = [n for n in STRATEGIES if n != name]
            raise WhitecapError(ENV, f"{reason}: use {ENV}={others[0]}")
        return strategy
    for name in candidates(device):
        strategy = STRATEGIES[name](device, size)
        if strategy.unfit() is None:
            return strategy
    raise ValueError(f"no FFT strategy fits {device.name} at N={size}")
