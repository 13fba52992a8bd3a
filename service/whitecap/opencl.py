"""The OpenCL engine: per cascade-frame, one launch per FFT pass (evolve fused into the first)
and one for every requested output together.

Two FFT strategies, chosen per device (fft_strategy): "groups" (fft_groups.cl), a work-group per line
in local memory, for GPUs; "lanes" (fft_lanes.cl), one work-item per WC_LANES lines with a line in
each vector lane, for CPUs, where PoCL runs a work-group's items one after another and vectorises
explicit vector types far better than work-item loops."""

import math
import os

import numpy as np
import pyopencl as cl
from pyopencl import cltypes

from whitecap.backend import opencl_identity
from whitecap.fields import PAIRS, Packing, required_fields
from whitecap.foam import FoamClock, FoamMix
from whitecap.plan import OceanPlan
from whitecap.runtime import PROGRAM_SOURCES, DeviceInfo, Runtime, choose_device
from whitecap.schema import CHANNELS, OUTPUT_BITS, OUTPUTS, kernel_defines

WORK_GROUP = 256
LANES = 8  # lines per work-item of the lanes strategy: float8, a 32-byte AVX register
STRATEGIES = ("groups", "lanes")


def lanes_local_memory(size: int) -> int:
    """Bytes of local memory a lanes work-item holds: two lines of LANES complex floats."""
    return 2 * size * LANES * 8


def fft_strategy(device: DeviceInfo, size: int, requested: str | None = None) -> str:
    """requested (or WHITECAP_FFT), else lanes on a CPU whose local memory holds its lines, and
    groups elsewhere."""
    fits = lanes_local_memory(size) <= device.device.local_mem_size
    choice = requested or os.environ.get("WHITECAP_FFT") or ("lanes" if device.kind == "cpu" and fits else "groups")
    if choice not in STRATEGIES:
        raise ValueError(f"WHITECAP_FFT must be one of {', '.join(STRATEGIES)}, got {choice!r}")
    if choice == "lanes" and not fits:
        raise ValueError(f"the lanes FFT at N={size} needs {lanes_local_memory(size)} bytes of local memory; "
                         f"{device.name} has {device.device.local_mem_size}: use WHITECAP_FFT=groups")
    return choice


def twiddles(size: int) -> np.ndarray:
    """e^{+2 pi i j / N}, j < N, rounded once from float64."""
    return np.exp(2j * np.pi * np.arange(size) / size).astype(np.complex64)


def column_batch(device: cl.Device, size: int, work_group: int) -> int:
    """Columns per work-group of the column pass: up to 8 (a 64-byte cache line of float2), as many
    as local memory (half of it) and the work-group size allow."""
    batch = 8
    while batch > 1 and (batch * size * 8 > device.local_mem_size // 2
                         or batch * work_group > device.max_work_group_size):
        batch //= 2
    return batch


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


class _Cascade:
    def __init__(self, runtime: Runtime, plan, size: int, lanes: int) -> None:
        self.h0_g = runtime.upload(packed_h0(plan.h0, plan.h0_minus_conj, lanes))
        omega = plan.omega.astype(np.float64)
        self.omega_g = runtime.upload(omega if lanes == 1 else lane_blocks(omega, lanes))
        self.dk = np.float32(2.0 * math.pi / plan.patch)
        self.spacing = np.float32(plan.spacing)


