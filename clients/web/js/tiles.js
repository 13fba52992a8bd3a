// One time step's tiles per cascade, as the service sends them (float16 or float32, [iy][ix][k]),
// and what the CPU needs of them: height bounds, horizontal reach, the height under the eye and
// each cascade's mean-square slopes.
import { TILING_GAIN } from './tiling.js';

const HALF = (() => {
  const table = new Float32Array(65536);
  for (let h = 0; h < 65536; h++) {
    const sign = h & 0x8000 ? -1 : 1;
    const exponent = (h >> 10) & 0x1f;
    const mantissa = h & 0x3ff;
    if (exponent === 0) table[h] = sign * 2 ** -14 * (mantissa / 1024);
    else if (exponent === 31) table[h] = mantissa ? NaN : sign * Infinity;
    else table[h] = sign * 2 ** (exponent - 15) * (1 + mantissa / 1024);
  }
  return table;
})();

// A tile: {channel, cascade, width, height, components, dtype: 'f16'|'f32', data: Uint16Array|Float32Array}
export function makeTile(channel, cascade, width, height, components, dtype, buffer, offset, bytes) {
  const data = dtype === 'f16' ? new Uint16Array(buffer, offset, bytes / 2) : new Float32Array(buffer, offset, bytes / 4);
  return { channel, cascade, width, height, components, dtype, data };
}

export function valueAt(tile, index) {
  return tile.dtype === 'f16' ? HALF[tile.data[index]] : tile.data[index];
}

// The tile's values as float32 (float16 decoded).
export function floats(tile) {
  if (tile.dtype !== 'f16') return tile.data;
  const out = new Float32Array(tile.data.length);
  for (let i = 0; i < out.length; i++) out[i] = HALF[tile.data[i]];
  return out;
}

export function finite(tile) {
  for (let i = 0; i < tile.data.length; i++) if (!Number.isFinite(valueAt(tile, i))) return false;
  return true;
}

// {lower, upper, reach} of the displacement tiles of the cascades drawn, the coarsest (first) widened by
// what its blended reads can reach (tiling.js).
export function bounds(displacements) {
  let [lower, upper, reach] = [0, 0, 0];
  displacements.forEach((tile, index) => {
    const gain = index === 0 ? TILING_GAIN : 1;
    let [lo, hi, far] = [Infinity, -Infinity, 0];
    for (let i = 0; i < tile.data.length; i += 3) {
      const h = valueAt(tile, i + 2);
      lo = Math.min(lo, h);
      hi = Math.max(hi, h);
      far = Math.max(far, Math.abs(valueAt(tile, i)), Math.abs(valueAt(tile, i + 1)));
    }
    lower += gain * lo;
    upper += gain * hi;
    reach += gain * far;
  });
  return { lower: Math.min(lower, 0), upper: Math.max(upper, 0), reach };
}

// Bilinear, periodic read of component k at world (x, y), like whitecap.ocean.bilinear.
export function sample(tile, patch, x, y, k) {
  const n = tile.width;
  const u = (((x % patch) + patch) % patch) * (n / patch);
  const v = (((y % patch) + patch) % patch) * (n / patch);
  const i0 = Math.floor(u) % n;
  const j0 = Math.floor(v) % n;
  const [fu, fv] = [u - Math.floor(u), v - Math.floor(v)];
  const [i1, j1] = [(i0 + 1) % n, (j0 + 1) % n];
  const at = (i, j) => valueAt(tile, (j * n + i) * tile.components + k);
  const top = at(i0, j0) * (1 - fu) + at(i1, j0) * fu;
  const bottom = at(i0, j1) * (1 - fu) + at(i1, j1) * fu;
  return top * (1 - fv) + bottom * fv;
}

// Slope x, y and their squares (4 per texel) of a normal tile, whose mip levels give each pixel its mean
// slope and, as E[s^2] - E[s]^2, the variance the level averaged away (lighting.py's slope_moments).
export function slopeMoments(tile) {
  const values = floats(tile);
  const out = new Float32Array((values.length / 3) * 4);
  for (let i = 0, o = 0; i < values.length; i += 3, o += 4) {
    const nz = Math.max(values[i + 2], 1e-3);
    const [x, y] = [-values[i] / nz, -values[i + 1] / nz];
    out.set([x, y, x * x, y * y], o);
  }
  return out;
}

// Mean-square slopes [x, y] of a normal tile: slope = -n_xy / n_z.
export function slopeVariance(tile) {
  let [sx, sy] = [0, 0];
  const count = tile.data.length / 3;
  for (let i = 0; i < tile.data.length; i += 3) {
    const nz = Math.max(valueAt(tile, i + 2), 1e-3);
    const x = valueAt(tile, i) / nz;
    const y = valueAt(tile, i + 1) / nz;
    sx += x * x;
    sy += y * y;
  }
  return [sx / count, sy / count];
}
