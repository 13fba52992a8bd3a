// The water's optics and the glint's slope variances: the twin of Optics, cox_munk and roughness in
// service/whitecap/render/lighting.py.
export const OPTICS = {
  extinction: [0.40, 0.07, 0.05],
  scatterAlbedo: [0.002, 0.012, 0.020],
  bottomAlbedo: [0.45, 0.40, 0.30],
  foamAlbedo: 0.85,
  exposure: 1.2,
};
export const FOAM_CELL = [6.0, 1.2];  // m along and across the wind, of the foam's streaks (foam_detail.py)
export const FOAM_LATTICE = 256;  // cells per period of the streak lattice
const MIN_SLOPE_VARIANCE = 2e-4;
const GRAVITY = 9.81;

export function coxMunk(windSpeed, windDirection) {
  const [upwind, crosswind] = [3.16e-3 * windSpeed, 0.003 + 1.92e-3 * windSpeed];
  const a = (windDirection * Math.PI) / 180;
  const [c, s] = [Math.cos(a), Math.sin(a)];
  return [upwind * c * c + crosswind * s * s, upwind * s * s + crosswind * c * c];
}

// The sea's wind, or that of a fully developed Pierson-Moskowitz sea of this Hs (Hs = 0.21 U^2 / g).
export function windFor(windSpeed, hs) {
  return windSpeed ?? Math.sqrt(Math.max(hs, 0) * GRAVITY / 0.21);
}

// The foam lattice's axes (along, across the wind) as a column-major mat2, and the origin at world (x, y)
// in lattice cells modulo the lattice (foam_detail.py's wind_axes and lattice_offset).
export function foamLattice(windDirection, x, y) {
  const a = (windDirection * Math.PI) / 180;
  const [c, s] = [Math.cos(a), Math.sin(a)];
  const mod = (v) => ((v % FOAM_LATTICE) + FOAM_LATTICE) % FOAM_LATTICE;
  return { axes: [c, s, -s, c], offset: [mod((c * x + s * y) / FOAM_CELL[0]), mod((-s * x + c * y) / FOAM_CELL[1])] };
}

// shown: [[sx, sy]] per cascade drawn; dropped: [sx, sy] summed over those left out.
export function roughnessFloor(shown, dropped, windSpeed, windDirection) {
  const total = coxMunk(windSpeed, windDirection);
  return total.map((t, i) => {
    const tiles = shown.reduce((sum, s) => sum + s[i], 0) + dropped[i];
    const tail = Math.max(t - tiles, 0.05 * t);
    return Math.max(tail + dropped[i], MIN_SLOPE_VARIANCE);
  });
}
