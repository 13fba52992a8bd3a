// The viewer: tiles from the service (the live WebSocket stream, or HTTP tiles at a fixed time), drawn
// with the projected grid. URL parameters: t (fixed sim time), cam=x,y,z,yaw,pitch, sun=elevation,azimuth,
// fov, grid (pixels per grid cell), mode (fly|orbit), ui=0 (hide the overlay and the panel), service
// (base URL; default this page's origin).
// window.whitecap exposes the state and setCamera / setTime / setSun / setMode for scripts and tests.
import { sameSet } from './cascades.js';
import { Controls } from './camera.js';
import { Renderer } from './renderer.js';
import { Service, Stream } from './service.js';
import { bindPanel, fillPanel, Overlay, showError } from './ui.js';
import { DRAWN_CHANNELS, Water } from './water.js';

const params = new URLSearchParams(window.location.search);
const numbers = (name, fallback) => (params.has(name) ? params.get(name).split(',').map(Number) : fallback);
const [cx, cy, cz, yaw, pitch] = numbers('cam', [0, 0, 30, 0, -12]);
const STREAM_RATE = 30;

class App {
  constructor() {
    this.canvas = document.getElementById('view');
    this.form = document.getElementById('panel');
    this.errorBox = document.getElementById('error');
    this.overlay = new Overlay(document.getElementById('overlay'));
    this.camera = { position: [cx, cy, cz], yaw, pitch, fov: Number(params.get('fov') ?? 60) };
    this.sun = numbers('sun', [25, 0]);
    this.service = new Service(params.get('service') ?? window.location.origin);
    this.renderer = new Renderer(this.canvas, { gridStep: Number(params.get('grid') ?? 4) });
    this.renderer.setSun(...this.sun);
    this.controls = new Controls(this.canvas, this.camera);
    this.fixedT = params.has('t') ? Number(params.get('t')) : null;
    this.water = null;
    this.stream = null;
    this.shown = [];
    this.pending = null;
    if (params.get('ui') === '0') [this.overlay.element.hidden, this.form.hidden] = [true, true];
    this.state = { ready: false, framesDrawn: 0, tilesT: null, frame: null, fps: 0, shown: [], wanted: [], drawn: false, error: null,
      seaVersion: null, messages: 0 };
  }

  async start() {
    await this.loadSea();
    bindPanel(this.form, {
      onSea: (fields, token) => this.applySea(fields, token),
      onSun: (elevation, azimuth) => this.setSun(elevation, azimuth),
      onMode: (mode) => this.controls.setMode(mode),
    });
    if (params.get('mode') === 'orbit') this.controls.setMode('orbit');
    this.refreshCascades(true);
    this.state.ready = true;
    let last = performance.now();
    const loop = (now) => {
      this.controls.update(Math.min((now - last) / 1000, 0.1));
      last = now;
      this.frame(now);
      requestAnimationFrame(loop);
    };
    requestAnimationFrame(loop);
  }

  async loadSea() {
    const [info, sea] = await Promise.all([this.service.info(), this.service.sea()]);
    this.water = new Water(info);
    this.renderer.allocate(this.water.size, this.water.cascades.length);
    fillPanel(this.form, sea.sea, this.sun);
    const normals = await Promise.all(this.water.cascades.map((c) => this.service.tile('normal', c.index, this.fixedT, this.water.configId, 1)));
    normals.forEach(({ tile }) => this.water.setVariance(tile.cascade, tile));
    this.state.seaVersion = this.water.seaVersion;
  }

  // Cascades to draw at this altitude; a change re-subscribes (live) or re-fetches (fixed time).
  refreshCascades(force = false) {
    const wanted = this.water.wanted(this.camera.position[2], this.camera.fov, this.canvas.clientHeight || 720);
    if (!force && sameSet(wanted, this.shown)) return;
    this.shown = wanted;
    if (this.fixedT === null) this.subscribe();
    else this.fetchFixed();
  }

  subscribe() {
    if (!this.stream) {
      this.stream = new Stream(this.service, {
        onFrame: (message) => this.receive(message),
        onText: (message) => this.control(message),
        onClose: (event) => this.closed(event),
      });
    }
    this.stream.subscribe({ channels: DRAWN_CHANNELS, cascades: this.shown, lod: 0, dtype: 'f16', rate: STREAM_RATE });
  }

