"""How far a frame is from a float64 reference: at the same N, and against 2N (the resolution error).

Height: RMS(h - h_ref) / sigma_h, sigma_h = the reference's standard deviation at the compared points.
Normal: RMS of the angle between the unit normals, atan2(|a x b|, a . b) in float64, degrees.
Jacobian: max |J - J_ref|.

The resolution error compares a frame of N x N with the float64 reference of 2N x 2N (spectral normals,
same sea, patch, seed and chop) at the N grid's own sample points x_i = i Lp / N, which are every
second point of the 2N grid. h0 is keyed to the integer wave vector (m, n), so the 2N spectrum holds
every mode of the N spectrum plus the finer ones: the difference is what N leaves out (and, for
finite differences, their slope loss). With several cascades there is no such reference: the band
split between cascades moves with N and each cascade draws its own random numbers, so a 2N ocean is
another realisation of the sea, not a finer sampling of the same one.
"""

import math
from dataclasses import dataclass

import numpy as np

from whitecap.ocean import Frame


@dataclass(frozen=True)
class Errors:
    height: float | None = None  # RMS dh / sigma_h
    normal_deg: float | None = None  # RMS angle, degrees
    jacobian: float | None = None  # max |dJ|

    def worst(self, other: "Errors") -> "Errors":
        return Errors(*(_max(a, b) for a, b in zip(self.values(), other.values())))

    def values(self) -> tuple[float | None, float | None, float | None]:
        return self.height, self.normal_deg, self.jacobian


EXACT = Errors(0.0, 0.0, 0.0)


def _max(a: float | None, b: float | None) -> float | None:
    return b if a is None else a if b is None else max(a, b)


def rms_relative(reference: np.ndarray, value: np.ndarray) -> float:
    reference = np.asarray(reference, np.float64)
    sigma = float(reference.std())
    error = float(np.sqrt(np.mean((np.asarray(value, np.float64) - reference) ** 2)))
    return error / sigma if sigma > 0.0 else (0.0 if error == 0.0 else math.inf)


def rms_angle_degrees(reference: np.ndarray, value: np.ndarray) -> float:
    reference, value = np.asarray(reference, np.float64), np.asarray(value, np.float64)
    sine = np.linalg.norm(np.cross(reference, value), axis=-1)
    cosine = np.sum(reference * value, axis=-1)
    return float(np.degrees(np.sqrt(np.mean(np.arctan2(sine, cosine) ** 2))))


def max_abs(reference: np.ndarray, value: np.ndarray) -> float:
    return float(np.abs(np.asarray(value, np.float64) - reference).max())


def field_errors(reference: dict[str, np.ndarray], value: dict[str, np.ndarray]) -> Errors:
    """Errors of the outputs both hold (same grid)."""
    def both(name: str) -> bool:
        return name in reference and name in value

    return Errors(
        rms_relative(reference["height"], value["height"]) if both("height") else None,
        rms_angle_degrees(reference["normal"], value["normal"]) if both("normal") else None,
        max_abs(reference["jacobian"], value["jacobian"]) if both("jacobian") else None,
    )


def same_grid_errors(reference: Frame, value: Frame) -> Errors:
    """Worst over cascades of each cascade against the reference's same cascade."""
    worst = Errors()
    for ref, val in zip(reference.fields.values(), value.fields.values(), strict=True):
        worst = worst.worst(field_errors(ref, val))
    return worst


def coarse(fields: dict[str, np.ndarray], stride: int) -> dict[str, np.ndarray]:
    return {name: array[::stride, ::stride] for name, array in fields.items()}


def resolution_errors(truth: Frame, value: Frame) -> Errors:
    """Errors of a one-cascade frame of N against the 2N reference at the N grid's points."""
    if len(truth.fields) != 1 or len(value.fields) != 1:
        raise ValueError("the resolution error is defined for one cascade only (see whitecap.bench.errors)")
    stride = truth.height.shape[0] // value.height.shape[0]
    return field_errors(coarse(truth.cascade(0), stride), value.cascade(0))
