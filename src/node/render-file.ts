/**
 * Renders a loaded scene with a Node worker pool: the same tiles, in the same pass order, as the
 * browser. The image does not depend on the number of workers.
 */

import { SampleImage, sampleBufferSize, type PackedScene, type RayCounts, type Tile } from '../tracer/index.ts';
import type { TileReport } from '../workers/protocol.ts';
import { planScene, tileWeigher, type RenderStats, type TilePool } from '../workers/tile-pool.ts';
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

/** Where a render stands, after each tile (for a progress line). */
export interface RenderProgress {
  /** The pass of the tile that just came back, and how many passes the plan has. */
  readonly pass: number;
  readonly passes: number;
  /** The share of the render's work done, from 0 to 1 (tiles weighted by what their samples cost). */
  readonly done: number;
  /** Rays traced so far, of all kinds. */
  readonly rays: number;
}

/** What `traceOnPool` traces and whom it tells. */
export interface TraceOptions {
  /** The tiles to trace (by default the whole plan, `planScene`): a shard's share. */
  readonly tiles?: readonly Tile[];
  /** Each tile's samples as it comes back (3 bytes per sample, `forEachSample` order). */
  readonly onTile?: (tile: Tile, samples: Uint8Array, report: TileReport) => void;
  readonly onProgress?: (progress: RenderProgress) => void;
  /** A worker failed (it is replaced and its tile traced again); by default a warning on stderr. */
  readonly onWorkerError?: (message: string) => void;
}

/** Traces tiles of `packed` on `pool`, handing each to `onTile`; resolves to the pool's statistics. */
export function traceOnPool(pool: TilePool, packed: PackedScene, options: TraceOptions = {}): Promise<RenderStats> {
  const tiles = options.tiles ?? planScene(packed);
  const weight = tileWeigher(packed);
  const totalWeight = tiles.reduce((sum, tile) => sum + weight(tile), 0);
  const passes = tiles.reduce((most, tile) => Math.max(most, tile.pass + 1), 0);
  let doneWeight = 0;
  let rays = 0;
  const handle = pool.render(
    packed,
    {
      onTile(tile, data, report) {
        options.onTile?.(tile, data, report);
        if (!options.onProgress) return;
        doneWeight += weight(tile);
        rays += report.rays.camera + report.rays.shadow + report.rays.reflected + report.rays.transmitted;
        options.onProgress({ pass: tile.pass, passes, done: totalWeight > 0 ? doneWeight / totalWeight : 1, rays });
      },
      onWorkerError: options.onWorkerError ?? ((message) => process.stderr.write(`warning: ${message}\n`)),
    },
    tiles,
  );
  return handle.done;
}

/**
 * Renders on an existing pool (whose workers may already be warm); the pool stays open. Times
 * count from `started` (by default, now).
 */
export async function renderOnPool(
  pool: TilePool,
  packed: PackedScene,
  started = performance.now(),
  options: Pick<TraceOptions, 'onProgress' | 'onWorkerError'> = {},
): Promise<RenderResult> {
  const { width, height } = sampleBufferSize(packed);
  const samples = new SampleImage(width, height);
  const plan = planScene(packed);
  const firstPassTiles = plan.filter((tile) => tile.pass === 0).length;
  let firstPassDone = 0;
  let msFirstPass = 0;
  let msPaint = 0;
  const stats = await traceOnPool(pool, packed, {
    ...options,
    tiles: plan,
    onTile(tile, data) {
      const paintStarted = performance.now();
      samples.paintTile(tile, data);
      msPaint += performance.now() - paintStarted;
      if (tile.pass === 0 && ++firstPassDone === firstPassTiles) msFirstPass = performance.now() - started;
    },
  });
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
