/**
 * The progressive pass plan. Pass s traces the samples whose x and y are multiples of s, except
 * those an earlier pass traced (x and y both multiples of 2s); the first pass traces all of its
 * samples. Over the six passes every sample is traced exactly once.
 *
 * A scene with adaptive sampling has a seventh pass, `REFINE_PASS`, after them: its tiles hold
 * every sample of their rectangle, traced again with more rays where the image has edges.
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

/** The square size a sample of pass `pass` fills: 1 for the refine pass. */
export function passSize(pass: number): number {
  return pass === REFINE_PASS ? 1 : PASS_SIZES[pass];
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
