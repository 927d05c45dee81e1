/**
 * Traces one tile of one pass: a pure function of (packed scene, tile). Camera rays are made here,
 * with the camera's convention stated once: the eye looks along +x, +y is to the left of the
 * image and z is up; buffer position (x, y) counts from the top-left, and the sample at buffer
 * pixel (x, y) covers [x, x + 1) × [y, y + 1) (where its rays go: `sampling.ts`).
 */

import { Header, REFINE_TILE_SIDE, SamplingTag } from './layout.ts';
import { sceneViews, type PackedScene } from './packed-scene.ts';
import { REFINE_PASS, forEachSample, type Tile } from './passes.ts';
import { RayPlacer, samplingSetup, type SamplingSetup } from './sampling.ts';
import type { TileTracer } from './kernel/kernel.ts';
import { Tracer, type RayCounts } from './tracer.ts';

/** Bytes per traced sample in a tile's result: R, G, B. */
export const SAMPLE_BYTES = 3;

/** Makes camera rays and traces tiles for one packed scene; reuse it for every tile of a render. */
export class TileRenderer implements TileTracer {
  tracer: Tracer;
  private readonly g: Float64Array;

  /** Where the rays of a sample go. */
  readonly sampling: SamplingSetup;
  /** Where each ray of a sample goes. */
  private readonly placer: RayPlacer;
  /** The clamped colours `traceRays` summed, and the item its first ray hit first. */
  private readonly sum = new Float64Array(3);
  private firstItem = -1;
  /** The refine pass's 8-bit centre colours of a tile and its one-sample border (RGB). */
  private readonly centres = new Uint8Array((REFINE_TILE_SIDE + 2) * (REFINE_TILE_SIDE + 2) * SAMPLE_BYTES);

  constructor(readonly packed: PackedScene) {
    this.tracer = new Tracer(packed);
    this.g = sceneViews(packed).header;
    this.sampling = samplingSetup(this.g);
    this.placer = new RayPlacer(this.sampling.grid, this.g[Header.Seed]);
  }

  /**
   * Traces buffer sample (x, y): its rays as the scene's sampling places them (`RayPlacer`; the
   * corner strategy's are the corner ray plus `highdef n` jittered ones), each clamped to [0, 1]
   * and averaged; writes 3 bytes, floor(255·c), at `out[offset]`, and the item the first ray hit
   * first (−1 for none) at `ids[offset / SAMPLE_BYTES]` when `ids` is given.
   */
  traceSample(x: number, y: number, out: Uint8Array, offset: number, ids?: Int32Array): void {
    const { passTag, raysPerSample } = this.sampling;
    this.traceRays(x, y, passTag, raysPerSample);
    if (ids) ids[offset / SAMPLE_BYTES] = this.firstItem;
    this.writeMean(out, offset, raysPerSample);
  }

  /** Traces `count` rays of sample (x, y) placed by strategy `tag`, into `sum` and `firstItem`. */
  private traceRays(x: number, y: number, tag: SamplingTag, count: number): void {
    const tracer = this.tracer;
    const placer = this.placer;
    const position = placer.position;
    let r = 0, gr = 0, b = 0;
    for (let ray = 0; ray < count; ray++) {
      placer.place(tag, x, y, ray);
      this.aimCameraRay(position[0], position[1]);
      tracer.sampleX = x;
      tracer.sampleY = y;
      tracer.sampleRay = ray;
      tracer.traceCameraRay();
      if (ray === 0) this.firstItem = tracer.cameraItem;
      r += tracer.red < 0 ? 0 : tracer.red > 1 ? 1 : tracer.red;
      gr += tracer.green < 0 ? 0 : tracer.green > 1 ? 1 : tracer.green;
      b += tracer.blue < 0 ? 0 : tracer.blue > 1 ? 1 : tracer.blue;
    }
    this.sum[0] = r;
    this.sum[1] = gr;
    this.sum[2] = b;
  }

  /** Writes the mean of `count` rays in `sum` as 3 bytes, floor(255·c), at `out[offset]`. */
  private writeMean(out: Uint8Array, offset: number, count: number): void {
    const sum = this.sum;
    out[offset] = Math.floor((255 * sum[0]) / count);
    out[offset + 1] = Math.floor((255 * sum[1]) / count);
    out[offset + 2] = Math.floor((255 * sum[2]) / count);
  }