  receive(message) {
    if (this.fixedT !== null) return;
    this.state.messages += 1;
    if (message.seaVersion !== this.water.seaVersion) {
      this.reloadSea();
      return;
    }
    for (const tile of message.tiles) {
      if (!this.water.store(tile)) this.fail(`frame ${message.frame}: ${tile.channel} of cascade ${tile.cascade} is not finite`);
      else this.renderer.upload(tile);
    }
    this.water.t = message.t;
    this.water.frame = message.frame;
  }

  control(message) {
    if (message.type === 'error') this.fail(message.error);
  }

  closed(event) {
    this.stream = null;
    if (this.fixedT === null && event.code !== 1000) this.fail(`stream closed (${event.code}) ${event.reason}`);
  }

  // Tiles at the fixed time for the cascades shown, fetching only those not already held for that time.
  async fetchFixed() {
    const t = this.fixedT;
    const missing = this.shown.filter((c) => !this.water.complete(c) || this.water.tiles[c].t !== t);
    const request = Promise.all(missing.flatMap((c) => this.water.channels[c].map((name) => this.service.tile(name, c, t, this.water.configId))));
    this.pending = request;
    const answers = await request.catch((error) => this.fail(error.message));
    if (this.pending !== request || !answers) return;
    for (const { tile, t: at, frame } of answers) {
      if (this.water.store(tile)) this.renderer.upload(tile);
      else this.fail(`t=${t}: ${tile.channel} of cascade ${tile.cascade} is not finite`);
      this.water.tiles[tile.cascade].t = at;
      this.water.frame = frame;
    }
    this.water.t = t;
  }

  async reloadSea() {
    if (this.reloading) return;
    this.reloading = true;
    try {
      await this.loadSea();
      this.refreshCascades(true);
    } catch (error) {
      this.fail(error.message);
    } finally {
      this.reloading = false;
    }
  }

  frame(now) {
    this.refreshCascades();
    const figures = this.water.figures(this.shown, this.camera.position);
    const { drawn } = this.renderer.draw(this.camera, figures);
    this.overlay.tick(now);
    this.overlay.show({ frame: this.water.frame, t: this.water.t, hs: this.water.hs, camera: this.camera, shown: figures.shown,
      total: this.water.cascades.length, mode: this.controls.mode, source: this.fixedT === null ? 'live' : 'fixed t' });
    Object.assign(this.state, { framesDrawn: this.state.framesDrawn + 1, tilesT: this.water.t, frame: this.water.frame,
      fps: this.overlay.fps, shown: figures.shown, wanted: this.shown, drawn });
  }

  async applySea(fields, token) {
    try {
      await this.service.putSea(fields, token);
      await this.reloadSea();
      return 'applied';
    } catch (error) {
      return error.message;
    }
  }

  setSun(elevation, azimuth) {
    this.sun = [elevation, azimuth];
    this.renderer.setSun(elevation, azimuth);
  }

  setTime(t) {
    if (t === this.fixedT && this.water.t === t) return;
    this.fixedT = t;
    this.water.t = null;
    if (t !== null && this.stream) {
      this.stream.close();
      this.stream = null;
    }
    this.refreshCascades(true);
  }

  setCamera({ position, yaw: y, pitch: p, fov }) {
    if (position) this.camera.position = [...position];
    if (y !== undefined) this.camera.yaw = y;
    if (p !== undefined) this.camera.pitch = p;
    if (fov !== undefined) this.camera.fov = fov;
    this.state.framesDrawn = 0;
  }

  fail(message) {
    this.state.error = message;
    showError(this.errorBox, message);
    console.error(`whitecap viewer: ${message}`);
  }
}

const app = new App();
window.whitecap = {
  state: app.state,
  setCamera: (camera) => app.setCamera(camera),
  setTime: (t) => app.setTime(t),
  setSun: (elevation, azimuth) => app.setSun(elevation, azimuth),
  setMode: (mode) => app.controls.setMode(mode),
};
app.start().catch((error) => app.fail(error.message));
