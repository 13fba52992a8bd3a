"""Which real spectral fields each output needs, and how they pair into complex transforms.

Every field is real, so two of them ride one complex inverse FFT as A + iB (MATH.md §Displacement). A plane that
holds one field alone has a Hermitian spectrum, which the lanes FFT transforms at about half cost
(kernels/fft_lanes.cl): the height has a plane to itself, so that a height-only frame is the cheapest.
Each multiplier is one of eight basis terms of k (kernels/evolve.h, multiplier_basis), real or
imaginary; a plane's complex multiplier M_A + i M_B is a weight pair over that basis.
"""

from dataclasses import dataclass

import numpy as np

# code: field   (spectral multiplier on h~)
FIELDS = {
    "h": 0,  # 1
    "dx": 1,  # i kx / k
    "dy": 2,  # i ky / k
    "hx": 3,  # i kx
    "hy": 4,  # i ky
    "dxx": 5,  # -kx^2 / k
    "dyy": 6,  # -ky^2 / k
    "dxy": 7,  # -kx ky / k  (= d/dy Dx = d/dx Dy)
}
IMAGINARY = {1, 2, 3, 4}  # codes whose multiplier is i times a real basis term
DISPLACEMENT = ("h", "dx", "dy")
SLOPES = ("hx", "hy")
STRAIN = ("dxx", "dyy", "dxy")


def required_fields(outputs: frozenset[str], normals: str, chop: float) -> tuple[str, ...]:
    """Fields in FIELDS order that the requested outputs need; nothing more."""
    spectral = normals == "spectral"
    choppy = chop > 0.0
    need: set[str] = set()
    if "height" in outputs:
        need.add("h")
    if "displacement" in outputs:
        need.update(DISPLACEMENT)
    if "normal" in outputs:
        if spectral:
            need.update(SLOPES)
            if choppy:
                need.update(STRAIN)
        else:
            need.update(DISPLACEMENT if choppy else ("h",))
    if {"jacobian", "foam"} & outputs and choppy:
        need.update(STRAIN if spectral else ("dx", "dy"))
    return tuple(name for name in FIELDS if name in need)


# Fixed planes, so that a field's bits never depend on what else a frame asked for.
PAIRS: tuple[tuple[str, ...], ...] = (("h",), ("dx", "dy"), ("hx", "hy"), ("dxx", "dyy"), ("dxy",))


@dataclass(frozen=True)
class Packing:
    """Fields packed one or two per complex plane: plane p holds pairs[p] as (real, imag)."""

    pairs: tuple[tuple[str, ...], ...]

    @classmethod
    def of(cls, fields: tuple[str, ...]) -> "Packing":
        """The fixed pairs that hold any of the fields."""
        return cls(tuple(pair for pair in PAIRS if set(pair) & set(fields)))

    @property
    def planes(self) -> int:
        return len(self.pairs)

    def hermitian(self) -> int:
        """Bit p set where plane p holds one real field alone, so that its spectrum is Hermitian."""
        return sum(1 << p for p, pair in enumerate(self.pairs) if len(pair) == 1)

    def weights(self) -> np.ndarray:
        """(planes, 16) float32: per plane, the real then the imaginary weights of M_A + i M_B over
        the basis (1, kx/k, ky/k, kx, ky, -kx^2/k, -ky^2/k, -kx ky/k) = the fields' codes."""
        table = np.zeros((max(self.planes, 1), 2, len(FIELDS)), np.float32)
        for plane, (a, *b) in enumerate(self.pairs):
            table[plane, int(FIELDS[a] in IMAGINARY), FIELDS[a]] = 1.0  # M_A
            if b and FIELDS[b[0]] in IMAGINARY:
                table[plane, 0, FIELDS[b[0]]] = -1.0  # i (i m) = -m
            elif b:
                table[plane, 1, FIELDS[b[0]]] = 1.0
        return table.reshape(-1, 2 * len(FIELDS))

    def slots(self) -> np.ndarray:
        """(8,) int32: for each field code, 2*plane + (0 real | 1 imag), or -1 when absent."""
        table = np.full(len(FIELDS), -1, np.int32)
        for plane, pair in enumerate(self.pairs):
            for half, name in enumerate(pair):
                table[FIELDS[name]] = 2 * plane + half
        return table


def spectral_multiplier(name: str, kx: np.ndarray, ky: np.ndarray) -> np.ndarray:
    """Float64 multiplier on h~(k) that gives the field's spectrum (MATH.md §Displacement)."""
    k = np.hypot(kx, ky)
    inv_k = np.divide(1.0, k, out=np.zeros_like(k), where=k > 0.0)
    return {
        "h": np.ones_like(k, dtype=complex),
        "dx": 1j * kx * inv_k,
        "dy": 1j * ky * inv_k,
        "hx": 1j * kx,
        "hy": 1j * ky,
        "dxx": -kx * kx * inv_k + 0j,
        "dyy": -ky * ky * inv_k + 0j,
        "dxy": -kx * ky * inv_k + 0j,
    }[name]