  /**
   * Traces the adaptive refine pass over `tile`: the centre ray of every sample of the tile and of
   * its one-sample border (clipped at the buffer's edge) again, so the tile depends on nothing
   * traced before; then each sample whose 8-bit centre colour differs from one of its 8
   * neighbours' by more than the threshold in some channel is traced again with k×k jittered
   * rays, and the others keep their centre colour. Writes every sample of the tile, row by row,
   * and the centre ray's item as its id.
   */
  private refineTile(tile: Tile, out: Uint8Array, ids?: Int32Array): void {
    const grid = this.sampling.grid;
    const centres = this.centres;
    const bx0 = Math.max(0, tile.x0 - 1), by0 = Math.max(0, tile.y0 - 1);
    const bx1 = Math.min(this.g[Header.BufferWidth], tile.x1 + 1), by1 = Math.min(this.g[Header.BufferHeight], tile.y1 + 1);
    const border = bx1 - bx0;
    const tileWidth = tile.x1 - tile.x0;
    for (let y = by0; y < by1; y++) {
      for (let x = bx0; x < bx1; x++) {
        this.traceRays(x, y, SamplingTag.Middle, 1);
        this.writeMean(centres, ((y - by0) * border + (x - bx0)) * SAMPLE_BYTES, 1);
        if (ids && x >= tile.x0 && x < tile.x1 && y >= tile.y0 && y < tile.y1) ids[(y - tile.y0) * tileWidth + (x - tile.x0)] = this.firstItem;
      }
    }
    let offset = 0;
    for (let y = tile.y0; y < tile.y1; y++) {
      for (let x = tile.x0; x < tile.x1; x++, offset += SAMPLE_BYTES) {
        const at = ((y - by0) * border + (x - bx0)) * SAMPLE_BYTES;
        if (this.differsFromNeighbours(at, border, x > bx0, x < bx1 - 1, y > by0, y < by1 - 1)) {
          this.traceRays(x, y, SamplingTag.Jittered, grid * grid);
          this.writeMean(out, offset, grid * grid);
        } else {
          out[offset] = centres[at];
          out[offset + 1] = centres[at + 1];
          out[offset + 2] = centres[at + 2];
        }
      }
    }
  }

  /**
   * Whether the centre colour at `centres[at]` differs from one of its 8 neighbours' (those the
   * flags say exist: left, right, above, below) by more than the threshold in some channel.
   * `rowLength` is in samples. (The threshold is read here, not passed: a double argument would be
   * boxed per call.)
   */
  private differsFromNeighbours(at: number, rowLength: number, left: boolean, right: boolean, up: boolean, down: boolean): boolean {
    const centres = this.centres;
    const threshold = this.sampling.threshold;
    const row = rowLength * SAMPLE_BYTES;
    for (let dy = up ? -1 : 0; dy <= (down ? 1 : 0); dy++) {
      for (let dx = left ? -1 : 0; dx <= (right ? 1 : 0); dx++) {
        const other = at + dy * row + dx * SAMPLE_BYTES;
        for (let c = 0; c < SAMPLE_BYTES; c++) {
          if (Math.abs(centres[at + c] - centres[other + c]) > threshold) return true;
        }
      }
    }
    return false;
  }

  /**
   * Aims the camera ray of pixel picking at the first ray of buffer sample (x, y), the ray whose
   * item a tile's ids record (adaptive sampling: the centre ray).
   */
  aimFirstRay(x: number, y: number): void {
    this.placer.place(this.sampling.passTag, x, y, 0);
    this.aimCameraRay(this.placer.position[0], this.placer.position[1]);
  }

  /**
   * Writes the camera ray through buffer position (sx, sy) into the tracer's `cameraRay`: the one
   * definition of the camera, used for every traced sample and for picking.
   */
  aimCameraRay(sx: number, sy: number): void {
    const g = this.g;
    const camera = this.tracer.cameraRay;
    const u = this.sampling.bufferScale;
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
    if (tile.pass === REFINE_PASS) return this.refineTile(tile, out, ids);
    let offset = 0;
    forEachSample(tile, (x, y) => {
      this.traceSample(x, y, out, offset, ids);
      offset += SAMPLE_BYTES;
    });
  }
}

