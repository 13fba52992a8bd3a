// The clear sky of service/whitecap/render/sky.py: Preetham, Shirley and Smits' daylight model (1999), the
// sun dimmed by the air it crosses, and the sky's latitude-longitude map (row 0 = zenith, column 0 = +x).
export const RAYLEIGH_DEPTH = [0.0464, 0.108, 0.265];
export const MIE_DEPTH = 0.012;
export const SUN_IRRADIANCE = 20.0;
export const SUN_SOLID_ANGLE = 6.8e-5;
export const HORIZON_AIRMASS = 0.04;
export const SKY_MAP_SIZE = [128, 256];

export const TURBIDITY = 2.5;
const PEREZ_SLOPE = [[0.1787, -0.0193, -0.0167], [-0.3554, -0.0665, -0.0950], [-0.0227, -0.0004, -0.0079],
  [0.1206, -0.0641, -0.0441], [-0.0670, -0.0033, -0.0109]];
const PEREZ_OFFSET = [[-1.4630, -0.2592, -0.2608], [0.4275, 0.0008, 0.0092], [5.3251, 0.2125, 0.2102],
  [-2.5771, -0.8989, -1.6537], [0.3703, 0.0452, 0.0529]];
const ZENITH_X = [[0.00166, -0.00375, 0.00209, 0.0], [-0.02903, 0.06377, -0.03202, 0.00394], [0.11693, -0.21196, 0.06052, 0.25886]];
const ZENITH_Y = [[0.00275, -0.00610, 0.00317, 0.0], [-0.04214, 0.08970, -0.04153, 0.00516], [0.15346, -0.26756, 0.06670, 0.26688]];
export const XYZ_TO_RGB = [[3.2406, -1.5372, -0.4986], [-0.9689, 1.8758, 0.0415], [0.0557, -0.2040, 1.0570]];
export const LUMINANCE_UNIT = 8.0;
export const HORIZON_COSINE = 0.01;
const TWILIGHT = 6.0;
// A..E of Perez's F, each for (Y, x, y)
export const PEREZ = PEREZ_SLOPE.map((row, i) => row.map((slope, j) => slope * TURBIDITY + PEREZ_OFFSET[i][j]));

const airmass = (z) => 1 / (Math.max(z, 0) + HORIZON_AIRMASS);
const clamp = (x, lo, hi) => Math.min(Math.max(x, lo), hi);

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

export function perez(cosTheta, gamma, cosGamma) {
  const [a, b, c, d, e] = PEREZ;
  return [0, 1, 2].map((k) => (1 + a[k] * Math.exp(b[k] / (Math.max(cosTheta, 0) + HORIZON_COSINE)))
    * (1 + c[k] * Math.exp(d[k] * gamma) + e[k] * cosGamma * cosGamma));
}

// (Y, x, y) at the zenith over F(0, theta_sun), Y in radiance units (sky.py's sky_zenith).
export function skyZenith(sun) {
  const t = TURBIDITY;
  const theta = Math.acos(clamp(sun[2], 0, 1));
  const chi = (4 / 9 - t / 120) * (Math.PI - 2 * theta);
  const luminance = ((4.0453 * t - 4.9710) * Math.tan(chi) - 0.2155 * t + 2.4192) / LUMINANCE_UNIT;
  const fade = clamp(1 + (Math.asin(clamp(sun[2], -1, 0)) * 180) / Math.PI / TWILIGHT, 0, 1);
  const powers = [theta ** 3, theta ** 2, theta, 1];
  const turbidity = [t * t, t, 1];
  const chromaticity = (m) => turbidity.reduce((sum, w, i) => sum + w * m[i].reduce((s, c, j) => s + c * powers[j], 0), 0);
  const norm = perez(1, theta, Math.cos(theta));
  return [luminance * fade, chromaticity(ZENITH_X), chromaticity(ZENITH_Y)].map((v, k) => v / norm[k]);
}

function xyyToRgb([luminance, x, y]) {
  const xyz = [(x / y) * luminance, luminance, ((1 - x - y) / y) * luminance];
  return XYZ_TO_RGB.map((row) => Math.max(row[0] * xyz[0] + row[1] * xyz[1] + row[2] * xyz[2], 0));
}

export function skyRadiance(direction, sun, zenith = skyZenith(sun)) {
  const mu = clamp(direction[0] * sun[0] + direction[1] * sun[1] + direction[2] * sun[2], -1, 1);
  const f = perez(direction[2], Math.acos(mu), mu);
  return xyyToRgb(zenith.map((z, k) => z * f[k]));
}

// RGBA float32 texels of the map, and the sky's irradiance on a level surface (pi x upper-half mean).
export function skyMap(sun, [rows, columns] = SKY_MAP_SIZE) {
  const texels = new Float32Array(rows * columns * 4);
  const upper = [0, 0, 0];
  const zenith = skyZenith(sun);
  for (let r = 0; r < rows; r++) {
    const polar = ((r + 0.5) / rows) * Math.PI;
    for (let c = 0; c < columns; c++) {
      const azimuth = ((c + 0.5) / columns) * 2 * Math.PI;
      const d = [Math.sin(polar) * Math.cos(azimuth), Math.sin(polar) * Math.sin(azimuth), Math.cos(polar)];
      const radiance = skyRadiance(d, sun, zenith);
      texels.set([...radiance, 1], (r * columns + c) * 4);
      if (r < rows / 2) radiance.forEach((value, i) => { upper[i] += value; });
    }
  }
  const count = (rows / 2) * columns;
  return { texels, rows, columns, irradiance: upper.map((sum) => (Math.PI * sum) / count) };
}
