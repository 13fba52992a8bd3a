// The procedural sky of service/whitecap/render/sky.py: single scattering in a flat, homogeneous
// atmosphere, and its latitude-longitude map (row 0 = zenith, column 0 = azimuth 0 = +x).
export const RAYLEIGH_DEPTH = [0.0464, 0.108, 0.265];
export const MIE_DEPTH = 0.012;
export const MIE_G = 0.76;
export const SUN_IRRADIANCE = 20.0;
export const SUN_SOLID_ANGLE = 6.8e-5;
export const HORIZON_AIRMASS = 0.04;
export const SKY_MAP_SIZE = [128, 256];

const airmass = (z) => 1 / (Math.max(z, 0) + HORIZON_AIRMASS);

export function sunDirection(elevation, azimuth) {
  const e = (elevation * Math.PI) / 180;
  const a = (azimuth * Math.PI) / 180;
  return [Math.cos(e) * Math.cos(a), Math.cos(e) * Math.sin(a), Math.sin(e)];
}

export function sunTransmittance(sun) {
  return RAYLEIGH_DEPTH.map((r) => Math.exp(-(r + MIE_DEPTH) * airmass(sun[2])));
}

export function sunIrradiance(sun) {
  return sunTransmittance(sun).map((t) => SUN_IRRADIANCE * t);
}

export function skyRadiance(direction, sun) {
  const mu = Math.max(-1, Math.min(1, direction[0] * sun[0] + direction[1] * sun[1] + direction[2] * sun[2]));
  const rayleigh = (3 / (16 * Math.PI)) * (1 + mu * mu);
  const mie = (1 - MIE_G * MIE_G) / (4 * Math.PI * (1 + MIE_G * MIE_G - 2 * MIE_G * mu) ** 1.5);
  const transmittance = sunTransmittance(sun);
  return RAYLEIGH_DEPTH.map((r, i) => {
    const depth = r + MIE_DEPTH;
    const scattered = (rayleigh * r + mie * MIE_DEPTH) / depth;
    const column = 1 - Math.exp(-depth * airmass(direction[2]));
    return SUN_IRRADIANCE * Math.sqrt(transmittance[i]) * scattered * column;
  });
}

// RGBA float32 texels of the map, and the sky's irradiance on a level surface (pi x upper-half mean).
export function skyMap(sun, [rows, columns] = SKY_MAP_SIZE) {
  const texels = new Float32Array(rows * columns * 4);
  const upper = [0, 0, 0];
  for (let r = 0; r < rows; r++) {
    const polar = ((r + 0.5) / rows) * Math.PI;
    for (let c = 0; c < columns; c++) {
      const azimuth = ((c + 0.5) / columns) * 2 * Math.PI;
      const d = [Math.sin(polar) * Math.cos(azimuth), Math.sin(polar) * Math.sin(azimuth), Math.cos(polar)];
      const radiance = skyRadiance(d, sun);
      texels.set([...radiance, 1], (r * columns + c) * 4);
      if (r < rows / 2) radiance.forEach((value, i) => { upper[i] += value; });
    }
  }
  const count = (rows / 2) * columns;
  return { texels, rows, columns, irradiance: upper.map((sum) => (Math.PI * sum) / count) };
}
