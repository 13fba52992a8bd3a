// The projected grid's vertex stage (paper steps 4-6 and the waterline clamp) and the water's fragment
// stage (steps 8-10). MAX_CASCADES matches whitecap's OceanSettings.cascades limit.
import { EARTH_RADIUS } from '../atmosphere.js';
import { TILING_CELL, TILING_LATTICE } from '../tiling.js';
import { HASH, LIGHTING } from './lighting.js';

export const MAX_CASCADES = 4;

const CASCADES = `
const int MAX_CASCADES = ${MAX_CASCADES};
uniform int uCascadeCount;           // cascades drawn
uniform float uLayer[MAX_CASCADES];  // texture layer of each drawn cascade
uniform float uPatch[MAX_CASCADES];  // m
uniform vec2 uOffset[MAX_CASCADES];  // world position of the render-space origin, modulo the patch
uniform float uTexels;               // samples per side N
const float VERTEX_STRETCH = 1.0;    // footprintLod's axis choice: the longer axis for the vertices,
const float PIXEL_STRETCH = 0.5;     // the geometric mean of the two for the pixels (numpy_renderer.py)
vec3 tileCoordinate(vec2 base, int c) {
  return vec3((base + uOffset[c]) / uPatch[c] + 0.5 / uTexels, uLayer[c]);
}
uniform vec2 uTilingOrigin;          // the origin in tiling lattice cells, modulo the lattice
const float TILING_CELL = ${TILING_CELL.toFixed(6)};
const float TILING_LATTICE = ${TILING_LATTICE.toFixed(1)};

// The coarsest cascade's three blended reads (tiling.py): weights and translations at base.
void tilingReads(vec2 base, out vec3 w, out vec2 shifts[3]) {
  vec2 cells = base / (TILING_CELL * uPatch[0]) + uTilingOrigin;
  vec2 corner = floor(cells);
  vec2 f = cells - corner;
  vec2 steps[3] = vec2[](vec2(0.0), f.x > f.y ? vec2(1.0, 0.0) : vec2(0.0, 1.0), vec2(1.0));
  w = vec3(1.0 - max(f.x, f.y), abs(f.x - f.y), min(f.x, f.y));
  for (int k = 0; k < 3; k++) {
    uvec2 v = uvec2(mod(corner + steps[k], TILING_LATTICE));
    uint i = v.x + uint(TILING_LATTICE);
    shifts[k] = uPatch[0] * vec2(float(latticeHash(v.x, v.y)), float(latticeHash(i, v.y))) / 4294967296.0;
  }
}

// log2 of distance * angle / |view_z|^stretch in texels (lighting.py's footprint_lod).
float footprintLod(float distance, float viewZ, float angle, float texel, float stretch) {
  float footprint = distance * angle / pow(max(abs(viewZ), 1e-3), stretch);
  return log2(max(footprint / texel, 1e-6));
}

// How far the sea's sphere lies below the plane at this horizontal offset from under the eye.
float curvatureDrop(vec2 base) { return dot(base, base) / (2.0 * ${EARTH_RADIUS.toFixed(1)}); }
`;

export const OCEAN_VERTEX = `#version 300 es
precision highp float;
precision highp int;
precision highp sampler2DArray;
${HASH}
${CASCADES}
in vec2 aGrid;
uniform vec4 uCorners[4];            // homogeneous base-plane corners of the unit square
uniform mat4 uViewProjection;
uniform sampler2DArray uDisplacement;
uniform float uEyeZ;
uniform float uUnderEye;             // water height under the eye
uniform float uRSafe;
uniform float uCellAngle;            // angle one grid cell spans, radians
out vec2 vBase;
out vec3 vPosition;

void main() {
  vec4 h = mix(mix(uCorners[0], uCorners[1], aGrid.x), mix(uCorners[2], uCorners[3], aGrid.x), aGrid.y);
  vec3 base = h.xyz / h.w;
  vec3 p = base;
  vec3 toEye = vec3(0.0, 0.0, uEyeZ) - base;
  float distance = length(toEye);
  // each cascade's displacement filtered to the grid cell, so far waves do not alias
  for (int c = 0; c < MAX_CASCADES; c++) {
    if (c >= uCascadeCount) break;
    float lod = footprintLod(distance, toEye.z / max(distance, 1e-9), uCellAngle, uPatch[c] / uTexels, VERTEX_STRETCH);
    if (c > 0) {
      p += textureLod(uDisplacement, tileCoordinate(base.xy, c), lod).xyz;
      continue;
    }
    vec3 w;
    vec2 shifts[3];
    tilingReads(base.xy, w, shifts);
    vec3 sum = vec3(0.0);
    for (int k = 0; k < 3; k++) sum += w[k] * textureLod(uDisplacement, tileCoordinate(base.xy + shifts[k], 0), lod).xyz;
    p += sum / length(w);
  }
  float clamped = uEyeZ >= uUnderEye ? min(p.z, uEyeZ - uRSafe) : max(p.z, uEyeZ + uRSafe);
  float near = clamp(1.0 - (length(base.xy) - 2.0 * uRSafe) / (6.0 * uRSafe), 0.0, 1.0);
  p.z += near * (clamped - p.z) - curvatureDrop(base.xy);
  vBase = base.xy;
  vPosition = p;
  gl_Position = uViewProjection * vec4(p, 1.0);
}
`;

