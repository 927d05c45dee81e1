/**
 * Renders a loaded scene with a Node worker pool: the same tiles, in the same pass order, as the
 * browser. The image does not depend on the number of workers.
 */

import {
  CompletedSamples,
  PathAccumulator,
  SampleImage,
  exposureScale,
  isPathTraced,
  sampleBufferSize,
  samplesPerPixel,
  type PackedScene,
  type PathTile,
  type RayCounts,
  type Tile,
} from '../tracer/index.ts';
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
  /** A path traced render's samples per pixel and noise estimate (`PathAccumulator.noise`, null when it has none); null for the Whitted model. */
  readonly path: { readonly samplesPerPixel: number; readonly noise: number | null } | null;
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
  /** A path traced render's samples every pixel has so far and the samples per pixel it will have; absent for the Whitted model. */
  readonly samples?: { readonly everyPixel: number; readonly total: number };
}

/** What `traceOnPool` traces and whom it tells. */
export interface TraceOptions {
  /** The tiles to trace (by default the whole plan, `planScene`): a shard's share. */
  readonly tiles?: readonly Tile[];
  /** Each tile's samples as it comes back (3 bytes per sample, `forEachSample` order). */
  readonly onTile?: (tile: Tile, samples: Uint8Array, report: TileReport) => void;
  /** Each path tile's sums as it comes back (`PATH_SUM_FIELDS` per pixel, `forEachSample` order). */
  readonly onPathTile?: (tile: PathTile, sums: Float64Array, report: TileReport) => void;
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
  const completed = isPathTraced(packed) ? new CompletedSamples(tiles) : null;
  const samplesTotal = completed ? tiles.reduce((most, tile) => Math.max(most, tile.endSample ?? 0), 0) - tiles.reduce((least, tile) => Math.min(least, tile.firstSample ?? 0), Infinity) : 0;
  let doneWeight = 0;
  let rays = 0;
  const progress = (tile: Tile, report: TileReport) => {
    completed?.add(tile);
    if (!options.onProgress) return;
    doneWeight += weight(tile);
    rays += report.rays.camera + report.rays.shadow + report.rays.reflected + report.rays.transmitted;
    const samples = completed ? { everyPixel: completed.samplesEveryPixelHas, total: samplesTotal } : undefined;
    options.onProgress({ pass: tile.pass, passes, done: totalWeight > 0 ? doneWeight / totalWeight : 1, rays, samples });
  };
  const handle = pool.render(
    packed,
    {
      onTile(tile, data, report) {
        options.onTile?.(tile, data, report);
        progress(tile, report);
      },
      onPathTile(tile, sums, report) {
        if (!options.onPathTile) throw new Error('a path traced tile came back to a trace that takes none');
        options.onPathTile(tile, sums, report);
        progress(tile, report);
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
  const timed = (tile: Tile, paint: () => void) => {
    const paintStarted = performance.now();
    paint();
    msPaint += performance.now() - paintStarted;
    if (tile.pass === 0 && ++firstPassDone === firstPassTiles) msFirstPass = performance.now() - started;
  };
  // A path traced scene's buffer is its image: its accumulated means are its samples.
  const accumulator = isPathTraced(packed) ? new PathAccumulator(width, height, exposureScale(packed)) : null;
  const stats = await traceOnPool(pool, packed, {
    ...options,
    tiles: plan,
    onTile: (tile, data) => timed(tile, () => samples.paintTile(tile, data)),
    onPathTile: (tile, sums) => timed(tile, () => accumulator!.add(tile, sums)),
  });
  if (accumulator) accumulator.writeImage(samples.samples);
  const msTotal = performance.now() - started;
  const path = accumulator ? { samplesPerPixel: samplesPerPixel(packed), noise: accumulator.noise() } : null;
  return { image: shownImage(packed, samples), samples: width * height * (path?.samplesPerPixel ?? 1), rays: stats.rays, msFirstPass, msTotal, msTrace: stats.msTrace, msPaint, path };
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
