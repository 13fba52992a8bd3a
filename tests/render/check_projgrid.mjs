// Runs the viewer's projected-grid module on the shared vectors; prints one JSON line with the worst
// relative error per quantity. Usage: node check_projgrid.mjs VECTORS.json
import { readFileSync } from 'node:fs';
import { projectedGrid } from '../../clients/web/js/projgrid.js';
import { rows } from '../../clients/web/js/mat4.js';

const MATRICES = new Set(['view', 'projection', 'viewProjection', 'projectorView', 'range', 'projector']);

function flatten(value) {
  if (value === null) return null;
  if (typeof value === 'number') return [value];
  return Array.from(value).flatMap((v) => flatten(v));
}

function relative(expected, got) {
  if (expected === null || got === null) return expected === got ? 0 : Infinity;
  const a = flatten(expected);
  const b = flatten(got);
  if (a.length !== b.length) return Infinity;
  const scale = Math.max(...a.map(Math.abs), 1e-300);
  return Math.max(...a.map((x, i) => Math.abs(x - b[i]) / scale));
}

const { cases } = JSON.parse(readFileSync(process.argv[2], 'utf8'));
const worst = {};
cases.forEach(({ camera, bounds, expected }) => {
  const grid = projectedGrid(camera, bounds);
  for (const [key, want] of Object.entries(expected)) {
    const value = grid[key];
    const got = MATRICES.has(key) && value !== null ? rows(value) : value;
    worst[key] = Math.max(worst[key] ?? 0, relative(want, got));
  }
});
console.log(JSON.stringify({ cases: cases.length, worst }));
