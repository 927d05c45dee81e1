/**
 * Traces one tile of one pass: a pure function of (packed scene, tile). Camera rays are made here,
 * with the camera's convention stated once: the eye looks along +x, +y is to the left of the
 * image and z is up; buffer pixel (x, y) counts from the top-left, at its integer corner.
 */

import { mix32 } from './hash.ts';
import { Header } from './layout.ts';
import { sceneViews, type PackedScene } from './packed-scene.ts';
import { forEachSample, type Tile } from './passes.ts';
import type { TileTracer } from './kernel/kernel.ts';
import { Tracer, type RayCounts } from './tracer.ts';

/** Bytes per traced sample in a tile's result: R, G, B. */
export const SAMPLE_BYTES = 3;

/**
 * Writes a uniform offset in [−0.5, 0.5) per axis into `out[0..1]`, from the scene seed, the
 * sample and the ray's index: the same numbers whoever traces the sample.
 */
function jitter(out: Float64Array, seed: number, x: number, y: number, ray: number): void {
  const h = mix32(seed ^ mix32(x + mix32(y + mix32(ray))));
  out[0] = (mix32(h) >>> 0) / 4294967296 - 0.5;
  out[1] = (mix32(h ^ 0x5bd1e995) >>> 0) / 4294967296 - 0.5;
}

/** Makes camera rays and traces tiles for one packed scene; reuse it for every tile of a render. */
export class TileRenderer implements TileTracer {
  tracer: Tracer;
  private readonly g: Float64Array;

  /** Scratch for the jitter of one random ray. */
  private readonly offsets = new Float64Array(2);

  constructor(readonly packed: PackedScene) {
    this.tracer = new Tracer(packed);
    this.g = sceneViews(packed).header;
  }

  /**
   * Traces buffer sample (x, y), the centre ray plus `highdef n` jittered ones, each clamped to
   * [0, 1] and averaged; writes 3 bytes, floor(255·c), at `out[offset]`, and the item the centre
   * ray hit first (−1 for none) at `ids[offset / SAMPLE_BYTES]` when `ids` is given.
   */
  traceSample(x: number, y: number, out: Uint8Array, offset: number, ids?: Int32Array): void {
    const g = this.g;
    const tracer = this.tracer;
    const extra = g[Header.RandomRays];
    let r = 0, gr = 0, b = 0;
    for (let ray = 0; ray <= extra; ray++) {
      let sx = x, sy = y;
      if (ray > 0) {
        jitter(this.offsets, g[Header.Seed], x, y, ray);
        sx += this.offsets[0];
        sy += this.offsets[1];
      }
      this.aimCameraRay(sx, sy);
      tracer.sampleX = x;
      tracer.sampleY = y;
      tracer.sampleRay = ray;
      tracer.traceCameraRay();
      if (ray === 0 && ids) ids[offset / SAMPLE_BYTES] = tracer.cameraItem;
      r += tracer.red < 0 ? 0 : tracer.red > 1 ? 1 : tracer.red;
      gr += tracer.green < 0 ? 0 : tracer.green > 1 ? 1 : tracer.green;
      b += tracer.blue < 0 ? 0 : tracer.blue > 1 ? 1 : tracer.blue;
    }
    const count = extra + 1;
    out[offset] = Math.floor((255 * r) / count);
    out[offset + 1] = Math.floor((255 * gr) / count);
    out[offset + 2] = Math.floor((255 * b) / count);
  }

  /**
   * Writes the camera ray through buffer position (sx, sy) into the tracer's `cameraRay`: the one
   * definition of the camera, used for every traced sample and for picking.
   */
  aimCameraRay(sx: number, sy: number): void {
    const g = this.g;
    const camera = this.tracer.cameraRay;
    const u = g[Header.Supersample];
    const e = Header.EyeRotation;
    const p = Header.EyePosition;
    // Camera space: forward is +x at the screen's distance, the image's left is +y, up is +z.
    const cx = g[Header.Distscreen];
    const cy = (g[Header.BufferWidth] / 2 - sx) / u;
    const cz = (g[Header.BufferHeight] / 2 - sy) / u;
    const length = Math.sqrt(cx * cx + cy * cy + cz * cz);
    camera[0] = g[p];
    camera[1] = g[p + 1];
    camera[2] = g[p + 2];
    camera[3] = (g[e] * cx + g[e + 1] * cy + g[e + 2] * cz) / length;
    camera[4] = (g[e + 3] * cx + g[e + 4] * cy + g[e + 5] * cz) / length;
    camera[5] = (g[e + 6] * cx + g[e + 7] * cy + g[e + 8] * cz) / length;
  }

  restart(): void {
    this.tracer = new Tracer(this.packed);
  }

  rayCounts(): RayCounts {
    return { ...this.tracer.rays };
  }

  /** Traces every sample of `tile` into `out` (3 bytes each, in `forEachSample` order) and its item ids into `ids`. */
  traceTile(tile: Tile, out: Uint8Array, ids?: Int32Array): void {
    let offset = 0;
    forEachSample(tile, (x, y) => {
      this.traceSample(x, y, out, offset, ids);
      offset += SAMPLE_BYTES;
    });
  }
}
