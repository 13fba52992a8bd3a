"""Peers: the same frame computed the plain way, for the bench to set beside whitecap.

A plain frame: evolve h~(k, t) with the phase in the working precision, three inverse FFTs
(height, Dx, Dy) batched in one call, then central finite-difference normals and Jacobian on the
displaced grid, written out per component in NumPy (the float64 reference's whitecap.surface says the
same with np.cross and is 2-3x slower; a baseline should be a fair one). The float64 peer equals the
reference's finite-difference frame to rounding (tests/bench/test_bench_peers.py), which shows every
peer computes whitecap's frame.
"""

from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from whitecap.fields import spectral_multiplier
from whitecap.ocean import Frame
from whitecap.plan import CascadePlan
from whitecap.runtime import DeviceInfo

PLAIN_OUTPUTS = frozenset({"height", "displacement", "normal", "jacobian"})
PLAIN_FIELDS = ("h", "dx", "dy")
FFTW_THREADS = 2


class Transform(Protocol):
    """An unnormalised inverse 2-D FFT over the last two axes of `input`, (3, N, N) complex."""

    input: np.ndarray

    def __call__(self) -> np.ndarray: ...


class NumpyTransform:
    def __init__(self, shape: tuple[int, ...], dtype: type) -> None:
        self.input = np.empty(shape, dtype)

    def __call__(self) -> np.ndarray:
        return np.fft.ifft2(self.input, axes=(-2, -1), norm="forward")


class FFTWTransform:
    def __init__(self, shape: tuple[int, ...], dtype: type) -> None:
        import pyfftw
        import pyfftw.builders

        self._plan = pyfftw.builders.ifft2(
            pyfftw.empty_aligned(shape, dtype), axes=(-2, -1), threads=FFTW_THREADS,
            planner_effort="FFTW_MEASURE", norm="forward", avoid_copy=True,
        )
        self.input = self._plan.input_array

    def __call__(self) -> np.ndarray:
        return self._plan()


class VkFFTTransform:
    """Upload, VkFFT in place on an OpenCL queue, download: the FFT offloaded, the rest on the host."""

    def __init__(self, shape: tuple[int, ...], dtype: type, device: DeviceInfo) -> None:
        import pyopencl as cl
        import pyopencl.array as cla
        from pyvkfft.opencl import VkFFTApp

        self._queue = cl.CommandQueue(cl.Context([device.device]))
        self.input = np.empty(shape, dtype)
        self._device = cla.empty(self._queue, shape, dtype)
        self._app = VkFFTApp(shape, dtype, self._queue, ndim=2, inplace=True, norm=0)

    def __call__(self) -> np.ndarray:
        self._device.set(self.input)
        self._app.ifft(self._device)
        return self._device.get()


def central(field: np.ndarray, axis: int, scale: float) -> np.ndarray:
    """(f[i+1] - f[i-1]) * scale along axis, periodic."""
    difference = np.roll(field, -1, axis=axis)
    difference -= np.roll(field, 1, axis=axis)
    difference *= scale
    return difference


def plain_surface(h: np.ndarray, dx: np.ndarray, dy: np.ndarray, chop: float, spacing: float) -> dict[str, np.ndarray]:
    """Height, displacement, unit normal and Jacobian of the displaced surface (x + chop Dx, y + chop Dy, h)
    from central differences over two spacings (MATH.md §Normals: n = t_x x t_y, n_z = J)."""
    scale = h.dtype.type(1.0 / (2.0 * spacing))
    lam = h.dtype.type(chop)
    hx, hy = central(h, 1, scale), central(h, 0, scale)
    xx, xy = central(dx, 1, lam * scale), central(dy, 1, lam * scale)  # d/dx of chop Dx, chop Dy
    yx, yy = central(dx, 0, lam * scale), central(dy, 0, lam * scale)  # d/dy of chop Dx, chop Dy
    xx += 1
    yy += 1
    jacobian = xx * yy - xy * yx
    normal = np.empty((*h.shape, 3), h.dtype)
    normal[..., 0] = xy * hy - hx * yy
    normal[..., 1] = hx * yx - xx * hy
    normal[..., 2] = jacobian
    normal /= np.sqrt(np.einsum("...i,...i->...", normal, normal))[..., None]
    displacement = np.stack([lam * dx, lam * dy, h], axis=-1)
    return {"height": h, "displacement": displacement, "normal": normal, "jacobian": jacobian}


class PlainFrame:
    """One ocean cascade computed the plain way in one precision (complex64 or complex128)."""

    def __init__(self, cascade: CascadePlan, chop: float, dtype: type, transform: Callable[..., Transform]) -> None:
        self.real = np.empty(0, dtype).real.dtype.type
        self.h0 = cascade.h0.astype(dtype)
        self.h0_minus_conj = cascade.h0_minus_conj.astype(dtype)
        self.omega = cascade.omega.astype(self.real)
        multipliers = [spectral_multiplier(name, cascade.kx, cascade.ky) for name in PLAIN_FIELDS]
        self.multipliers = np.stack(multipliers).astype(dtype)
        self.chop, self.spacing, self.patch = chop, cascade.spacing, cascade.patch
        self.transform = transform(self.multipliers.shape, dtype)

    def __call__(self, t: float) -> Frame:
        phase = self.omega * self.real(t)
        rotor = np.empty(phase.shape, self.h0.dtype)  # e^{-i phase}: real sin and cos vectorise, complex exp not
        np.cos(phase, out=rotor.real)
        np.sin(phase, out=rotor.imag)
        np.negative(rotor.imag, out=rotor.imag)
        spectrum = self.h0 * rotor + self.h0_minus_conj * np.conj(rotor)
        np.multiply(self.multipliers, spectrum, out=self.transform.input)
        h, dx, dy = self.transform().real
        out = plain_surface(h, dx, dy, self.chop, self.spacing)
        return Frame(float(t), 0, {0: out}, (self.patch,))


@dataclass(frozen=True)
class Peer:
    name: str
    device: str  # "cpu" or an OpenCL device label
    dtype: type
    transform: Callable[..., Transform]

    def build(self, cascade: CascadePlan, chop: float) -> PlainFrame:
        return PlainFrame(cascade, chop, self.dtype, self.transform)


def available_peers(devices: list[DeviceInfo]) -> tuple[list[Peer], list[str]]:
    """The peers that run here, and one line for each that does not (why, and how to get it)."""
    peers = [Peer("numpy float64", "cpu", np.complex128, NumpyTransform),
             Peer("numpy complex64", "cpu", np.complex64, NumpyTransform)]
    missing = []
    try:
        import pyfftw  # noqa: F401

        peers.append(Peer(f"pyfftw complex64 x{FFTW_THREADS}", "cpu", np.complex64, FFTWTransform))
    except ImportError:
        missing.append("pyfftw: not installed (pip install 'whitecap[peers]')")
    vkfft, reason = _vkfft_peers(devices)
    return peers + vkfft, missing + ([reason] if reason else [])


def _vkfft_peers(devices: list[DeviceInfo]) -> tuple[list[Peer], str | None]:
    try:
        import pyvkfft.opencl  # noqa: F401
    except Exception as error:  # a wheel built without OpenCL fails at import with its own error types
        return [], f"pyvkfft: not usable ({type(error).__name__}: {str(error).splitlines()[0] if str(error) else ''})"
    peers = []
    for device in devices:
        def transform(shape: tuple[int, ...], dtype: type, device: DeviceInfo = device) -> Transform:
            return VkFFTTransform(shape, dtype, device)

        peers.append(Peer("pyvkfft complex64", device.index, np.complex64, transform))
    return peers, None
