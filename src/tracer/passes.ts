/**
 * The progressive pass plan. Pass s traces the samples whose x and y are multiples of s, except
 * those an earlier pass traced (x and y both multiples of 2s); the first pass traces all of its
 * samples. Over the six passes every sample is traced exactly once.
 *
 * A scene with adaptive sampling has a seventh pass, `REFINE_PASS`, after them: its tiles hold
 * every sample of their rectangle, traced again with more rays where the image has edges.
 *
 * A path traced scene (`integrator path`) traces, in the same six passes, every pixel's first
 * sample (the sample range [0, 1)), so its first picture comes as quickly; then rounds of
 * `ACCUMULATE_PASS` tiles over the whole frame each add a range of samples to every pixel
 * (`accumulationRounds`), until the scene's `spp`. Its buffer is its image: one buffer sample
 * per pixel, which a pixel's samples are spread over.
 *
 * Work is cut into tiles: rectangles of the traced buffer, aligned to the pass's square size, so
 * a tile of any pass can be traced by anyone, in any order, with the same result.
 */

import { REFINE_TILE_SIDE } from './layout.ts';

/**
 * The version of the plan: bumped whenever `planTiles`, `forEachSample` or `sampleCount` give
 * other tiles or another order (the constants here are digested besides, see `rendererDigest`
 * in `src/node/part-file.ts`). `tests/unit/renderer-digest.test.ts` pins their output to this
 * number, so a change without a bump fails there.
 */
export const PLAN_VERSION = 1;

/** Square sizes of the passes, coarsest first. */
export const PASS_SIZES: readonly number[] = [32, 16, 8, 4, 2, 1];

/**
 * Samples per tile side in each pass: a tile of pass s covers (TILE_SAMPLES[pass]·s)² buffer
 * pixels. The first pass is cut finer so every worker shares it (it is what the user waits for);
 * later passes use larger tiles, since each message costs tens of microseconds. Chosen by
 * measurement with `npm run bench:browser`.
 */
export const TILE_SAMPLES: readonly number[] = [16, 64, 64, 64, 64, 64];

/**
 * The index of the adaptive refine pass, after the six of `PASS_SIZES`: its tiles are
 * `REFINE_TILE_SIDE` samples a side and hold every sample of their rectangle.
 */
export const REFINE_PASS = PASS_SIZES.length;

/**
 * The index of a path traced scene's accumulation pass, after the refine pass's (which a path
 * traced scene has not): its tiles hold every pixel of their rectangle and add a range of
 * samples to each.
 */
export const ACCUMULATE_PASS = REFINE_PASS + 1;

/**
 * Pixels per side of an accumulation tile. Each of its pixels traces the round's whole range, so
 * a tile is a few times a 64-tile of the single-pixel pass in work, and a frame still has enough
 * tiles to share among the workers.
 */
export const ACCUMULATE_TILE_SIDE = 64;

/**
 * Samples per pixel the first accumulation round adds, and the most any round adds: rounds double
 * from the first (1, 2, 4, …) up to the most, so the running mean is refreshed often while it is
 * noisy and the workers are not held up by the owner later. A round is a whole frame: the page's
 * `N / spp` grows by it. Measured on a 256×192 diffuse scene at 64 spp, 8 bounces, 2 workers
 * (Node, two runs each, a loaded 2-core machine): rounds of at most 1 sample took 4.0–4.5 s
 * (the owner painting 0.22 s of it), at most 4 3.8–3.9 s, 16 3.4–3.5 s, 64 3.0–3.5 s; 16 keeps a
 * 512×512 round near 5 s there, and within noise of 64.
 */
export const FIRST_ROUND_SAMPLES = 1;
export const MOST_ROUND_SAMPLES = 16;

/** The square size a sample of pass `pass` fills: 1 for the refine and accumulation passes. */
export function passSize(pass: number): number {
  return pass >= REFINE_PASS ? 1 : PASS_SIZES[pass];
}

/** Whether pass `pass` skips the samples at multiples of twice its size (an earlier pass traced them). */
export function skipsEarlierSamples(pass: number): boolean {
  return pass > 0 && pass < REFINE_PASS;
}

export interface Tile {
  /** Index into PASS_SIZES. */
  readonly pass: number;
  /** Buffer rectangle: x0 ≤ x < x1, y0 ≤ y < y1. */
  readonly x0: number;
  readonly y0: number;
  readonly x1: number;
  readonly y1: number;
  /**
   * A path traced tile's range of samples per pixel, [firstSample, endSample): [0, 1) in the six
   * passes, a round's range in the accumulation pass. Absent for the Whitted model's tiles.
   */
  readonly firstSample?: number;
  readonly endSample?: number;
}

/** A tile of a path traced render: it adds a range of samples to each of its pixels. */
export type PathTile = Tile & { readonly firstSample: number; readonly endSample: number };

/** Whether `tile` is a path traced render's (it carries a sample range). */
export function isPathTile(tile: Tile): tile is PathTile {
  return tile.endSample !== undefined;
}

/** Whether pass `pass` traces the sample at buffer position (x, y). */
export function tracedInPass(pass: number, x: number, y: number): boolean {
  const size = passSize(pass);
  if (x % size !== 0 || y % size !== 0) return false;
  if (!skipsEarlierSamples(pass)) return true;
  const previous = size * 2;
  return x % previous !== 0 || y % previous !== 0;
}

/**
 * Calls `visit(x, y)` for each sample a tile traces, row by row: the order of the kernel's
 * `traceTile` and `refineTile` loops (`kernel/assembly/index.ts`), which define it, and which
 * `tests/unit/kernel.test.ts` holds this walk to. The painters read a tile's result bytes in it.
 */
