// The service's HTTP and WebSocket contract (clients/PROTOCOL.md), as the viewer uses it.
// Channel names, sample types and the frame message's sizes come from the service's hello.
import { makeTile } from './tiles.js';

export class ServiceError extends Error {}

export class Service {
  constructor(base) {
    this.base = base.replace(/\/$/, '');
  }

  async json(path, options = {}) {
    const response = await fetch(this.base + path, options);
    const body = await response.json().catch(() => ({}));
    if (!response.ok) throw new ServiceError(body.error || `${path}: HTTP ${response.status}`);
    return body;
  }

  info() { return this.json('/v1/info'); }

  sea() { return this.json('/v1/sea'); }

  putSea(fields, token) {
    const headers = { 'Content-Type': 'application/json' };
    if (token) headers.Authorization = `Bearer ${token}`;
    return this.json('/v1/sea', { method: 'PUT', headers, body: JSON.stringify(fields) });
  }

  // One channel of one cascade at sim time t (null: now), as a tile. A tile at a given t is cached as
  // immutable, so its URL names the sea state (config) it belongs to.
  async tile(channel, cascade, t, config, lod = 0, dtype = 'f16') {
    const query = new URLSearchParams({ format: 'raw', dtype, cascade: String(cascade), lod: String(lod) });
    if (t !== null) query.set('t', String(t));
    if (t !== null && config) query.set('config', config);
    const response = await fetch(`${this.base}/v1/tiles/${channel}?${query}`);
    if (!response.ok) {
      const body = await response.json().catch(() => ({}));
      throw new ServiceError(body.error || `tile ${channel}: HTTP ${response.status}`);
    }
    const [rows, cols, components = 1] = response.headers.get('X-Whitecap-Shape').split(',').map(Number);
    const buffer = await response.arrayBuffer();
    const tile = makeTile(channel, cascade, cols, rows, components, dtype, buffer, 0, buffer.byteLength);
    return { tile, t: Number(response.headers.get('X-Whitecap-T')), frame: Number(response.headers.get('X-Whitecap-Frame')) };
  }

  streamUrl() {
    const url = new URL(this.base + '/v1/stream', window.location.href);
    url.protocol = url.protocol === 'https:' ? 'wss:' : 'ws:';
    return url.href;
  }
}

// What a frame message's codes mean: the hello's `outputs` (name by code) and `wire`.
export function wireOf(hello) {
  const channels = [];
  for (const output of hello.outputs) channels[output.code] = output.name;
  const dtypes = [];
  for (const [name, code] of Object.entries(hello.wire.dtypes)) dtypes[code] = name;
  const { magic, header_bytes: headerBytes, entry_bytes: entryBytes } = hello.wire;
  return { channels, dtypes, magic, headerBytes, entryBytes };
}

// A binary frame message, read with the hello's wire: {frame, t, seaVersion, lod, tiles: [tile]}.
export function parseFrame(buffer, wire) {
  const view = new DataView(buffer);
  const magic = String.fromCharCode(...new Uint8Array(buffer, 0, wire.magic.length));
  if (magic !== wire.magic) throw new ServiceError(`not a whitecap frame: magic ${magic}`);
  const entries = view.getUint16(6, true);
  const message = {
    frame: Number(view.getBigUint64(8, true)), t: view.getFloat64(16, true),
    seaVersion: view.getUint32(24, true), lod: view.getUint8(28), tiles: [],
  };
  for (let i = 0; i < entries; i++) {
    const at = wire.headerBytes + i * wire.entryBytes;
    message.tiles.push(makeTile(wire.channels[view.getUint8(at)], view.getUint8(at + 1), view.getUint16(at + 4, true),
      view.getUint16(at + 6, true), view.getUint8(at + 2), wire.dtypes[view.getUint8(at + 3)], buffer,
      view.getUint32(at + 8, true), view.getUint32(at + 12, true)));
  }
  return message;
}

// The live stream: calls onFrame(message) per binary message, onText(json) per control message (the
// first, the hello, also sets how frames are read).
export class Stream {
  constructor(service, { onFrame, onText, onClose }) {
    this.socket = new WebSocket(service.streamUrl());
    this.socket.binaryType = 'arraybuffer';
    this.subscription = null;
    this.wire = null;
    this.socket.addEventListener('open', () => this.subscription && this.send(this.subscription));
    this.socket.addEventListener('message', (event) => {
      if (typeof event.data !== 'string') {
        onFrame(parseFrame(event.data, this.wire));
        return;
      }
      const text = JSON.parse(event.data);
      if (text.type === 'hello') this.wire = wireOf(text);
      onText(text);
    });
    this.socket.addEventListener('close', (event) => onClose(event));
  }

  subscribe(subscription) {
    this.subscription = { type: 'subscribe', ...subscription };
    if (this.socket.readyState === WebSocket.OPEN) this.send(this.subscription);
  }

  send(message) { this.socket.send(JSON.stringify(message)); }

  close() { this.socket.close(); }
}
