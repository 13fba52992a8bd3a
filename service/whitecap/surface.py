"""Float64 surface quantities from spectral fields (MATH.md): the reference twin of kernels/normals.cl."""

import numpy as np

from whitecap.foam import FoamMix


def foam_source(jacobian: np.ndarray, threshold: float, saturation: float) -> np.ndarray:
    return np.clip((threshold - jacobian) / (threshold - saturation), 0.0, 1.0)


def _central(field: np.ndarray, axis: int) -> np.ndarray:
    return np.roll(field, -1, axis=axis) - np.roll(field, 1, axis=axis)


def tangents(f: dict[str, np.ndarray], chop: float, spacing: float, spectral: bool) -> tuple[np.ndarray, np.ndarray]:
    """Tangents (d/dx, d/dy) of the displaced surface (x + chop Dx, y + chop Dy, h), shape (..., 3).
    Finite differences are central, periodic, over 2 spacings, on the displaced positions."""
    zero = np.zeros_like(next(iter(f.values())))
    if spectral:
        dxx, dyy, dxy = (chop * f.get(n, zero) for n in ("dxx", "dyy", "dxy"))
        tx = np.stack([1.0 + dxx, dxy, f["hx"]], axis=-1)
        ty = np.stack([dxy, 1.0 + dyy, f["hy"]], axis=-1)
        return tx, ty
    dx, dy = chop * f.get("dx", zero), chop * f.get("dy", zero)
    step = 2.0 * spacing
    tx = np.stack([step + _central(dx, 1), _central(dy, 1), _central(f["h"], 1)], axis=-1) / step
    ty = np.stack([_central(dx, 0), step + _central(dy, 0), _central(f["h"], 0)], axis=-1) / step
    return tx, ty


def jacobian(f: dict[str, np.ndarray], chop: float, spacing: float, spectral: bool) -> np.ndarray:
    if chop == 0.0:
        return np.ones_like(next(iter(f.values())))
    if spectral:
        dxx, dyy, dxy = (chop * f[n] for n in ("dxx", "dyy", "dxy"))
        return (1.0 + dxx) * (1.0 + dyy) - dxy * dxy
    tx, ty = tangents({"h": np.zeros_like(f["dx"]), **f}, chop, spacing, spectral)
    return tx[..., 0] * ty[..., 1] - tx[..., 1] * ty[..., 0]


def normal(f: dict[str, np.ndarray], chop: float, spacing: float, spectral: bool) -> np.ndarray:
    tx, ty = tangents(f, chop, spacing, spectral)
    n = np.cross(tx, ty)
    return n / np.linalg.norm(n, axis=-1, keepdims=True)


def assemble(
    f: dict[str, np.ndarray],
    outputs: frozenset[str],
    chop: float,
    spacing: float,
    spectral: bool,
    foam: tuple[FoamMix, np.ndarray, np.ndarray, float, float] | None = None,
) -> dict[str, np.ndarray]:
    """Requested outputs from the fields. foam = (mix, F0, F1, threshold, saturation)."""
    out: dict[str, np.ndarray] = {}
    if "height" in outputs:
        out["height"] = f["h"]
    if "displacement" in outputs:
        out["displacement"] = np.stack([chop * f["dx"], chop * f["dy"], f["h"]], axis=-1)
    if "normal" in outputs:
        out["normal"] = normal(f, chop, spacing, spectral)
    if {"jacobian", "foam"} & outputs:
        j = jacobian(f, chop, spacing, spectral)
        if "jacobian" in outputs:
            out["jacobian"] = j
        if "foam" in outputs and foam is not None:
            mix, f0, f1, threshold, saturation = foam
            history = mix.weights[0] * f0 + mix.weights[1] * f1
            out["foam"] = mix.carry * history + (1.0 - mix.carry) * foam_source(j, threshold, saturation)
    return out