export const OCEAN_FRAGMENT = `#version 300 es
precision highp float;
precision highp int;
precision highp sampler2DArray;
${LIGHTING}
${CASCADES}
in vec2 vBase;
in vec3 vPosition;
uniform sampler2DArray uMoments;     // slope x, y and their squares, with mip levels
uniform sampler2DArray uFoam;        // whitecap coverage, with mip levels
uniform vec3 uEye;
uniform float uPixelAngle;
uniform vec2 uRoughFloor;
uniform mat2 uWindAxes;              // columns: unit vectors along and across the wind
uniform vec2 uLatticeOffset;         // the origin in foam lattice cells, modulo the lattice
out vec4 outColour;

// Each cascade's slope moments at the pixel's footprint: the mean slope shades the normal, the variance
// E[s^2] - E[s]^2 the level averaged away goes into the BRDF.
void main() {
  vec3 toEye = uEye - vPosition;
  float distance = length(toEye);
  vec3 v = toEye / distance;
  vec2 slope = vec2(0.0);
  vec2 sigma2 = uRoughFloor;
  float foam = 0.0;
  for (int c = 0; c < MAX_CASCADES; c++) {
    if (c >= uCascadeCount) break;
    float lod = footprintLod(distance, v.z, uPixelAngle, uPatch[c] / uTexels, PIXEL_STRETCH);
    if (c > 0) {
      vec3 at = tileCoordinate(vBase, c);
      vec4 m = textureLod(uMoments, at, lod);
      slope += m.xy;
      sigma2 += max(m.zw - m.xy * m.xy, 0.0);
      continue;
    }
    // the coarsest cascade: mean slopes blended keeping the variance, variances by w^2, and the foam
    // (whose coverage of the whole surface its tile alone carries) by w
    vec3 w;
    vec2 shifts[3];
    tilingReads(vBase, w, shifts);
    vec2 mean = vec2(0.0);
    vec2 variance = vec2(0.0);
    for (int k = 0; k < 3; k++) {
      vec3 at = tileCoordinate(vBase + shifts[k], 0);
      vec4 m = textureLod(uMoments, at, lod);
      mean += w[k] * m.xy;
      variance += w[k] * w[k] * max(m.zw - m.xy * m.xy, 0.0);
      foam += w[k] * textureLod(uFoam, at, lod).r;
    }
    slope += mean / length(w);
    sigma2 += variance / dot(w, w);
  }
  vec3 n = normalize(vec3(-slope, 1.0));
  float footprint = distance * uPixelAngle / sqrt(max(abs(v.z), 1e-3));
  // the streaks only where they show: without foam, or past their width, the cover is the coverage
  float cover = foam > 0.0 && footprint < FOAM_CELL.y ? foamCover(foam, foamDetail(vBase, uWindAxes, uLatticeOffset), footprint)
                                                      : clamp(foam, 0.0, 1.0);
  vec3 radiance = shadeWater(n, sigma2, v, vPosition.z + curvatureDrop(vBase), cover);
  outColour = vec4(tonemap(hazed(radiance, -v, distance)), 1.0);
}
`;

// Sky above the dipped horizon; below it, the sea past the grid, lit by the BRDF alone, through the air.
export const BACKGROUND_VERTEX = `#version 300 es
precision highp float;
out vec2 vNdc;
void main() {
  vec2 corner = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
  vNdc = corner * 2.0 - 1.0;
  gl_Position = vec4(vNdc, 1.0, 1.0);  // at the far depth
}
`;

export const BACKGROUND_FRAGMENT = `#version 300 es
precision highp float;
precision highp int;
${LIGHTING}
in vec2 vNdc;
uniform vec3 uForward;
uniform vec3 uRight;                 // scaled by tan(fov / 2) * aspect
uniform vec3 uUp;                    // scaled by tan(fov / 2)
uniform vec2 uFlatVariance;          // every cascade in the BRDF
out vec4 outColour;

void main() {
  vec3 d = normalize(uForward + vNdc.x * uRight + vNdc.y * uUp);
  vec3 radiance = d.z >= -uDipSine ? skyRadiance(d) + sunDisc(d)
                                   : hazed(shadeWater(vec3(0.0, 0.0, 1.0), uFlatVariance, -d, 0.0, 0.0), d, seaDistance(-d.z));
  outColour = vec4(tonemap(radiance), 1.0);
}
`;
