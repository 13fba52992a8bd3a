// The coarsest cascade read at three random translations and blended keeping the variance, so that it
// never repeats: the twin of service/whitecap/render/tiling.py (the shaders' tilingReads is the GLSL).
export const TILING_CELL = 0.61;  // lattice spacing, in patches of the coarsest cascade
export const TILING_LATTICE = 64;  // cells per period of the lattice
export const TILING_GAIN = Math.sqrt(3);  // the most a blend can exceed its reads by

export function latticeHash(i, j) {
  let h = (Math.imul(i, 0x8DA6B343) ^ Math.imul(j, 0xD8163841)) >>> 0;
  h = (h ^ (h >>> 13)) >>> 0;
  h = Math.imul(h, 0x85EBCA6B) >>> 0;
  return (h ^ (h >>> 16)) >>> 0;
}

const mod = (x, p) => ((x % p) + p) % p;

// The render-space origin at world (x, y) in lattice cells, modulo the lattice.
export function tilingOrigin(x, y, patch) {
  return [mod(x / (TILING_CELL * patch), TILING_LATTICE), mod(y / (TILING_CELL * patch), TILING_LATTICE)];
}

// [{weight, shift: [dx, dy]}] x 3 at render-space (bx, by).
export function tilingReads(bx, by, origin, patch) {
  const cells = [bx / (TILING_CELL * patch) + origin[0], by / (TILING_CELL * patch) + origin[1]];
  const corner = cells.map(Math.floor);
  const [fx, fy] = [cells[0] - corner[0], cells[1] - corner[1]];
  const steps = [[0, 0], fx > fy ? [1, 0] : [0, 1], [1, 1]];
  const weights = [1 - Math.max(fx, fy), Math.abs(fx - fy), Math.min(fx, fy)];
  return steps.map(([a, b], k) => {
    const [i, j] = [mod(corner[0] + a, TILING_LATTICE), mod(corner[1] + b, TILING_LATTICE)];
    return { weight: weights[k], shift: [patch * (latticeHash(i, j) / 4294967296), patch * (latticeHash(i + TILING_LATTICE, j) / 4294967296)] };
  });
}
