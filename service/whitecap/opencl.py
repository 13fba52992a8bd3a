"""The OpenCL engine: per cascade-frame, one launch per FFT pass (evolve fused into the first)
and one for every requested output together."""

import math

import numpy as np
import pyopencl as cl
from pyopencl import cltypes

from whitecap.fields import PAIRS, Packing, required_fields
from whitecap.foam import FoamClock, FoamMix
from whitecap.plan import OceanPlan
from whitecap.runtime import Runtime, choose_device

OUTPUT_BITS = {"height": 1, "displacement": 2, "normal": 4, "jacobian": 8, "foam": 16}
CHANNELS = {"height": 1, "displacement": 3, "normal": 3, "jacobian": 1, "foam": 1}
WORK_GROUP = 256


def twiddles(size: int) -> np.ndarray:
    """e^{+2 pi i j / N}, j < N, rounded once from float64."""
    return np.exp(2j * np.pi * np.arange(size) / size).astype(np.complex64)


def column_batch(device: cl.Device, size: int, work_group: int) -> int:
    """Columns per work-group of the column pass: up to 8 (a 64-byte cache line of float2), as many
    as local memory (half of it) and the work-group size allow."""
    batch = 8
    while batch > 1 and (batch * size * 8 > device.local_mem_size // 2 or batch * work_group > device.max_work_group_size):
        batch //= 2
    return batch


def packed_h0(h0: np.ndarray, h0_minus_conj: np.ndarray) -> np.ndarray:
    # float4 per k: (re h0(k), im h0(k), re conj(h0(-k)), im conj(h0(-k)))
    return np.stack([h0.real, h0.imag, h0_minus_conj.real, h0_minus_conj.imag], axis=-1).astype(np.float32)


class _Cascade:
    def __init__(self, runtime: Runtime, plan, size: int) -> None:
        self.h0_g = runtime.upload(packed_h0(plan.h0, plan.h0_minus_conj))
        self.omega_g = runtime.upload(plan.omega.astype(np.float64))
        self.dk = np.float32(2.0 * math.pi / plan.patch)
        self.spacing = np.float32(plan.spacing)
        self.history_g = [runtime.zeros(4 * size * size) for _ in (0, 1)]


class OpenCLBackend:
    name = "opencl"
    dtype = np.float32

    def __init__(self, plan: OceanPlan, device: str | None = None, profiling: bool = False) -> None:
        info, self.device_reason = choose_device(device)
        self.runtime = rt = Runtime(info, profiling)
        self.plan, self.settings = plan, plan.settings
        n = self.size = self.settings.size
        wg = min(n // 4, WORK_GROUP)
        self.work_group = wg
        self.column_batch = column_batch(info.device, n, wg)
        self.program = rt.program({"WC_N": n, "WC_LOG2N": n.bit_length() - 1, "WC_WG": wg, "WC_BPW": n // (4 * wg),
                                   "WC_COLUMNS": self.column_batch})
        self.rows = self.program.inverse_fft_rows_evolved
        self.columns = self.program.inverse_fft_columns
        self.assemble = self.program.assemble_surface
        self.accumulate = self.program.accumulate_foam
        self.twiddle_g = rt.upload(twiddles(n))
        self.cascades = [_Cascade(rt, c, n) for c in plan.cascades]
        self.planes_g = rt.zeros(len(PAIRS) * n * n * 8)
        self.outputs_g = {name: rt.zeros(4 * k * n * n) for name, k in CHANNELS.items()}
        self._packings: dict[tuple[str, ...], tuple[Packing, cl.Buffer, cl.Buffer]] = {}
        self.decay = np.float32(FoamClock(self.settings.foam).decay_per_step)
        foam = self.settings.foam
        self.foam_range = cltypes.make_float2(foam.threshold, foam.saturation)
        self.launches = 0

    def _packing(self, fields: tuple[str, ...]) -> tuple[Packing, cl.Buffer, cl.Buffer]:
        if fields not in self._packings:
            packing = Packing.of(fields)
            self._packings[fields] = (packing, self.runtime.upload(packing.weights()),
                                      self.runtime.upload(packing.slots()))
        return self._packings[fields]

    def _transform(self, cascade: int, t: float, outputs: frozenset[str]) -> cl.Buffer:
        """Inverse FFTs of the fields the outputs need into planes_g; returns the slot table."""
        packing, weights_g, slots_g = self._packing(required_fields(outputs, self.settings.normals, self.settings.chop))
        if packing.planes:
            c, q, n = self.cascades[cascade], self.runtime.queue, self.size
            wg, record = self.work_group, self.runtime.record
            record("fft rows + evolve", self.rows(q, (wg, n), (wg, 1), c.h0_g, c.omega_g, np.float64(t), c.dk,
                                                  np.int32(packing.planes), weights_g, self.twiddle_g, self.planes_g))
            record("fft columns", self.columns(q, (n, wg, packing.planes), (self.column_batch, wg, 1),
                                               self.planes_g, self.twiddle_g))
            self.launches += 2
        return slots_g

    def _surface_args(self, cascade: int) -> tuple:
        c = self.cascades[cascade]
        return (np.float32(self.settings.chop), c.spacing, np.int32(self.settings.normals == "spectral"))

    def compute(self, cascade: int, t: float, outputs: frozenset[str], mix: FoamMix | None) -> dict[str, np.ndarray]:
        n, q = self.size, self.runtime.queue
        slots_g = self._transform(cascade, t, outputs)
        bits = sum(OUTPUT_BITS[name] for name in outputs if name != "foam" or mix is not None)
        mix4 = cltypes.make_float4(*((mix.carry, *mix.weights, 0.0) if mix else (0.0,) * 4))
        history = self.cascades[cascade].history_g
        out = self.outputs_g
        self.runtime.record("surface", self.assemble(
            q, (n, n), None, self.planes_g, slots_g, *self._surface_args(cascade), np.int32(bits), self.foam_range,
            mix4, *history, out["height"], out["displacement"], out["normal"], out["jacobian"], out["foam"],
        ))
        self.launches += 1
        result = {}
        for name in outputs:
            shape = (n, n) if CHANNELS[name] == 1 else (n, n, CHANNELS[name])
            result[name] = np.empty(shape, np.float32)
            self.runtime.record("download", cl.enqueue_copy(q, result[name], out[name], is_blocking=False))
        q.finish()
        return result

    def accumulate_foam(self, cascade: int, t: float, modes: tuple[int, int]) -> None:
        n = self.size
        slots_g = self._transform(cascade, t, frozenset({"jacobian"}))
        self.runtime.record("foam step", self.accumulate(
            self.runtime.queue, (n, n), None, self.planes_g, slots_g, *self._surface_args(cascade), self.foam_range,
            self.decay, cltypes.make_int2(*modes), *self.cascades[cascade].history_g,
        ))
        self.launches += 1

    def close(self) -> None:
        self.runtime.queue.finish()
