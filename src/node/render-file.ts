/**
 * Renders a loaded scene with a Node worker pool: the same tiles, in the same pass order, as the
 * browser. The image does not depend on the number of workers.
 */

import { SampleImage, planTiles, refinesEdges, sampleBufferSize, type PackedScene, type RayCounts } from '../tracer/index.ts';
import type { TilePool } from '../workers/tile-pool.ts';
import { createNodePool } from './node-pool.ts';
import type { RgbaImage } from './png.ts';
import { shownImage } from './render-image.ts';

export interface RenderResult {
  readonly image: RgbaImage;
  readonly samples: number;
  readonly rays: RayCounts;
  /** From the start of the render to the last tile of the 32-pass painted. */
  readonly msFirstPass: number;
  /** From the start of the render to the last tile painted. */
  readonly msTotal: number;
  /** Time in the workers' tracers (all workers together), and on this thread painting samples. */
  readonly msTrace: number;
  readonly msPaint: number;
}

/**
 * Renders on an existing pool (whose workers may already be warm); the pool stays open. Times
 * count from `started` (by default, now).
 */
export async function renderOnPool(pool: TilePool, packed: PackedScene, started = performance.now()): Promise<RenderResult> {
  const { width, height } = sampleBufferSize(packed);
  const samples = new SampleImage(width, height);
  const firstPassTiles = planTiles(width, height, refinesEdges(packed)).filter((tile) => tile.pass === 0).length;
  let firstPassDone = 0;
  let msFirstPass = 0;
  let msPaint = 0;
  const handle = pool.render(packed, {
    onTile(tile, data) {
      const paintStarted = performance.now();
      samples.paintTile(tile, data);
      msPaint += performance.now() - paintStarted;
      if (tile.pass === 0 && ++firstPassDone === firstPassTiles) msFirstPass = performance.now() - started;
    },
    onWorkerError: (message) => process.stderr.write(`warning: ${message}\n`),
  });
  const stats = await handle.done;
  const msTotal = performance.now() - started;
  return { image: shownImage(packed, samples), samples: width * height, rays: stats.rays, msFirstPass, msTotal, msTrace: stats.msTrace, msPaint };
}

/** Starts `workers` worker threads, renders, and ends them. Times include starting the workers. */
export async function renderWithWorkers(packed: PackedScene, workers: number): Promise<RenderResult> {
  const started = performance.now();
  const pool = createNodePool(workers);
  try {
    return await renderOnPool(pool, packed, started);
  } finally {
    pool.close();
  }
}
