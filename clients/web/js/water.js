// What the viewer knows of the sea: the service's cascades, the latest tiles of each, their slope
// variances, and the per-frame figures the renderer needs (bounds, the height under the eye).
import { resolvable } from './cascades.js';
import { roughnessFloor, windFor } from './optics.js';
import { bounds, finite, sample, slopeVariance } from './tiles.js';
import { tilingOrigin, tilingReads } from './tiling.js';

export const DRAWN_CHANNELS = ['displacement', 'normal', 'foam'];

// The drawn channels cascade c holds: the service's outputs that are the whole surface's (foam) only
// cascade 0's tile carries.
export function channelsOf(outputs, c) {
  const firstOnly = new Set(outputs.filter((o) => o.first_cascade_only).map((o) => o.name));
  return DRAWN_CHANNELS.filter((name) => c === 0 || !firstOnly.has(name));
}

export class Water {
  constructor(info) {
    this.cascades = info.cascades;  // [{index, patch, size, band}]
    this.patches = info.cascades.map((c) => c.patch);
    this.channels = info.cascades.map((c) => channelsOf(info.outputs, c.index));  // by cascade
    this.size = info.cascades[0].size;
    this.hs = info.report.hs_grid;
    const sea = info.config.sea;
    this.windSpeed = windFor(sea.wind_speed, this.hs);
    this.windDirection = sea.wind_direction ?? 0;
    this.depth = sea.depth ?? null;
    this.seaVersion = info.sea_version;
    this.configId = info.config_id;  // pins cached tile URLs to this sea state
    this.variances = this.cascades.map(() => [0, 0]);
    this.tiles = this.cascades.map(() => ({}));
    this.t = null;
    this.frame = null;
  }

  wanted(altitude, fov, heightPixels) {
    return resolvable(this.cascades, altitude, fov, heightPixels);
  }

  // Keeps a tile (after checking it is finite); returns false for a tile with NaNs.
  store(tile) {
    if (!finite(tile)) return false;
    this.tiles[tile.cascade][tile.channel] = tile;
    return true;
  }

  complete(cascade) {
    return this.channels[cascade].every((name) => this.tiles[cascade][name]);
  }

  // The renderer's view of the cascades in `shown` at the eye's world position.
  figures(shown, position) {
    const drawn = shown.filter((c) => this.complete(c));
    const displacements = drawn.map((c) => this.tiles[c].displacement);
    const underEye = drawn.reduce((sum, c) => sum + this.heightAt(c, position), 0);
    const dropped = this.cascades.map((c) => c.index).filter((c) => !drawn.includes(c))
      .reduce((sum, c) => [sum[0] + this.variances[c][0], sum[1] + this.variances[c][1]], [0, 0]);
    const floor = roughnessFloor(drawn.map((c) => this.variances[c]), dropped, this.windSpeed, this.windDirection);
    return { shown: drawn, patches: this.patches, bounds: bounds(displacements), underEye, variances: this.variances, floor, depth: this.depth,
      windDirection: this.windDirection };
  }

  // Cascade c's height under world (x, y); the coarsest cascade's blended reads as the shaders make them.
  heightAt(c, [x, y]) {
    const [tile, patch] = [this.tiles[c].displacement, this.patches[c]];
    if (c !== 0) return sample(tile, patch, x, y, 2);
    const reads = tilingReads(0, 0, tilingOrigin(x, y, patch), patch);
    const sum = reads.reduce((total, { weight, shift }) => total + weight * sample(tile, patch, x + shift[0], y + shift[1], 2), 0);
    return sum / Math.hypot(...reads.map((r) => r.weight));
  }

  setVariance(cascade, normalTile) {
    this.variances[cascade] = slopeVariance(normalTile);
  }
}
