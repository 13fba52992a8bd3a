"""Float64 surface quantities from spectral fields (MATH.md §Normals, §Jacobian, §Foam): the reference
twin of kernels/normals.h and kernels/foam.cl."""

import numpy as np

from whitecap.foam import FoamMix


def foam_source(jacobian: np.ndarray, threshold: float, ramp: float) -> np.ndarray:
    """How strongly the surface breaks: 0 above the threshold, 1 from `ramp` below it (MATH.md §Foam)."""
    return np.clip((threshold - jacobian) / ramp, 0.0, 1.0)


def bilinear(tile: np.ndarray, patch: float, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """A periodic tile (N, N) or (N, N, C) of side `patch` at world positions, bilinearly."""
    n = tile.shape[0]
    u, v = np.mod(x, patch) * (n / patch), np.mod(y, patch) * (n / patch)
    i0, j0 = np.floor(u).astype(int) % n, np.floor(v).astype(int) % n
    fu, fv = u - np.floor(u), v - np.floor(v)
    i1, j1 = (i0 + 1) % n, (j0 + 1) % n
    if tile.ndim == 3:
        fu, fv = fu[..., None], fv[..., None]
    top = tile[j0, i0] * (1 - fu) + tile[j0, i1] * fu
    bottom = tile[j1, i0] * (1 - fu) + tile[j1, i1] * fu
    return top * (1 - fv) + bottom * fv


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
    return strain_jacobian(strain(f, chop, spacing, spectral))


def strain(f: dict[str, np.ndarray], chop: float, spacing: float, spectral: bool) -> np.ndarray:
    """(N, N, 4): the gradient of the horizontal displacement, (tx.x - 1, ty.y - 1, tx.y, ty.x) of the
    tangents, whose sums over cascades give the whole surface's Jacobian (kernels/foam.cl)."""
    if chop == 0.0:
        return np.zeros((*next(iter(f.values())).shape, 4))
    if spectral:
        dxx, dyy, dxy = (chop * f[n] for n in ("dxx", "dyy", "dxy"))
        return np.stack([dxx, dyy, dxy, dxy], axis=-1)
    dx, dy = chop * f["dx"], chop * f["dy"]
    return np.stack([_central(dx, 1), _central(dy, 0), _central(dy, 1), _central(dx, 0)], axis=-1) / (2.0 * spacing)


def strain_jacobian(total: np.ndarray) -> np.ndarray:
    """J = (1 + A)(1 + B) - C D of summed strains (A, B, C, D)."""
    return (1.0 + total[..., 0]) * (1.0 + total[..., 1]) - total[..., 2] * total[..., 3]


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
) -> dict[str, np.ndarray]:
    """The requested outputs of one cascade from its fields, foam aside (whole_surface_foam)."""
    out: dict[str, np.ndarray] = {}
    if "height" in outputs:
        out["height"] = f["h"]
    if "displacement" in outputs:
        out["displacement"] = np.stack([chop * f["dx"], chop * f["dy"], f["h"]], axis=-1)
    if "normal" in outputs:
        out["normal"] = normal(f, chop, spacing, spectral)
    if "jacobian" in outputs:
        out["jacobian"] = jacobian(f, chop, spacing, spectral)
    return out


def foam_of(mix: FoamMix, f0: np.ndarray, f1: np.ndarray, source: np.ndarray) -> np.ndarray:
    """A frame's foam: the history decayed since its last step, or the breaking now, whichever is more."""
    return np.maximum(mix.carry * (mix.weights[0] * f0 + mix.weights[1] * f1), source)
