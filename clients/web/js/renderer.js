// WebGL2: the background pass (sky, and the sea past the grid) and the projected-grid water pass.
import { basis, projectedGrid } from './projgrid.js';
import { levelCount, pyramid } from './mips.js';
import { foamLattice, OPTICS } from './optics.js';
import { BACKGROUND_FRAGMENT, BACKGROUND_VERTEX, MAX_CASCADES, OCEAN_FRAGMENT, OCEAN_VERTEX } from './shaders/ocean.js';
import { atmosphere } from './atmosphere.js';
import { skyMap, skyZenith, sunDirection, sunIrradiance } from './sky.js';
import { floats, slopeMoments } from './tiles.js';
import { tilingOrigin } from './tiling.js';

// Texture arrays (one layer per cascade, every mip level; foam, the whole surface's, cascade 0's alone) and
// what each holds of a tile. Float32 where it filters (OES_texture_float_linear): software GL samples it
// much faster than float16, which it converts at every read.
const TEXTURES = {
  displacement: { internal: ['RGB32F', 'RGB16F'], format: 'RGB', components: 3, texels: floats },
  moments: { internal: ['RGBA32F', 'RGBA16F'], format: 'RGBA', components: 4, texels: slopeMoments },
  foam: { internal: ['R32F', 'R16F'], format: 'RED', components: 1, texels: floats, layers: 1 },
};
const TEXTURE_OF = { displacement: 'displacement', normal: 'moments', foam: 'foam' };  // tile channel: texture
const UNITS = { uSky: 0, uDisplacement: 1, uMoments: 2, uFoam: 3 };
const mod = (x, p) => ((x % p) + p) % p;

function compile(gl, type, source) {
  const shader = gl.createShader(type);
  gl.shaderSource(shader, source);
  gl.compileShader(shader);
  if (!gl.getShaderParameter(shader, gl.COMPILE_STATUS)) throw new Error(`shader: ${gl.getShaderInfoLog(shader)}`);
  return shader;
}

function program(gl, vertex, fragment) {
  const p = gl.createProgram();
  gl.attachShader(p, compile(gl, gl.VERTEX_SHADER, vertex));
  gl.attachShader(p, compile(gl, gl.FRAGMENT_SHADER, fragment));
  gl.linkProgram(p);
  if (!gl.getProgramParameter(p, gl.LINK_STATUS)) throw new Error(`program: ${gl.getProgramInfoLog(p)}`);
  const locations = new Map();
  const at = (name) => {
    if (!locations.has(name)) locations.set(name, gl.getUniformLocation(p, name));
    return locations.get(name);
  };
  return { p, at };
}

export class Renderer {
  constructor(canvas, { gridStep = 4 } = {}) {
    const gl = canvas.getContext('webgl2', { antialias: true });
    if (!gl) throw new Error('this browser has no WebGL2');
    this.gl = gl;
    this.canvas = canvas;
    this.gridStep = gridStep;
    this.linearFloat = Boolean(gl.getExtension('OES_texture_float_linear'));
    this.ocean = program(gl, OCEAN_VERTEX, OCEAN_FRAGMENT);
    this.background = program(gl, BACKGROUND_VERTEX, BACKGROUND_FRAGMENT);
    this.emptyVao = gl.createVertexArray();
    this.textures = {};
    this.layers = 0;
    this.size = 0;
    this.gridShape = null;
    this.setSun(25, 0);
  }

