// GLSL twin of service/whitecap/render/lighting.py, sky.py and pattern.py: the paper's water lighting
// I = F L_sky + (1 - F) L_sea + I_sun with foam layers blended over it, and the procedural sky.
export const LIGHTING = `
const float PI = 3.14159265358979;
const float WATER_R0 = 0.02;
const float WATER_IOR = 1.333;
const vec3 RAYLEIGH_DEPTH = vec3(0.0464, 0.108, 0.265);
const float MIE_DEPTH = 0.012;
const float MIE_G = 0.76;
const float SUN_IRRADIANCE = 20.0;
const float SUN_SOLID_ANGLE = 6.8e-5;
const float HORIZON_AIRMASS = 0.04;
const float PATTERN_PERIOD = 128.0;

uniform sampler2D uSky;          // latitude-longitude map, row 0 = zenith
uniform vec3 uSun;               // unit vector to the sun
uniform vec3 uSunIrradiance;     // L_sun Omega_sun at sea level
uniform vec3 uSkyIrradiance;     // on a level surface
uniform vec3 uExtinction;        // c of step 9, 1/m
uniform vec3 uScatterAlbedo;
uniform vec3 uBottomAlbedo;
uniform float uFoamAlbedo;
uniform float uExposure;
uniform float uDepth;            // sea floor, m; < 0: deep water

float airmass(float z) { return 1.0 / (max(z, 0.0) + HORIZON_AIRMASS); }

vec3 skyRadiance(vec3 d) {
  float mu = clamp(dot(d, uSun), -1.0, 1.0);
  float rayleigh = 3.0 / (16.0 * PI) * (1.0 + mu * mu);
  float mie = (1.0 - MIE_G * MIE_G) / (4.0 * PI * pow(1.0 + MIE_G * MIE_G - 2.0 * MIE_G * mu, 1.5));
  vec3 depth = RAYLEIGH_DEPTH + MIE_DEPTH;
  vec3 scattered = (rayleigh * RAYLEIGH_DEPTH + mie * MIE_DEPTH) / depth;
  vec3 column = 1.0 - exp(-depth * airmass(d.z));
  vec3 transmittance = exp(-depth * airmass(uSun.z));
  return SUN_IRRADIANCE * sqrt(transmittance) * scattered * column;
}

vec3 sunDisc(vec3 d) {
  return dot(d, uSun) > cos(radians(0.27)) ? uSunIrradiance / SUN_SOLID_ANGLE : vec3(0.0);
}

vec3 skyMap(vec3 d) {
  float polar = acos(clamp(d.z, -1.0, 1.0)) / PI;
  float azimuth = fract(atan(d.y, d.x) / (2.0 * PI));
  return texture(uSky, vec2(azimuth, polar)).rgb;
}

float schlick(float c) { return WATER_R0 + (1.0 - WATER_R0) * pow(1.0 - clamp(c, 0.0, 1.0), 5.0); }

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

// Eq. 30 without L_sun Omega_sun (Bruneton's Gaussian-slope BRDF).
float glint(vec3 n, vec3 v, vec3 l, vec2 sigma2) {
  if (dot(l, n) <= 0.0) return 0.0;
  vec3 ty = normalize(cross(n, vec3(1.0, 0.0, 0.0)));
  vec3 tx = cross(ty, n);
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

float foamCover(float foam, float pattern) {
  float f = clamp(foam, 0.0, 1.0);
  float streaks = clamp(2.0 * f * pattern, 0.0, 1.0);
  float caps = clamp((f - 0.55) / 0.35, 0.0, 1.0);
  return max(streaks * 0.8, caps);
}

vec3 shadeWater(vec3 n, vec2 sigma2, vec3 v, float level, float foam, float pattern) {
  float cosV = clamp(dot(v, n), 0.0, 1.0);
  float fresnel = schlick(cosV);
  vec3 reflected = 2.0 * cosV * n - v;
  reflected.z = abs(reflected.z);
  vec3 down = uSunIrradiance * max(uSun.z, 0.0) + uSkyIrradiance;
  vec3 water = fresnel * skyMap(normalize(reflected))
             + (1.0 - fresnel) * seaRadiance(level, refractUp(v, n), down)
             + glint(n, v, uSun, sigma2) * uSunIrradiance;
  float cover = foamCover(foam, pattern);
  vec3 foamLight = uFoamAlbedo / PI * (uSunIrradiance * max(dot(n, uSun), 0.0) + uSkyIrradiance);
  return mix(water, foamLight, cover);
}

uint latticeHash(uint i, uint j) {
  uint h = (i * 0x8DA6B343u) ^ (j * 0xD8163841u);
  h ^= h >> 13u;
  h *= 0x85EBCA6Bu;
  h ^= h >> 16u;
  return h;
}

float valueNoise(vec2 p, float cell) {
  float cells = floor(PATTERN_PERIOD / cell + 0.5);
  vec2 q = p / cell;
  vec2 i = floor(q);
  vec2 f = q - i;
  f = f * f * (3.0 - 2.0 * f);
  uvec2 a = uvec2(mod(i, cells));
  uvec2 b = uvec2(mod(i + 1.0, cells));
  float scale = 1.0 / 4294967296.0;
  float top = mix(float(latticeHash(a.x, a.y)), float(latticeHash(b.x, a.y)), f.x) * scale;
  float bottom = mix(float(latticeHash(a.x, b.y)), float(latticeHash(b.x, b.y)), f.x) * scale;
  return mix(top, bottom, f.y);
}

float foamPattern(vec2 p) { return 0.65 * valueNoise(p, 2.0) + 0.35 * valueNoise(p, 0.5); }

vec3 tonemap(vec3 radiance) {
  vec3 x = uExposure * max(radiance, 0.0);
  return pow(x / (1.0 + x), vec3(1.0 / 2.2));
}
`;
