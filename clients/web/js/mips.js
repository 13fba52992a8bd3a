// Mip pyramids built on the CPU, the twin of service/whitecap/render/mips.py: level l halves level l-1 by
// 2x2 box averages (a side already 1 long is kept), down to 1 x 1. The shaders read them with textureLod
// at a footprint computed the same way in both renderers, so the two filter alike.
export function halve({ width, height, components, data }) {
  const w = Math.max(width >> 1, 1);
  const h = Math.max(height >> 1, 1);
  const [sx, sy] = [width > 1 ? 2 : 1, height > 1 ? 2 : 1];
  const out = new Float32Array(w * h * components);
  const scale = 1 / (sx * sy);
  for (let j = 0; j < h; j++) {
    for (let i = 0; i < w; i++) {
      for (let k = 0; k < components; k++) {
        let sum = 0;
        for (let b = 0; b < sy; b++) for (let a = 0; a < sx; a++) sum += data[((j * sy + b) * width + i * sx + a) * components + k];
        out[(j * w + i) * components + k] = sum * scale;
      }
    }
  }
  return { width: w, height: h, components, data: out };
}

// [level 0, level 1, ..., 1 x 1]; width and height must be powers of two.
export function pyramid(level) {
  const levels = [level];
  while (levels[levels.length - 1].width > 1 || levels[levels.length - 1].height > 1) levels.push(halve(levels[levels.length - 1]));
  return levels;
}

export const levelCount = (size) => Math.log2(size) + 1;
