// GLSL twin of service/whitecap/render/lighting.py, sky.py and atmosphere.py: the paper's water lighting
// I = (1 - W) (F L_sky + (1 - F) L_sea + I_sun) + W L_foam, W the pixel's whitecap coverage, the sky, and
// the air between the eye and the sea.
import { FOAM_CELL, FOAM_LATTICE } from '../optics.js';
import { HORIZON_COSINE, PEREZ, SUN_SOLID_ANGLE, XYZ_TO_RGB } from '../sky.js';

const glsl = (x) => (Number.isInteger(x) ? x.toFixed(1) : String(x));
const vec3 = (v) => `vec3(${v.map(glsl).join(', ')})`;
const COLUMNS = [0, 1, 2].map((j) => XYZ_TO_RGB.map((row) => row[j]));
const LUMA = [0.2126, 0.7152, 0.0722];

// The integer hash of the foam streaks' and the tiling's lattices (foam_detail.py's lattice_hash).
export const HASH = `
uint latticeHash(uint i, uint j) {
  uint h = (i * 0x8DA6B343u) ^ (j * 0xD8163841u);
  h ^= h >> 13u;
  h *= 0x85EBCA6Bu;
  h ^= h >> 16u;
  return h;
}
`;

export const LIGHTING = `${HASH}
const float PI = 3.14159265358979;
const float WATER_R0 = 0.02;
const float WATER_IOR = 1.333;
const float SUN_SOLID_ANGLE = ${glsl(SUN_SOLID_ANGLE)};
const vec3 PEREZ_A = ${vec3(PEREZ[0])};  // Perez's A..E for (Y, x, y)
const vec3 PEREZ_B = ${vec3(PEREZ[1])};
const vec3 PEREZ_C = ${vec3(PEREZ[2])};
const vec3 PEREZ_D = ${vec3(PEREZ[3])};
const vec3 PEREZ_E = ${vec3(PEREZ[4])};
const mat3 XYZ_TO_RGB = mat3(${COLUMNS.map(vec3).join(', ')});
const float HORIZON_COSINE = ${glsl(HORIZON_COSINE)};
const vec3 LUMA = ${vec3(LUMA)};

uniform sampler2D uSky;          // latitude-longitude map, row 0 = zenith, with its mip levels
uniform vec3 uSun;               // unit vector to the sun
uniform vec3 uSunIrradiance;     // L_sun Omega_sun at sea level
uniform vec3 uSkyIrradiance;     // on a level surface
uniform vec3 uExtinction;        // c of step 9, 1/m
uniform vec3 uScatterAlbedo;
uniform vec3 uBottomAlbedo;
uniform float uFoamAlbedo;
uniform float uExposure;
uniform float uDepth;            // sea floor, m; < 0: deep water
uniform vec3 uSkyZenith;         // Preetham's (Y, x, y) at the zenith over F(0, theta_sun)
uniform vec3 uHaze;              // extinction of the air between the sea and the eye, 1/m
uniform float uDipSine;          // sin of the horizon's dip below eye level
uniform float uReach;            // 2 R h + h^2, m^2
uniform float uEyeRadius;        // R + h, m

vec3 perez(float cosTheta, float gamma, float cosGamma) {
  return (1.0 + PEREZ_A * exp(PEREZ_B / (max(cosTheta, 0.0) + HORIZON_COSINE)))
       * (1.0 + PEREZ_C * exp(PEREZ_D * gamma) + PEREZ_E * cosGamma * cosGamma);
}

vec3 skyRadiance(vec3 d) {
  float mu = clamp(dot(d, uSun), -1.0, 1.0);
  vec3 yxy = uSkyZenith * perez(d.z, acos(mu), mu);
  vec3 xyz = vec3(yxy.y / yxy.z * yxy.x, yxy.x, (1.0 - yxy.y - yxy.z) / yxy.z * yxy.x);
  return max(XYZ_TO_RGB * xyz, 0.0);
}

// Aerial perspective: radiance from distance m along the unit ray d from the eye.
vec3 hazed(vec3 radiance, vec3 d, float distance) {
  vec3 horizontal = vec3(d.xy / max(length(d.xy), 1e-9), 0.0);
  vec3 transmittance = exp(-uHaze * distance);
  return radiance * transmittance + skyRadiance(horizontal) * (1.0 - transmittance);
}

// Distance to the sea's sphere along a ray going down at sin(down) > uDipSine.
float seaDistance(float down) {
  float root = sqrt(max(down * down - uDipSine * uDipSine, 0.0));
  return uReach / (uEyeRadius * max(down + root, 1e-9));
}

vec3 sunDisc(vec3 d) {
  return dot(d, uSun) > cos(radians(0.27)) ? uSunIrradiance / SUN_SOLID_ANGLE : vec3(0.0);
}

vec3 skyMap(vec3 d, float lod) {
  float polar = acos(clamp(d.z, -1.0, 1.0)) / PI;
  float azimuth = fract(atan(d.y, d.x) / (2.0 * PI));
  return textureLod(uSky, vec2(azimuth, polar), lod).rgb;
}

// Level of the sky map whose texels span the reflected rays' spread, 2 sigma radians.
float skyLod(float sigma) {
  return log2(max(2.0 * sigma * float(textureSize(uSky, 0).y) / PI, 1e-6));
}

float schlick(float c) { return WATER_R0 + (1.0 - WATER_R0) * pow(1.0 - clamp(c, 0.0, 1.0), 5.0); }

// Schlick's Fresnel averaged over slopes of deviation sigma along the view (Bruneton et al. 2010's fit).
float meanFresnel(float c, float sigma) {
  float grazing = pow(1.0 - clamp(c, 0.0, 1.0), 5.0 * exp(-2.69 * sigma)) / (1.0 + 22.7 * pow(sigma, 1.5));
  return WATER_R0 + (1.0 - WATER_R0) * grazing;
}

float erfcApprox(float x) { return 2.0 * exp(-x * x) / (2.319 * x + sqrt(4.0 + 1.52 * x * x)); }

float smithLambda(float c, float sigma2) {
  float a = c / sqrt(max(1.0 - c * c, 1e-12) * 2.0 * sigma2);
  return max((exp(-a * a) - a * sqrt(PI) * erfcApprox(a)) / (2.0 * a * sqrt(PI)), 0.0);
}

float projectedVariance(vec3 d, vec3 tx, vec3 ty, vec2 sigma2) {
  float x = dot(d, tx);
  float y = dot(d, ty);
  float cos2 = x * x / max(x * x + y * y, 1e-12);
  return sigma2.x * cos2 + sigma2.y * (1.0 - cos2);
}

void tangentFrame(vec3 n, out vec3 tx, out vec3 ty) {
  ty = normalize(cross(n, vec3(1.0, 0.0, 0.0)));
  tx = cross(ty, n);
}

// Eq. 30 without L_sun Omega_sun (Bruneton's Gaussian-slope BRDF), not cut where n faces away from the sun.
float glint(vec3 n, vec3 v, vec3 l, vec2 sigma2) {
  vec3 tx, ty;
  tangentFrame(n, tx, ty);
  vec3 h = normalize(v + l);
  float hz = max(dot(h, n), 1e-4);
  float zx = dot(h, tx) / hz;
  float zy = dot(h, ty) / hz;
  float p = exp(-0.5 * (zx * zx / sigma2.x + zy * zy / sigma2.y)) / (2.0 * PI * sqrt(sigma2.x * sigma2.y));
  float zl = max(dot(l, n), 0.01);
  float zv = max(dot(v, n), 0.01);
  float shadow = 1.0 + smithLambda(zl, projectedVariance(l, tx, ty, sigma2))
                     + smithLambda(zv, projectedVariance(v, tx, ty, sigma2));
  return schlick(dot(v, h)) * p / (4.0 * hz * hz * hz * hz * zv * shadow);
}

float refractUp(vec3 v, vec3 n) {
  float cosI = clamp(dot(v, n), 0.0, 1.0);
  float cosT = sqrt(1.0 - (1.0 - cosI * cosI) / (WATER_IOR * WATER_IOR));
  vec3 t = -v / WATER_IOR + (cosI / WATER_IOR - cosT) * n;
  return max(abs(t.z), 0.05);
}

// Step 9: in-scatter e^{-c s0} (1 - e^{-c(1+d)l}) / (1+d), plus the sea floor when there is one.
vec3 seaRadiance(float level, float d, vec3 down) {
  float below = max(-level, -2.0);
  vec3 spread = vec3(1.0);
  vec3 bottom = vec3(0.0);
  if (uDepth >= 0.0) {
    float len = max(uDepth - below, 0.0) / d;
    spread = 1.0 - exp(-uExtinction * (1.0 + d) * len);
    bottom = uBottomAlbedo / PI * down * exp(-uExtinction * (below + len * d + len));
  }
  return uScatterAlbedo * down * exp(-uExtinction * below) * spread / (1.0 + d) + bottom;
}

vec3 foamRadiance(vec3 n) {
  return uFoamAlbedo / PI * (uSunIrradiance * max(dot(n, uSun), 0.0) + uSkyIrradiance);
}

// sigma2: every slope variance in the BRDF; foam: the pixel's whitecap coverage in [0, 1].
vec3 shadeWater(vec3 n, vec2 sigma2, vec3 v, float level, float foam) {
  vec3 tx, ty;
  tangentFrame(n, tx, ty);
  float sigmaV = sqrt(projectedVariance(v, tx, ty, sigma2));
  float cosV = clamp(dot(v, n), 0.0, 1.0);
  float fresnel = meanFresnel(cosV, sigmaV);
  vec3 reflected = 2.0 * cosV * n - v;
  reflected.z = abs(reflected.z);
  vec3 down = uSunIrradiance * max(uSun.z, 0.0) + uSkyIrradiance;
  vec3 water = fresnel * skyMap(normalize(reflected), skyLod(sigmaV))
             + (1.0 - fresnel) * seaRadiance(level, refractUp(v, n), down)
             + glint(n, v, uSun, sigma2) * uSunIrradiance;
  return mix(water, foamRadiance(n), clamp(foam, 0.0, 1.0));
}

// Foam below the foam tile's texel (service/whitecap/render/foam_detail.py): value noise on a lattice
// stretched along the wind, made uniform by its quantiles; white where it is below the coverage.
const vec2 FOAM_CELL = vec2(${FOAM_CELL[0].toFixed(6)}, ${FOAM_CELL[1].toFixed(6)});
const float FOAM_LATTICE = ${FOAM_LATTICE.toFixed(1)};
const float FOAM_SOFTNESS = 0.12;
const int NOISE_TABLE = 14;
const float NOISE_LEVELS[NOISE_TABLE] = float[](0.0, 0.002, 0.005, 0.01, 0.02, 0.035, 0.05, 0.075, 0.1, 0.15, 0.2, 0.3, 0.4, 0.5);
const float NOISE_QUANTILES[NOISE_TABLE] = float[](0.0, 0.0298, 0.047, 0.066, 0.0933, 0.1234, 0.1474, 0.1805, 0.2085,
                                                   0.2569, 0.2985, 0.3716, 0.4372, 0.5);

float valueNoise(vec2 q) {
  vec2 i = floor(q);
  vec2 f = q - i;
  f = f * f * (3.0 - 2.0 * f);
  uvec2 a = uvec2(mod(i, FOAM_LATTICE));
  uvec2 b = uvec2(mod(i + 1.0, FOAM_LATTICE));
  float scale = 1.0 / 4294967296.0;
  float top = mix(float(latticeHash(a.x, a.y)), float(latticeHash(b.x, a.y)), f.x) * scale;
  float bottom = mix(float(latticeHash(a.x, b.y)), float(latticeHash(b.x, b.y)), f.x) * scale;
  return mix(top, bottom, f.y);
}

float uniformNoise(float p) {
  float q = min(p, 1.0 - p);
  float level = 0.5;
  for (int k = 1; k < NOISE_TABLE; k++) {
    if (q <= NOISE_QUANTILES[k]) {
      float t = (q - NOISE_QUANTILES[k - 1]) / (NOISE_QUANTILES[k] - NOISE_QUANTILES[k - 1]);
      level = mix(NOISE_LEVELS[k - 1], NOISE_LEVELS[k], t);
      break;
    }
  }
  return p <= 0.5 ? level : 1.0 - level;
}

// axes: columns along and across the wind; reduced: the origin in lattice cells, modulo the lattice.
float foamDetail(vec2 base, mat2 axes, vec2 reduced) {
  vec2 cells = vec2(dot(axes[0], base), dot(axes[1], base)) / FOAM_CELL + reduced;
  return uniformNoise(valueNoise(cells));
}

float streakEdge(float w) {
  float s = FOAM_SOFTNESS;
  if (w < 0.5 * s) return sqrt(2.0 * s * w);
  if (w > 1.0 - 0.5 * s) return 1.0 + s - sqrt(2.0 * s * (1.0 - w));
  return w + 0.5 * s;
}

float foamCover(float coverage, float detail, float footprint) {
  float w = clamp(coverage, 0.0, 1.0);
  float sharp = clamp((streakEdge(w) - detail) / FOAM_SOFTNESS, 0.0, 1.0);
  float filtered = clamp(2.0 * footprint / FOAM_CELL.y - 1.0, 0.0, 1.0);
  return sharp + filtered * (w - sharp);
}

vec3 tonemap(vec3 radiance) {
  vec3 x = uExposure * max(radiance, 0.0);
  return pow(clamp(x / (1.0 + dot(x, LUMA)), 0.0, 1.0), vec3(1.0 / 2.2));
}
`;
