"""A vectorised triangle rasteriser with a depth test, for the NumPy renderer: what the GPU does
between the vertex and the fragment shader. Pixel centres at (i + 0.5, j + 0.5); attributes are
interpolated perspective-correctly."""

from dataclasses import dataclass

import numpy as np

CANDIDATES_PER_CHUNK = 1 << 22  # pixel tests held in memory at once


@dataclass(frozen=True)
class Coverage:
    triangle: np.ndarray  # (H, W) int64, -1 where nothing was drawn
    weights: np.ndarray  # (H, W, 3) perspective-correct barycentric weights

    def interpolate(self, triangles: np.ndarray, values: np.ndarray) -> np.ndarray:
        """Vertex values (V, ...) at covered pixels, (K, ...) in the order of np.nonzero(mask)."""
        mask = self.triangle >= 0
        corners = triangles[self.triangle[mask]]
        w = self.weights[mask]
        w = w.reshape(w.shape + (1,) * (values.ndim - 1))
        return sum(w[:, i] * values[corners[:, i]] for i in range(3))

    @property
    def mask(self) -> np.ndarray:
        return self.triangle >= 0


def rasterize(screen: np.ndarray, depth: np.ndarray, inv_w: np.ndarray, triangles: np.ndarray,
              width: int, height: int) -> Coverage:
    """screen (V, 2) pixel coordinates, depth (V,) NDC z, inv_w (V,) 1/w_clip (> 0 for visible vertices),
    triangles (T, 3) vertex indices. The nearest triangle wins each pixel."""
    front = np.all(inv_w[triangles] > 0.0, axis=1) & np.all(np.abs(depth[triangles]) <= 1.0, axis=1)
    tris = triangles[front]
    xy = screen[tris]  # (T, 3, 2)
    lo = np.floor(xy.min(axis=1) - 0.5).astype(np.int64) + 1
    hi = np.floor(xy.max(axis=1) - 0.5).astype(np.int64)
    lo = np.maximum(lo, 0)
    hi = np.minimum(hi, [width - 1, height - 1])
    extent = np.max(hi - lo + 1, axis=1)
    area = _edge(xy[:, 0], xy[:, 1], xy[:, 2])
    keep = (extent > 0) & (np.abs(area) > 1e-12)
    found: list[tuple[np.ndarray, ...]] = []
    for size in _bins(int(extent[keep].max()) if keep.any() else 0):
        chosen = np.nonzero(keep & (extent <= size) & (extent > size // 2))[0]
        step = max(1, CANDIDATES_PER_CHUNK // (size * size))
        for start in range(0, len(chosen), step):
            found.append(_candidates(chosen[start:start + step], size, lo, hi, xy, area, depth, tris, width))
    return _resolve(found, tris, np.nonzero(front)[0], inv_w, width, height)


def _bins(largest: int) -> list[int]:
    sizes, size = [], 1
    while size < largest:
        size *= 2
        sizes.append(size)
    return [1] + sizes if largest >= 1 else []


def _edge(a: np.ndarray, b: np.ndarray, p: np.ndarray) -> np.ndarray:
    return (b[..., 0] - a[..., 0]) * (p[..., 1] - a[..., 1]) - (b[..., 1] - a[..., 1]) * (p[..., 0] - a[..., 0])


def _candidates(chosen, size, lo, hi, xy, area, depth, tris, width):
    offsets = np.arange(size)
    px = lo[chosen, 0, None, None] + offsets[None, None, :]
    py = lo[chosen, 1, None, None] + offsets[None, :, None]
    px, py = np.broadcast_arrays(px, py)
    inside_box = (px <= hi[chosen, 0, None, None]) & (py <= hi[chosen, 1, None, None])
    centre = np.stack([px + 0.5, py + 0.5], axis=-1).astype(float)
    tri_xy = xy[chosen][:, None, None]
    a = area[chosen][:, None, None]
    l0 = _edge(tri_xy[..., 1, :], tri_xy[..., 2, :], centre) / a
    l1 = _edge(tri_xy[..., 2, :], tri_xy[..., 0, :], centre) / a
    l2 = 1.0 - l0 - l1
    inside = inside_box & (l0 >= -1e-9) & (l1 >= -1e-9) & (l2 >= -1e-9)
    t_idx = np.broadcast_to(chosen[:, None, None], inside.shape)[inside]
    l = np.stack([l0[inside], l1[inside], l2[inside]], axis=-1)
    z = np.sum(l * depth[tris[t_idx]], axis=-1)
    return py[inside] * width + px[inside], t_idx, l, z


def _resolve(found, tris, index, inv_w, width, height) -> Coverage:
    triangle = np.full(height * width, -1, np.int64)
    weights = np.zeros((height * width, 3))
    if found:
        pixel, t_idx, l, z = (np.concatenate(part) for part in zip(*found))
        order = np.lexsort((z, pixel))
        pixel, t_idx, l = pixel[order], t_idx[order], l[order]
        first = np.concatenate([[True], pixel[1:] != pixel[:-1]]) if len(pixel) else np.zeros(0, bool)
        pixel, t_idx, l = pixel[first], t_idx[first], l[first]
        perspective = l * inv_w[tris[t_idx]]
        weights[pixel] = perspective / perspective.sum(axis=1, keepdims=True)
        triangle[pixel] = index[t_idx]
    return Coverage(triangle.reshape(height, width), weights.reshape(height, width, 3))