  setSun(elevation, azimuth) {
    const gl = this.gl;
    this.sun = sunDirection(elevation, azimuth);
    this.sunIrradiance = sunIrradiance(this.sun);
    this.skyZenith = skyZenith(this.sun);
    const sky = skyMap(this.sun);
    this.skyIrradiance = sky.irradiance;
    // Reflections read the sky's mip levels, blurred by the slopes a pixel does not resolve.
    const levels = pyramid({ width: sky.columns, height: sky.rows, components: 4, data: sky.texels });
    if (this.skyTexture) gl.deleteTexture(this.skyTexture);
    this.skyTexture = gl.createTexture();
    gl.bindTexture(gl.TEXTURE_2D, this.skyTexture);
    const internal = this.linearFloat ? gl.RGBA32F : gl.RGBA16F;  // float32 filters only with the extension
    gl.texStorage2D(gl.TEXTURE_2D, levels.length, internal, sky.columns, sky.rows);
    levels.forEach((level, i) => gl.texSubImage2D(gl.TEXTURE_2D, i, 0, 0, level.width, level.height, gl.RGBA, gl.FLOAT, level.data));
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.LINEAR_MIPMAP_LINEAR);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.LINEAR);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, gl.REPEAT);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, gl.CLAMP_TO_EDGE);
  }

  // Texture arrays of `layers` cascades of size x size samples.
  allocate(size, layers) {
    if (size === this.size && layers === this.layers) return;
    const gl = this.gl;
    for (const [name, { internal, layers: own }] of Object.entries(TEXTURES)) {
      if (this.textures[name]) gl.deleteTexture(this.textures[name]);
      const texture = gl.createTexture();
      gl.bindTexture(gl.TEXTURE_2D_ARRAY, texture);
      gl.texStorage3D(gl.TEXTURE_2D_ARRAY, levelCount(size), gl[internal[this.linearFloat ? 0 : 1]], size, size, own ?? layers);
      gl.texParameteri(gl.TEXTURE_2D_ARRAY, gl.TEXTURE_MIN_FILTER, gl.LINEAR_MIPMAP_LINEAR);
      gl.texParameteri(gl.TEXTURE_2D_ARRAY, gl.TEXTURE_MAG_FILTER, gl.LINEAR);
      gl.texParameteri(gl.TEXTURE_2D_ARRAY, gl.TEXTURE_WRAP_S, gl.REPEAT);
      gl.texParameteri(gl.TEXTURE_2D_ARRAY, gl.TEXTURE_WRAP_T, gl.REPEAT);
      this.textures[name] = texture;
    }
    this.size = size;
    this.layers = layers;
  }

  // A tile into its cascade's layer, every mip level (a normal tile goes in as its slope moments).
  upload(tile) {
    const gl = this.gl;
    const name = TEXTURE_OF[tile.channel];
    const { format, components, texels } = TEXTURES[name];
    gl.bindTexture(gl.TEXTURE_2D_ARRAY, this.textures[name]);
    gl.pixelStorei(gl.UNPACK_ALIGNMENT, 1);
    const levels = pyramid({ width: tile.width, height: tile.height, components, data: texels(tile) });
    levels.forEach((level, i) => gl.texSubImage3D(gl.TEXTURE_2D_ARRAY, i, 0, 0, tile.cascade, level.width, level.height, 1,
      gl[format], gl.FLOAT, level.data));
  }

  resize() {
    const { canvas, gl } = this;
    const scale = window.devicePixelRatio || 1;
    const [width, height] = [Math.round(canvas.clientWidth * scale), Math.round(canvas.clientHeight * scale)];
    if (canvas.width !== width || canvas.height !== height) [canvas.width, canvas.height] = [width, height];
    const shape = [Math.ceil(width / this.gridStep), Math.ceil(height / this.gridStep)];
    if (!this.gridShape || shape[0] !== this.gridShape[0] || shape[1] !== this.gridShape[1]) this.buildGrid(...shape);
    gl.viewport(0, 0, width, height);
  }

  buildGrid(columns, rows) {
    const gl = this.gl;
    const vertices = new Float32Array((columns + 1) * (rows + 1) * 2);
    for (let j = 0; j <= rows; j++) for (let i = 0; i <= columns; i++) vertices.set([i / columns, j / rows], (j * (columns + 1) + i) * 2);
    const indices = new Uint32Array(columns * rows * 6);
    let k = 0;
    for (let j = 0; j < rows; j++) {
      for (let i = 0; i < columns; i++) {
        const a = j * (columns + 1) + i;
        indices.set([a, a + 1, a + columns + 2, a, a + columns + 2, a + columns + 1], k);
        k += 6;
      }
    }
    if (this.gridVao) gl.deleteVertexArray(this.gridVao);
    this.gridVao = gl.createVertexArray();
    gl.bindVertexArray(this.gridVao);
    gl.bindBuffer(gl.ARRAY_BUFFER, gl.createBuffer());
    gl.bufferData(gl.ARRAY_BUFFER, vertices, gl.STATIC_DRAW);
    const location = gl.getAttribLocation(this.ocean.p, 'aGrid');
    gl.enableVertexAttribArray(location);
    gl.vertexAttribPointer(location, 2, gl.FLOAT, false, 0, 0);
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, gl.createBuffer());
    gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, indices, gl.STATIC_DRAW);
    gl.bindVertexArray(null);
    this.gridShape = [columns, rows];
    this.indexCount = indices.length;
  }

  lighting({ at }) {
    const gl = this.gl;
    gl.uniform3fv(at('uSun'), this.sun);
    gl.uniform3fv(at('uSunIrradiance'), this.sunIrradiance);
    gl.uniform3fv(at('uSkyIrradiance'), this.skyIrradiance);
    gl.uniform3fv(at('uExtinction'), OPTICS.extinction);
    gl.uniform3fv(at('uScatterAlbedo'), OPTICS.scatterAlbedo);
    gl.uniform3fv(at('uBottomAlbedo'), OPTICS.bottomAlbedo);
    gl.uniform1f(at('uFoamAlbedo'), OPTICS.foamAlbedo);
    gl.uniform1f(at('uExposure'), OPTICS.exposure);
    gl.uniform1f(at('uDepth'), this.depth ?? -1);
    gl.uniform3fv(at('uSkyZenith'), this.skyZenith);
    const air = atmosphere(this.altitude ?? 0);
    gl.uniform3fv(at('uHaze'), air.extinction);
    gl.uniform1f(at('uDipSine'), air.dipSine);
    gl.uniform1f(at('uReach'), air.reach);
    gl.uniform1f(at('uEyeRadius'), air.eyeRadius);
    gl.uniform1i(at('uSky'), UNITS.uSky);
  }

  // camera: {position, yaw, pitch, fov}; water: {shown, patches, bounds, underEye, variances, floor, depth, windDirection}.
  draw(camera, water) {
    const gl = this.gl;
    this.resize();
    this.depth = water.depth;
    this.altitude = camera.position[2];
    const aspect = this.canvas.width / this.canvas.height;
    const view = { ...camera, aspect };
    const grid = projectedGrid(view, water.bounds);
    gl.activeTexture(gl.TEXTURE0 + UNITS.uSky);
    gl.bindTexture(gl.TEXTURE_2D, this.skyTexture);
    gl.enable(gl.DEPTH_TEST);
    gl.depthMask(true);
    gl.clearDepth(1.0);
    gl.clear(gl.DEPTH_BUFFER_BIT);
    // Water first: the background then shades only the pixels the grid left at the far depth.
    const drawn = grid.corners !== null && water.shown.length > 0 && this.size > 0;
    if (drawn) this.drawWater(view, grid, water);
    this.drawBackground(view, water);
    return { grid, drawn };
  }

  drawBackground(view, water) {
    const gl = this.gl;
    const { forward, right, up } = basis(view.yaw, view.pitch);
    const half = Math.tan((view.fov * Math.PI) / 360);
    gl.depthFunc(gl.LEQUAL);
    gl.depthMask(false);
    gl.useProgram(this.background.p);
    this.lighting(this.background);
    const at = this.background.at;
    gl.uniform3fv(at('uForward'), forward);
    gl.uniform3fv(at('uRight'), right.map((x) => x * half * view.aspect));
    gl.uniform3fv(at('uUp'), up.map((x) => x * half));
    const flat = water.shown.reduce((sum, c) => [sum[0] + water.variances[c][0], sum[1] + water.variances[c][1]], water.floor);
    gl.uniform2fv(at('uFlatVariance'), flat);
    gl.bindVertexArray(this.emptyVao);
    gl.drawArrays(gl.TRIANGLES, 0, 3);
  }

  drawWater(view, grid, water) {
    const gl = this.gl;
    const { p, at } = this.ocean;
    gl.useProgram(p);
    this.lighting(this.ocean);
    for (const [name, unit] of Object.entries(UNITS)) {
      if (name === 'uSky') continue;
      gl.activeTexture(gl.TEXTURE0 + unit);
      gl.bindTexture(gl.TEXTURE_2D_ARRAY, this.textures[name.slice(1).toLowerCase()]);
      gl.uniform1i(at(name), unit);
    }
    const shown = water.shown.slice(0, MAX_CASCADES);
    const offsets = shown.flatMap((c) => [mod(view.position[0], water.patches[c]), mod(view.position[1], water.patches[c])]);
    gl.uniform1i(at('uCascadeCount'), shown.length);
    gl.uniform2fv(at('uTilingOrigin'), tilingOrigin(view.position[0], view.position[1], water.patches[shown[0]]));
    gl.uniform1fv(at('uLayer'), pad(shown, 1));
    gl.uniform1fv(at('uPatch'), pad(shown.map((c) => water.patches[c]), 1));
    gl.uniform2fv(at('uOffset'), pad(offsets, 2));
    gl.uniform1f(at('uTexels'), this.size);
    gl.uniform4fv(at('uCorners'), new Float32Array(grid.corners.flat()));
    gl.uniformMatrix4fv(at('uViewProjection'), true, new Float32Array(grid.viewProjection));
    gl.uniform1f(at('uEyeZ'), view.position[2]);
    gl.uniform1f(at('uUnderEye'), water.underEye);
    gl.uniform1f(at('uRSafe'), grid.rSafe);
    gl.uniform3fv(at('uEye'), [0, 0, view.position[2]]);
    const pixelAngle = (2 * Math.tan((view.fov * Math.PI) / 360)) / this.canvas.height;
    gl.uniform1f(at('uPixelAngle'), pixelAngle);
    gl.uniform1f(at('uCellAngle'), this.gridStep * pixelAngle);
    gl.uniform2fv(at('uRoughFloor'), water.floor);
    const lattice = foamLattice(water.windDirection, view.position[0], view.position[1]);
    gl.uniformMatrix2fv(at('uWindAxes'), false, lattice.axes);
    gl.uniform2fv(at('uLatticeOffset'), lattice.offset);
    gl.depthFunc(gl.LESS);
    gl.bindVertexArray(this.gridVao);
    gl.drawElements(gl.TRIANGLES, this.indexCount, gl.UNSIGNED_INT, 0);
    gl.bindVertexArray(null);
  }
}

function pad(values, width) {
  const out = new Float32Array(MAX_CASCADES * width);
  out.set(values.slice(0, MAX_CASCADES * width));
  return out;
}
