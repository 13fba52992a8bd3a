"""Float64 NumPy engine: the reference every OpenCL kernel is checked against, and a usable backend."""

import math
import platform

import numpy as np

from whitecap import surface
from whitecap.fields import required_fields, spectral_multiplier
from whitecap.foam import CONTINUE, RESTART, FoamClock, FoamMix
from whitecap.plan import CascadePlan, OceanPlan


TWO_PI = 2.0 * math.pi


def reduced_phase(omega: np.ndarray, t: float) -> np.ndarray:
    """omega t folded into [-pi, pi] by three rounded double operations (the same as kernels/evolve.cl)."""
    x = omega * t
    return x - np.rint(x * (1.0 / TWO_PI)) * TWO_PI


def height_spectrum(c: CascadePlan, t: float) -> np.ndarray:
    """h~(k, t) = h0(k) e^{-i w t} + conj(h0(-k)) e^{+i w t}, phase reduced in double (MATH.md §Evolution)."""
    rotor = np.exp(-1j * reduced_phase(c.omega, t))
    return c.h0 * rotor + c.h0_minus_conj * np.conj(rotor)


def synthesise(spectrum: np.ndarray) -> np.ndarray:
    """h(x) = sum_k h~(k) e^{ik.x}: the unnormalised inverse DFT."""
    return np.fft.ifft2(spectrum) * spectrum.size


class ReferenceBackend:
    name = "reference"
    dtype = np.float64

    def __init__(self, plan: OceanPlan) -> None:
        self.plan = plan
        self.settings = plan.settings
        n = self.settings.size
        self.foam = [np.zeros((n, n)), np.zeros((n, n))]  # the two history accumulators, on cascade 0's grid
        self.decay = FoamClock(self.settings.foam).decay_per_step

    def fields(self, cascade: int, t: float, names: tuple[str, ...]) -> dict[str, np.ndarray]:
        c = self.plan.cascades[cascade]
        spectrum = height_spectrum(c, t)
        return {name: synthesise(spectral_multiplier(name, c.kx, c.ky) * spectrum).real for name in names}

    def _fields_for(self, cascade: int, t: float, outputs: frozenset[str]) -> dict[str, np.ndarray]:
        s = self.settings
        names = required_fields(outputs, s.normals, s.chop)
        return self.fields(cascade, t, names) or {"h": np.zeros((s.size, s.size))}

    def compute_frame(self, t: float, cascades: tuple[int, ...], outputs: frozenset[str], mix: FoamMix | None,
                      half: bool = False) -> list[dict[str, np.ndarray]]:
        return [self.compute(c, t, outputs, mix, half) for c in cascades]

    def compute(self, cascade: int, t: float, outputs: frozenset[str], mix: FoamMix | None,
                half: bool = False) -> dict[str, np.ndarray]:
        s = self.settings
        f = self._fields_for(cascade, t, outputs)
        spacing = self.plan.cascades[cascade].spacing
        result = surface.assemble(f, outputs, s.chop, spacing, s.normals == "spectral")
        if "foam" in outputs:
            result["foam"] = (surface.foam_of(mix, *self.foam, self.breaking(t)) if cascade == 0 and mix
                              else np.zeros((s.size, s.size)))
        return {name: values.astype(np.float16) for name, values in result.items()} if half else result

    def whole_surface_strain(self, t: float) -> np.ndarray:
        """(N, N, 4) summed strains of every cascade at cascade 0's grid points (MATH.md §Foam)."""
        s, first = self.settings, self.plan.cascades[0]
        x = np.arange(s.size) * first.spacing
        xs, ys = np.meshgrid(x, x)
        total = np.zeros((s.size, s.size, 4))
        for c in self.plan.cascades:
            f = self._fields_for(c.index, t, frozenset({"jacobian"}))
            total += surface.bilinear(surface.strain(f, s.chop, c.spacing, s.normals == "spectral"), c.patch, xs, ys)
        return total

    def breaking(self, t: float) -> np.ndarray:
        foam = self.settings.foam
        return surface.foam_source(surface.strain_jacobian(self.whole_surface_strain(t)), self.plan.foam_threshold,
                                   foam.ramp)

    def accumulate_foam(self, t: float, modes: tuple[int, int]) -> None:
        source = self.breaking(t)
        for c, mode in enumerate(modes):
            if mode == CONTINUE:
                self.foam[c] = np.maximum(self.decay * self.foam[c], source)
            elif mode == RESTART:
                self.foam[c] = source

    def identity(self) -> str:
        return f"reference: NumPy {np.__version__} float64 on {platform.machine()}"

    def close(self) -> None:
        pass
