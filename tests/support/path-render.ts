/**
 * Renders a path traced scene with a Node worker pool into its display bytes, through the same
 * plan (`planScene`) and accumulator (`PathAccumulator`) as the page and the CLI.
 */

import { createNodePool } from '../../src/node/node-pool.ts';
import type { TilePool } from '../../src/workers/tile-pool.ts';
import { exposureScale, PathAccumulator, sampleBufferSize, type PackedScene } from '../../src/tracer/index.ts';

export interface PathImage {
  readonly width: number;
  readonly height: number;
  /** RGB per pixel, row by row: what the page shows. */
  readonly rgb: Uint8Array;
}

/** Renders on an existing pool (which stays open). */
export async function renderPathOnPool(pool: TilePool, packed: PackedScene): Promise<PathImage> {
  const { width, height } = sampleBufferSize(packed);
  const accumulator = new PathAccumulator(width, height, exposureScale(packed));
  await pool.render(packed, {
    onTile() {
      throw new Error('a path traced render got a Whitted tile');
    },
    onPathTile(tile, sums) {
      accumulator.add(tile, sums);
    },
  }).done;
  const rgb = new Uint8Array(width * height * 3);
  accumulator.writeImage(rgb);
  return { width, height, rgb };
}

/** Starts `workers` worker threads, renders, and ends them. */
export async function renderPathImage(packed: PackedScene, workers: number): Promise<PathImage> {
  const pool = createNodePool(workers);
  try {
    return await renderPathOnPool(pool, packed);
  } finally {
    pool.close();
  }
}
