/**
 * The contract between whoever traces tiles (the kernel's host, `kernel/kernel.ts`) and whoever
 * hands them out and paints them (the workers, `image/render-samples.ts`, the painter
 * `image/sample-image.ts`): what a tile tracer offers, the bytes of a traced sample, and the ray
 * counts it reports.
 */

import type { Tile } from './passes.ts';

export { SAMPLE_BYTES } from './layout.ts';

/** Counts of rays by kind, for benchmarks and the CLI's summary. */
export interface RayCounts {
  camera: number;
  shadow: number;
  reflected: number;
  transmitted: number;
}

/** What a tile tracer offers. */
export interface TileTracer {
  /**
   * Traces every sample of `tile` into `out` (`SAMPLE_BYTES` each, in `forEachSample` order) and,
   * when given, into `ids` the index of the drawn item each sample's first ray hit first (−1: none).
   */
  traceTile(tile: Tile, out: Uint8Array, ids?: Int32Array): void;
  /**
   * Traces samples [firstSample, endSample) of every pixel of `tile` (in `forEachSample` order)
   * through the path integrator (a scene of `integrator path`) into `sums`, `PATH_SUM_FIELDS`
   * numbers per pixel (`PathSumField`: the sums of its samples' linear R, G, B, each a whole
   * multiple of `PATH_SUM_QUANTUM`, and of their luminance squared), and when given into `ids` the
   * index of the drawn item the first of those samples' camera ray hit first (−1: none). Any split
   * of a pixel's samples gives sums that add to the same numbers.
   */
  tracePathTile(tile: Tile, firstSample: number, endSample: number, sums: Float64Array, ids?: Int32Array): void;
  /** Rays traced since the tracer was made or restarted, by kind. */
  rayCounts(): RayCounts;
  /**
   * Camera rays traced since the tracer was made or restarted whose colour was not finite before
   * it was clamped to a byte (where a NaN turns silently to 0): a debug count, 0 for a sound
   * kernel, which the fuzzer checks for every tile.
   */
  nonFiniteColours(): number;
  /** Starts a new render of the same scene: counts at zero, nothing of the last render kept. */
  restart(): void;
}
