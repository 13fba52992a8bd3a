"""The OpenCL engine: a frame is one launch sequence over all its cascades with one wait at the end: the
FFT strategy's passes (whitecap.strategies; evolve fused into the first), the foam strain of every cascade
summed, and one surface pass writing every requested output of every cascade. Cascades go in batches only
where their buffers together would outgrow BATCH_BYTES."""

import math
from dataclasses import dataclass

import numpy as np
import pyopencl as cl
from pyopencl import cltypes

from whitecap.backend import opencl_identity
from whitecap.fields import PAIRS, Packing, required_fields
from whitecap.foam import FoamClock, FoamMix
from whitecap.plan import OceanPlan
from whitecap.runtime import Runtime, choose_device
from whitecap.schema import CHANNELS, OUTPUT_BITS, OUTPUTS
from whitecap.strategies import (FFTStrategy, Geometry, KernelArgs, Spectrum, Transform, choose_strategy, launch,
                                 packed_h0, typed_kernel)

BATCH_BYTES = 512 << 20  # the most the intermediate buffers of one launch's cascades take
# per cascade, kernels/evolve.h's cascade_grid (C's padding)
CASCADE_GRID = np.dtype([("dk", np.float32), ("spacing", np.float32), ("ratio", np.float64), ("reach", np.int32)],
                        align=True)


@dataclass(frozen=True)
class SurfaceArgs(KernelArgs):
    fields: cl.Buffer
    cascade_stride: np.int32
    grids: cl.Buffer
    first: np.int32
    slots: cl.Buffer
    chop: np.float32
    spectral: np.int32
    outputs: np.int32
    as_half: np.int32
    range: cltypes.float2
    foam_mix: cltypes.float4
    strain: cl.Buffer
    history0: cl.Buffer
    history1: cl.Buffer
    height: cl.Buffer
    displacement: cl.Buffer
    normal: cl.Buffer
    jacobian: cl.Buffer
    foam: cl.Buffer


@dataclass(frozen=True)
class TexelStrainArgs(KernelArgs):
    fields: cl.Buffer
    cascade_stride: np.int32
    grids: cl.Buffer
    first: np.int32
    slots: cl.Buffer
    chop: np.float32
    spectral: np.int32
    texels: cl.Buffer


@dataclass(frozen=True)
class StrainArgs(KernelArgs):
    texels: cl.Buffer
    grids: cl.Buffer
    first: np.int32
    count: np.int32
    fresh: np.int32
    strain: cl.Buffer


@dataclass(frozen=True)
class FoamStepArgs(KernelArgs):
    strain: cl.Buffer
    range: cltypes.float2
    decay: np.float32
    modes: cltypes.int2
    history0: cl.Buffer
    history1: cl.Buffer


@dataclass(frozen=True)
class FrameOutputs:
    """A frame's output arrays; where the device shares host memory, all parts of one lent host block under one
    buffer, made readable by one map."""

    arrays: dict[str, np.ndarray]
    block: np.ndarray | None = None
    buffer: cl.Buffer | None = None


@dataclass(frozen=True)
class PackingBuffers:
    packing: Packing
    weights_g: cl.Buffer
    slots_g: cl.Buffer


def cascade_grids(plan: OceanPlan) -> np.ndarray:
    grids = np.zeros(len(plan.cascades), CASCADE_GRID)
    for grid, cascade in zip(grids, plan.cascades):
        grid["dk"], grid["spacing"] = np.float32(2.0 * math.pi / cascade.patch), np.float32(cascade.spacing)
        grid["ratio"] = plan.cascades[0].patch / cascade.patch
        grid["reach"] = spectral_reach(cascade.h0, cascade.h0_minus_conj)
    return grids


def spectral_reach(h0: np.ndarray, h0_minus_conj: np.ndarray) -> int:
    """The largest |wave index| along either axis of a wave vector where h0 or conj(h0(-k)) is not zero (-1
    where none is): a coarse cascade's band ends far inside its grid, so most lines of its transforms are zero."""
    n = h0.shape[0]
    live = (h0 != 0) | (h0_minus_conj != 0)
    size = np.minimum(np.arange(n), n - np.arange(n))  # |m| of the index
    rows, columns = live.any(axis=1), live.any(axis=0)
    return int(max(size[rows].max(initial=-1), size[columns].max(initial=-1)))


