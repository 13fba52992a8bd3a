// The air between the eye and the sea, and the Earth's curve (service/whitecap/render/atmosphere.py): what
// the shaders take as uniforms for an eye at this altitude.
import { MIE_DEPTH, RAYLEIGH_DEPTH } from './sky.js';

export const EARTH_RADIUS = 6.371e6;
const RAYLEIGH_HEIGHT = 8000.0;
const MIE_HEIGHT = 1200.0;

function meanDensity(altitude, scaleHeight) {
  const x = Math.max(altitude, 0) / scaleHeight;
  return x > 1e-6 ? -Math.expm1(-x) / x : 1 - 0.5 * x;
}

// beta per metre of a path between the sea and the eye, sin of the horizon's dip, 2Rh + h^2 and R + h.
export function atmosphere(altitude) {
  const h = Math.max(altitude, 0);
  const rayleigh = meanDensity(h, RAYLEIGH_HEIGHT) / RAYLEIGH_HEIGHT;
  const mie = (MIE_DEPTH * meanDensity(h, MIE_HEIGHT)) / MIE_HEIGHT;
  const reach = h * (2 * EARTH_RADIUS + h);
  const eyeRadius = EARTH_RADIUS + h;
  return { extinction: RAYLEIGH_DEPTH.map((r) => r * rayleigh + mie), dipSine: Math.sqrt(reach) / eyeRadius, reach, eyeRadius };
}
