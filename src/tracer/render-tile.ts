/**
 * Traces one tile of one pass: a pure function of (packed scene, tile). Camera rays are made here,
 * with the camera's convention stated once: the eye looks along +x, +y is to the left of the
 * image and z is up; buffer pixel (x, y) counts from the top-left, at its integer corner.
 */

import { GlobalField, type PackedScene } from './pack.ts';
import { forEachSample, type Tile } from './passes.ts';
import { Tracer } from './tracer.ts';

/** Bytes per traced sample in a tile's result: R, G, B. */
export const SAMPLE_BYTES = 3;

/** A 32-bit integer hash (a murmur3-style finaliser), for seeded random rays. */
function mix32(h: number): number {
  h ^= h >>> 16;
  h = Math.imul(h, 0x85ebca6b);
  h ^= h >>> 13;
  h = Math.imul(h, 0xc2b2ae35);
  h ^= h >>> 16;
  return h >>> 0;
}

/** A uniform number in [−0.5, 0.5) from the scene seed, the sample and the ray's index. */
function jitter(seed: number, x: number, y: number, ray: number, axis: number): number {
  const h = mix32(seed ^ mix32(x + mix32(y + mix32(ray * 2 + axis))));
  return h / 4294967296 - 0.5;
}

const toByte = (c: number) => (c >= 1 ? 255 : c > 0 ? Math.floor(255 * c) : 0);

/** Makes camera rays and traces tiles for one packed scene; reuse it for every tile of a render. */
export class TileRenderer {
  readonly tracer: Tracer;
  private readonly g: Float64Array;

  constructor(readonly packed: PackedScene) {
    this.tracer = new Tracer(packed);
    this.g = packed.globals;
  }

  /**
   * Traces buffer sample (x, y), the centre ray plus `highdef n` jittered ones, each clamped to
   * [0, 1] and averaged; writes 3 bytes at `out[offset]`.
   */
  traceSample(x: number, y: number, out: Uint8Array, offset: number): void {
    const g = this.g;
    const extra = g[GlobalField.RandomRays];
    let r = 0, gr = 0, b = 0;
    for (let ray = 0; ray <= extra; ray++) {
      const sx = ray === 0 ? x : x + jitter(g[GlobalField.Seed], x, y, ray, 0);
      const sy = ray === 0 ? y : y + jitter(g[GlobalField.Seed], x, y, ray, 1);
      this.traceCameraRay(sx, sy);
      const t = this.tracer;
      r += t.red < 0 ? 0 : t.red > 1 ? 1 : t.red;
      gr += t.green < 0 ? 0 : t.green > 1 ? 1 : t.green;
      b += t.blue < 0 ? 0 : t.blue > 1 ? 1 : t.blue;
    }
    const count = extra + 1;
    out[offset] = toByte(r / count);
    out[offset + 1] = toByte(gr / count);
    out[offset + 2] = toByte(b / count);
  }

  /** The camera ray through buffer position (x, y), traced; the colour is left in the tracer. */
  private traceCameraRay(x: number, y: number): void {
    const g = this.g;
    const u = g[GlobalField.Supersample];
    // Camera space: forward is +x at the screen's distance, the image's left is +y, up is +z.
    const cx = g[GlobalField.Distscreen];
    const cy = (g[GlobalField.BufferWidth] / 2 - x) / u;
    const cz = (g[GlobalField.BufferHeight] / 2 - y) / u;
    const length = Math.sqrt(cx * cx + cy * cy + cz * cz);
    const e = GlobalField.EyeRotation;
    const dx = (g[e] * cx + g[e + 1] * cy + g[e + 2] * cz) / length;
    const dy = (g[e + 3] * cx + g[e + 4] * cy + g[e + 5] * cz) / length;
    const dz = (g[e + 6] * cx + g[e + 7] * cy + g[e + 8] * cz) / length;
    const p = GlobalField.EyePosition;
    this.tracer.traceCameraRay(g[p], g[p + 1], g[p + 2], dx, dy, dz);
  }

  /** Traces every sample of `tile` into `out` (3 bytes each, in `forEachSample` order). */
  traceTile(tile: Tile, out: Uint8Array): void {
    let offset = 0;
    forEachSample(tile, (x, y) => {
      this.traceSample(x, y, out, offset);
      offset += SAMPLE_BYTES;
    });
  }
}