export function forEachSample(tile: Tile, visit: (x: number, y: number) => void): void {
  const size = passSize(tile.pass);
  const startX = Math.ceil(tile.x0 / size) * size;
  const startY = Math.ceil(tile.y0 / size) * size;
  const previous = size * 2;
  const skips = skipsEarlierSamples(tile.pass);
  for (let y = startY; y < tile.y1; y += size) {
    const rowWasTraced = skips && y % previous === 0;
    for (let x = startX; x < tile.x1; x += size) {
      if (rowWasTraced && x % previous === 0) continue;
      visit(x, y);
    }
  }
}

/** How many multiples of `step` lie in [from, to). */
function multiplesIn(from: number, to: number, step: number): number {
  return Math.max(0, Math.ceil(to / step) - Math.ceil(from / step));
}

/** How many samples a tile traces (what `forEachSample` visits, counted without visiting). */
export function sampleCount(tile: Tile): number {
  const size = passSize(tile.pass);
  const all = multiplesIn(tile.x0, tile.x1, size) * multiplesIn(tile.y0, tile.y1, size);
  if (!skipsEarlierSamples(tile.pass)) return all;
  return all - multiplesIn(tile.x0, tile.x1, size * 2) * multiplesIn(tile.y0, tile.y1, size * 2);
}

/**
 * Every tile of every pass for a buffer, pass by pass; within a pass, rows from the top. With
 * `refine` (adaptive sampling that refines: `refinesEdges`), the refine pass's tiles come last.
 */
export function planTiles(bufferWidth: number, bufferHeight: number, refine = false): Tile[] {
  const tiles: Tile[] = [];
  const sides = PASS_SIZES.map((size, pass) => TILE_SAMPLES[pass] * size);
  if (refine) sides.push(REFINE_TILE_SIDE);
  sides.forEach((side, pass) => {
    for (let y0 = 0; y0 < bufferHeight; y0 += side) {
      for (let x0 = 0; x0 < bufferWidth; x0 += side) {
        const tile = { pass, x0, y0, x1: Math.min(x0 + side, bufferWidth), y1: Math.min(y0 + side, bufferHeight) };
        if (sampleCount(tile) > 0) tiles.push(tile);
      }
    }
  });
  return tiles;
}

/**
 * The accumulation rounds from sample `first` to `end` (exclusive), each a range [first, end) of
 * samples per pixel: from `first`, rounds of `FIRST_ROUND_SAMPLES`, doubling up to
 * `MOST_ROUND_SAMPLES`, the last cut at `end`.
 */
export function accumulationRounds(first: number, end: number): [number, number][] {
  const rounds: [number, number][] = [];
  let size = FIRST_ROUND_SAMPLES;
  for (let at = first; at < end; at += size, size = Math.min(MOST_ROUND_SAMPLES, size * 2)) {
    rounds.push([at, Math.min(end, at + size)]);
  }
  return rounds;
}

/** The accumulation tiles that add samples [first, end) to every pixel of the buffer, round by round. */
export function planAccumulation(bufferWidth: number, bufferHeight: number, first: number, end: number): PathTile[] {
  const tiles: PathTile[] = [];
  const side = ACCUMULATE_TILE_SIDE;
  for (const [firstSample, endSample] of accumulationRounds(first, end)) {
    for (let y0 = 0; y0 < bufferHeight; y0 += side) {
      for (let x0 = 0; x0 < bufferWidth; x0 += side) {
        tiles.push({ pass: ACCUMULATE_PASS, x0, y0, x1: Math.min(x0 + side, bufferWidth), y1: Math.min(y0 + side, bufferHeight), firstSample, endSample });
      }
    }
  }
  return tiles;
}

/**
 * Every tile of a path traced render of `samplesPerPixel` samples: the six passes' tiles (as
 * `planTiles` cuts them) each tracing its pixels' first sample, then the accumulation of the rest.
 */
export function planPathTiles(bufferWidth: number, bufferHeight: number, samplesPerPixel: number): PathTile[] {
  const firstSamples = planTiles(bufferWidth, bufferHeight).map((tile) => ({ ...tile, firstSample: 0, endSample: 1 }));
  return [...firstSamples, ...planAccumulation(bufferWidth, bufferHeight, 1, samplesPerPixel)];
}

/** Samples per pixel a path tile adds to each of its pixels (1 for a tile of the Whitted model, a sample). */
export function samplesPerTilePixel(tile: Tile): number {
  return isPathTile(tile) ? tile.endSample - tile.firstSample : 1;
}

/**
 * The samples every pixel has, as a path render's tiles come back in any order: the tiles of one
 * range cover the frame, so once all of a range's tiles are back every pixel has its samples.
 * Counted per range, not per pixel, for a progress line or a status that asks after every tile.
 */
export class CompletedSamples {
  /** Tiles still out per range, by the range's "first-end". */
  private readonly remaining = new Map<string, number>();
  private complete = 0;

  constructor(tiles: readonly Tile[]) {
    for (const tile of tiles) {
      if (!isPathTile(tile)) continue;
      const key = `${tile.firstSample}-${tile.endSample}`;
      this.remaining.set(key, (this.remaining.get(key) ?? 0) + 1);
    }
  }

  /** A tile of the plan came back. */
  add(tile: Tile): void {
    if (!isPathTile(tile)) return;
    const key = `${tile.firstSample}-${tile.endSample}`;
    const left = this.remaining.get(key);
    if (left === undefined || left === 0) return;
    this.remaining.set(key, left - 1);
    if (left === 1) this.complete += tile.endSample - tile.firstSample;
  }

  /** The samples every pixel has: those of the ranges all of whose tiles are back. */
  get samplesEveryPixelHas(): number {
    return this.complete;
  }
}