def uploaded_spectrum(runtime: Runtime, strategy: FFTStrategy, plan: OceanPlan) -> Spectrum:
    """Every cascade's h0 and omega, one after another, in the strategy's layout."""
    h0 = [strategy.layout(packed_h0(c.h0, c.h0_minus_conj)) for c in plan.cascades]
    omega = [strategy.layout(c.omega.astype(np.float64)) for c in plan.cascades]
    return Spectrum(runtime.upload(np.stack(h0)), runtime.upload(np.stack(omega)), runtime.upload(cascade_grids(plan)))


class OpenCLBackend:
    name = "opencl"
    dtype = np.float32

    def __init__(self, plan: OceanPlan, device: str | None = None, profiling: bool = False,
                 strategy: str | None = None) -> None:
        info, self.device_reason = choose_device(device)
        self.plan, self.settings = plan, plan.settings
        n = self.size = self.settings.size
        self.strategy = choose_strategy(info, n, strategy)
        self.runtime = rt = Runtime(info, profiling)
        program = self.strategy.program()
        self.fft = self.strategy.bind(program)
        self.assemble, self.texel_strain, self.sum_strain, self.accumulate = (
            typed_kernel(program, name, args) for name, args in (("assemble_surface", SurfaceArgs),
                                                                 ("texel_strain", TexelStrainArgs),
                                                                 ("summed_strain", StrainArgs),
                                                                 ("accumulate_foam", FoamStepArgs)))
        self.lanes = self.strategy.lanes
        self.cascades = len(plan.cascades)
        self.spectrum = uploaded_spectrum(rt, self.strategy, plan)
        per_cascade = len(PAIRS) * n * n * 8  # complex planes, in partial_g and (as real fields) in fields_g
        self.batch = max(1, min(self.cascades, BATCH_BYTES // (2 * per_cascade)))
        self.partial_g, self.fields_g = rt.zeros(self.batch * per_cascade), rt.zeros(self.batch * per_cascade)
        # where kernels write into host arrays, these only stand in for outputs not requested
        self.outputs_g = {name: rt.zeros(4 if rt.shares_host_memory else 4 * k * n * n * self.batch)
                          for name, k in CHANNELS.items()}
        self._packings: dict[tuple[str, ...], PackingBuffers] = {}
        self.decay = np.float32(FoamClock(self.settings.foam).decay_per_step)
        # whole-surface foam on cascade 0's grid: summed strain (4 planes, foam.h), two histories
        self.strain_g = rt.zeros(4 * 4 * n * n)
        self.history_g = [rt.zeros(4 * n * n) for _ in (0, 1)]
        self.launches = 0

    @property
    def foam_range(self) -> cltypes.float2:
        """(threshold, ramp) of the breaking source; the threshold is calibrated on first use."""
        return np.array((self.plan.foam_threshold, self.settings.foam.ramp), cltypes.float2)

    def _packing(self, fields: tuple[str, ...]) -> PackingBuffers:
        if fields not in self._packings:
            packing = Packing.of(fields)
            self._packings[fields] = PackingBuffers(packing, self.runtime.upload(packing.weights()),
                                                    self.runtime.upload(packing.slots()))
        return self._packings[fields]

    def fuses_height(self, outputs: frozenset[str]) -> bool:
        """Whether the last FFT pass writes the output itself (height alone, on the lanes strategy)."""
        return self.strategy.fuses_height(outputs)

    def _chunks(self, lo: int, hi: int) -> list[tuple[int, int]]:
        """Cascades lo ... hi as (first, count) batches, finest first."""
        firsts = range(hi + 1 - self.batch, lo - self.batch, -self.batch)
        return [(max(first, lo), first + self.batch - max(first, lo)) for first in firsts]

    def _chosen_chunks(self, cascades: tuple[int, ...]) -> list[tuple[int, int]]:
        """The batches of each run of consecutive chosen cascades, finest first: none of a cascade not chosen."""
        ordered = sorted(set(cascades), reverse=True)
        ends = [i for i in range(1, len(ordered)) if ordered[i] != ordered[i - 1] - 1]
        runs = zip([0, *ends], [*ends, len(ordered)])
        return [chunk for a, b in runs for chunk in self._chunks(ordered[b - 1], ordered[a])]

    def _transform(self, t: float, first: int, count: int, packing: PackingBuffers,
                   height: tuple[cl.Buffer, bool] | None = None) -> None:
        """The inverse FFTs of the packing's fields of cascades first ... into fields_g, or with `height`
        (its buffer and whether half; where fuses_height) straight into that output."""
        p = packing.packing
        if not p.planes:
            return
        job = Transform(self.spectrum, t, first, count, p.planes, p.hermitian(), packing.weights_g, self.partial_g,
                        self.fields_g, *(height or (None, False)))
        for stage, event in self.fft.enqueue(self.runtime.queue, job):
            self.runtime.record(stage, event)
            self.launches += 1

    def _common(self, packing: PackingBuffers) -> dict:
        return {"fields": self.fields_g, "cascade_stride": 2 * packing.packing.planes * self.size ** 2,
                "grids": self.spectrum.grids, "slots": packing.slots_g, "chop": self.settings.chop,
                "spectral": self.settings.normals == "spectral"}

    def _add_strain(self, first: int, count: int, packing: PackingBuffers) -> None:
        """The strain of cascades first ... at cascade 0's grid points into strain_g; the finest batch
        writes, the others add. Each cascade's strain at its own texels goes into partial_g first, which
        holds nothing between one transform and the next."""
        n = self.size
        self.runtime.record("foam strain", launch(
            self.runtime.queue, self.texel_strain, Geometry((n // self.lanes, n, count)),
            TexelStrainArgs(**self._common(packing), first=first, texels=self.partial_g)))
        self.runtime.record("foam strain", launch(
            self.runtime.queue, self.sum_strain, Geometry((n // self.lanes, n)),
            StrainArgs(self.partial_g, self.spectrum.grids, first, count, first + count == self.cascades,
                       self.strain_g)))
        self.launches += 2

    def compute_frame(self, t: float, cascades: tuple[int, ...], outputs: frozenset[str], mix: FoamMix | None,
                      half: bool = False) -> list[dict[str, np.ndarray]]:
        """Every chosen cascade's outputs at t, enqueued as one sequence with one wait at the end. With
        foam, every cascade's strain goes into strain_g first, finest first, and cascade 0 comes last."""
        if not cascades or not outputs:
            return [{} for _ in cascades]
        foam = mix if "foam" in outputs and 0 in cascades else None
        lo, hi = min(cascades), max(cascades)
        frame = self._frame_outputs(outputs, hi - lo + 1, half)
        blocks = frame.arrays
        fields = required_fields(outputs | ({"jacobian"} if foam else set()), self.settings.normals,
                                 self.settings.chop)
        packing = self._packing(fields)
        for first, count in self._chunks(0, self.cascades - 1) if foam else self._chosen_chunks(cascades):
            shown = (max(first, lo), min(first + count, hi + 1))  # the chunk's cascades with outputs
            views = {name: block[shown[0] - lo:shown[1] - lo] for name, block in blocks.items()}
            if not foam and self.fuses_height(outputs):
                self._outputs(frame, views, lambda out: self._transform(t, first, count, packing,
                                                                        (out["height"], half)))
                continue
            self._transform(t, first, count, packing)
            if foam:
                self._add_strain(first, count, packing)
            if shown[0] < shown[1]:
                self._outputs(frame, views, lambda out: self._surface(shown[0], shown[1] - shown[0], first,
                                                                      packing, outputs, foam, half, out))
        if frame.buffer is not None:
            self.runtime.record("download", self.runtime.mapped_for_reading(frame.buffer, frame.block))
        self.runtime.queue.finish()
        if "foam" in outputs:  # cascade 0 carries the whole surface's foam
            blocks["foam"][(1 if foam else 0):] = 0
        return [{name: block[c - lo] for name, block in blocks.items()} for c in cascades]

    def _frame_outputs(self, outputs: frozenset[str], count: int, half: bool) -> "FrameOutputs":
        """A (count, N, N[, components]) host array per output, for the cascades from the first chosen."""
        n, dtype = self.size, np.dtype(np.float16 if half else np.float32)
        shapes = {name: (count, n, n) if CHANNELS[name] == 1 else (count, n, n, CHANNELS[name]) for name in outputs}
        if not self.runtime.shares_host_memory:
            return FrameOutputs({name: np.empty(shape, dtype) for name, shape in shapes.items()})
        sizes = {name: math.prod(shape) * dtype.itemsize for name, shape in shapes.items()}
        block = self.runtime.host_output((sum(sizes.values()),), np.uint8)
        arrays, at = {}, 0
        for name, shape in shapes.items():
            arrays[name] = block[at:at + sizes[name]].view(dtype).reshape(shape)
            at += sizes[name]
        return FrameOutputs(arrays, block, self.runtime.host_buffer(block))

    def _outputs(self, frame: "FrameOutputs", views: dict[str, np.ndarray], enqueue) -> None:
        """enqueue(out) with out the output buffers: parts of the frame's buffer over the views where the device
        shares host memory (read after the frame's one map), else the device's, copied back into the views."""
        if frame.buffer is not None:
            start = frame.block.ctypes.data
            enqueue({**self.outputs_g, **{name: frame.buffer.get_sub_region(view.ctypes.data - start, view.nbytes)
                                          for name, view in views.items()}})
            return
        enqueue(self.outputs_g)
        for name, view in views.items():
            self.runtime.record("download", cl.enqueue_copy(self.runtime.queue, view, self.outputs_g[name],
                                                            is_blocking=False))

    def _surface(self, shown: int, count: int, first: int, packing: PackingBuffers, outputs: frozenset[str],
                 mix: FoamMix | None, half: bool, out: dict[str, cl.Buffer]) -> None:
        """The surface pass writing every requested output of cascades shown ... shown + count - 1 (their
        fields from the chunk starting at `first`) into out; with mix, cascade 0's the whole surface's foam."""
        n = self.size
        bits = sum(OUTPUT_BITS[name] for name in outputs if name != "foam" or mix is not None)
        mix4 = np.array((mix.carry, *mix.weights, 0.0) if mix else (0.0,) * 4, cltypes.float4)
        common = self._common(packing)
        common["fields"] = self.fields_g.get_sub_region(4 * (shown - first) * common["cascade_stride"],
                                                        4 * count * common["cascade_stride"]) \
            if shown > first else self.fields_g
        self.runtime.record("surface", launch(self.runtime.queue, self.assemble, Geometry((n // self.lanes, n, count)),
                                              SurfaceArgs(**common, first=shown, outputs=bits, as_half=half,
                                                          range=self.foam_range, foam_mix=mix4, strain=self.strain_g,
                                                          history0=self.history_g[0], history1=self.history_g[1],
                                                          **{name: out[name] for name in OUTPUTS})))
        self.launches += 1

    def accumulate_foam(self, t: float, modes: tuple[int, int]) -> None:
        n = self.size
        packing = self._packing(required_fields(frozenset({"jacobian"}), self.settings.normals, self.settings.chop))
        for first, count in self._chunks(0, self.cascades - 1):
            self._transform(t, first, count, packing)
            self._add_strain(first, count, packing)
        self.runtime.record("foam step", launch(
            self.runtime.queue, self.accumulate, Geometry((n // self.lanes, n)),
            FoamStepArgs(self.strain_g, self.foam_range, self.decay, np.array(modes, cltypes.int2), *self.history_g)))
        self.launches += 1

    def identity(self) -> str:
        return opencl_identity(self.runtime.info.label, self.runtime.driver)

    def close(self) -> None:
        self.runtime.queue.finish()