class OpenCLBackend:
    name = "opencl"
    dtype = np.float32

    def __init__(self, plan: OceanPlan, device: str | None = None, profiling: bool = False,
                 strategy: str | None = None) -> None:
        info, self.device_reason = choose_device(device)
        self.strategy = fft_strategy(info, plan.settings.size, strategy)
        self.runtime = rt = Runtime(info, profiling)
        self.plan, self.settings = plan, plan.settings
        n = self.size = self.settings.size
        wg = min(n // 4, WORK_GROUP)
        self.work_group = wg
        self.column_batch = column_batch(info.device, n, wg)
        lanes = self.lanes = LANES if self.strategy == "lanes" else 1
        self.program = rt.program(PROGRAM_SOURCES[self.strategy], {
            "WC_N": n, "WC_LOG2N": n.bit_length() - 1, "WC_LANES": lanes, "WC_WG": wg, "WC_BPW": n // (4 * wg),
            "WC_COLUMNS": self.column_batch, **kernel_defines()})
        if self.strategy == "lanes":
            self.first_pass, self.second_pass = (self._kernel("inverse_fft_columns_evolved_lanes"),
                                                 self._kernel("inverse_fft_rows_lanes"))
            self.second_pass_to_height = self._kernel("inverse_fft_rows_to_height_lanes")
            self.transposed_g = rt.zeros(len(PAIRS) * n * n * 8)
        else:
            self.first_pass = self._kernel("inverse_fft_rows_evolved")
            self.second_pass = self._kernel("inverse_fft_columns")
        self.assemble = self._kernel("assemble_surface")
        self.accumulate = self._kernel("accumulate_foam")
        self.add_strain = self._kernel("add_cascade_strain")
        self.twiddle_g = rt.upload(twiddles(n))
        self.cascades = [_Cascade(rt, c, n, lanes) for c in plan.cascades]
        self.planes_g = rt.zeros(len(PAIRS) * n * n * 8)
        # where kernels write into host arrays, these only stand in for outputs not requested
        self.outputs_g = {name: rt.zeros(4 if rt.shares_host_memory else 4 * k * n * n) for name, k in CHANNELS.items()}
        self._packings: dict[tuple[str, ...], tuple[Packing, cl.Buffer, cl.Buffer]] = {}
        self.decay = np.float32(FoamClock(self.settings.foam).decay_per_step)
        # whole-surface foam on cascade 0's grid: summed strain (4 planes, foam.cl), two histories
        self.strain_g = rt.zeros(4 * 4 * n * n)
        self.history_g = [rt.zeros(4 * n * n) for _ in (0, 1)]
        self.launches = 0

    def _kernel(self, name: str) -> cl.Kernel:
        """This engine's own kernel object (its arguments are its own; the program is shared per device)."""
        return cl.Kernel(self.program, name)

    @property
    def foam_range(self) -> cltypes.float2:
        """(threshold, ramp) of the breaking source; the threshold is calibrated on first use."""
        return cltypes.make_float2(self.plan.foam_threshold, self.settings.foam.ramp)

    def _packing(self, fields: tuple[str, ...]) -> tuple[Packing, cl.Buffer, cl.Buffer]:
        if fields not in self._packings:
            packing = Packing.of(fields)
            self._packings[fields] = (packing, self.runtime.upload(packing.weights()),
                                      self.runtime.upload(packing.slots()))
        return self._packings[fields]

    def fuses_height(self, outputs: frozenset[str]) -> bool:
        """Whether the last FFT pass writes the output itself: height alone, on the lanes strategy."""
        return self.strategy == "lanes" and outputs == frozenset({"height"})

    def _transform(self, cascade: int, t: float, outputs: frozenset[str],
                   height: tuple[cl.Buffer, bool] | None = None) -> cl.Buffer:
        """Inverse FFTs of the fields the outputs need into planes_g, or with `height` (its buffer and
        whether half) where fuses_height, straight into that output; returns the slot table."""
        packing, weights_g, slots_g = self._packing(required_fields(outputs, self.settings.normals, self.settings.chop))
        if packing.planes:
            c, q, n, record = self.cascades[cascade], self.runtime.queue, self.size, self.runtime.record
            spectrum = (c.h0_g, c.omega_g, np.float64(t), c.dk, np.int32(packing.planes))
            if self.strategy == "lanes":
                groups, hermitian = (n // LANES,), packing.hermitian()
                # Hermitian planes need only the columns kx <= N / 2 (fft_lanes.cl)
                every = hermitian == (1 << packing.planes) - 1
                columns = (min(n // 2 // LANES + 1, n // LANES),) if every else groups
                record("fft pass 1 + evolve", self.first_pass(q, columns, (1,), *spectrum, np.int32(hermitian),
                                                              weights_g, self.twiddle_g, self.transposed_g))
                if height:
                    record("fft pass 2 + height", self.second_pass_to_height(
                        q, (n // LANES // 2,), (1,), self.transposed_g, self.twiddle_g, height[0], np.int32(height[1])))
                else:
                    record("fft pass 2", self.second_pass(q, (*groups, packing.planes), (1, 1), self.transposed_g,
                                                          np.int32(hermitian), self.twiddle_g, self.planes_g))
            else:
                wg = self.work_group
                record("fft pass 1 + evolve", self.first_pass(q, (wg, n), (wg, 1), *spectrum, weights_g,
                                                              self.twiddle_g, self.planes_g))
                record("fft pass 2", self.second_pass(q, (n, wg, packing.planes), (self.column_batch, wg, 1),
                                                      self.planes_g, self.twiddle_g))
            self.launches += 2
        return slots_g

    def _surface_args(self, cascade: int) -> tuple:
        c = self.cascades[cascade]
        return (np.float32(self.settings.chop), c.spacing, np.int32(self.settings.normals == "spectral"))

    def compute_frame(self, t: float, cascades: tuple[int, ...], outputs: frozenset[str], mix: FoamMix | None,
                      half: bool = False) -> list[dict[str, np.ndarray]]:
        """Every chosen cascade's outputs at t, enqueued as one sequence with one wait at the end. With
        foam, every cascade's strain goes into strain_g first, finest first, and cascade 0 comes last."""
        foam = mix if "foam" in outputs and 0 in cascades else None
        order = sorted(set(cascades) | (set(range(len(self.cascades))) if foam else set()), reverse=True)
        results = {}
        for cascade in order:
            wanted = outputs if cascade in cascades else frozenset()
            results[cascade] = self._enqueue(cascade, t, wanted, foam, half)
        self.runtime.queue.finish()
        for cascade in cascades:
            if "foam" in outputs and not (foam and cascade == 0):
                results[cascade]["foam"][...] = 0  # cascade 0 carries the whole surface's foam
        return [results[c] for c in cascades]

    def _enqueue(self, cascade: int, t: float, outputs: frozenset[str], foam: FoamMix | None,
                 half: bool) -> dict[str, np.ndarray]:
        """One cascade's launches and downloads; with foam, its strain added into strain_g too."""
        n, q = self.size, self.runtime.queue
        rt, out = self.runtime, dict(self.outputs_g)
        result, mapped = {}, []
        dtype = np.float16 if half else np.float32
        for name in outputs:
            shape = (n, n) if CHANNELS[name] == 1 else (n, n, CHANNELS[name])
            if rt.shares_host_memory:
                result[name], out[name] = rt.host_output(shape, dtype)
                mapped.append(name)
            else:
                result[name] = np.empty(shape, dtype)
        written = outputs - {"foam"} | ({"foam"} if foam and cascade == 0 else set())
        if not foam and self.fuses_height(outputs):
            self._transform(cascade, t, outputs, height=(out["height"], half))
        elif foam:
            slots_g = self._transform(cascade, t, outputs | {"jacobian"})
            self._add_strain(cascade, slots_g)
            if written:
                self._surface(cascade, slots_g, written, foam if cascade == 0 else None, half, out)
        elif outputs:
            self._surface(cascade, self._transform(cascade, t, outputs), outputs, None, half, out)
        for name in written:
            if name in mapped:
                rt.record("download", rt.mapped_for_reading(out[name], result[name]))
            else:
                rt.record("download", cl.enqueue_copy(q, result[name], out[name], is_blocking=False))
        return result

    def _surface(self, cascade: int, slots_g: cl.Buffer, outputs: frozenset[str], mix: FoamMix | None, half: bool,
                 out: dict[str, cl.Buffer]) -> None:
        """The surface pass writing every requested output into out from the planes; with mix (cascade 0
        only), the whole surface's foam from strain_g."""
        n = self.size
        bits = sum(OUTPUT_BITS[name] for name in outputs if name != "foam" or mix is not None)
        mix4 = cltypes.make_float4(*((mix.carry, *mix.weights, 0.0) if mix else (0.0,) * 4))
        self.runtime.record("surface", self.assemble(
            self.runtime.queue, (n // self.lanes, n), None, self.planes_g, slots_g, *self._surface_args(cascade),
            np.int32(bits), np.int32(half), self.foam_range, mix4, self.strain_g, *self.history_g,
            *(out[name] for name in OUTPUTS),
        ))
        self.launches += 1

    def _add_strain(self, cascade: int, slots_g: cl.Buffer) -> None:
        """This cascade's strain (its fields in planes_g) at cascade 0's grid points into strain_g; the
        finest cascade writes, the others add."""
        n, plans = self.size, self.plan.cascades
        ratio = np.float64(plans[0].patch / plans[cascade].patch)
        first = np.int32(cascade == len(plans) - 1)
        self.runtime.record("foam strain", self.add_strain(
            self.runtime.queue, (n, n), None, self.planes_g, slots_g, *self._surface_args(cascade), ratio, first,
            self.strain_g))
        self.launches += 1

    def accumulate_foam(self, t: float, modes: tuple[int, int]) -> None:
        n = self.size
        for cascade in reversed(range(len(self.cascades))):
            self._add_strain(cascade, self._transform(cascade, t, frozenset({"jacobian"})))
        self.runtime.record("foam step", self.accumulate(
            self.runtime.queue, (n // self.lanes, n), None, self.strain_g, self.foam_range, self.decay,
            cltypes.make_int2(*modes), *self.history_g,
        ))
        self.launches += 1

    def identity(self) -> str:
        return opencl_identity(self.runtime.info.label, self.runtime.driver)

    def close(self) -> None:
        self.runtime.queue.finish()
