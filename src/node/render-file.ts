/**
 * Renders a loaded scene with a Node worker pool: the same tiles, in the same pass order, as the
 * browser. The image does not depend on the number of workers.
 */

import { SampleImage, planTiles, type PackedScene, type RayCounts } from '../tracer/index.ts';
import { GlobalField } from '../tracer/pack.ts';
import { createNodePool } from './node-pool.ts';
import type { RgbaImage } from './png.ts';
import { shownImage } from './render-image.ts';

export interface RenderResult {
  readonly image: RgbaImage;
  readonly samples: number;
  readonly rays: RayCounts;
  readonly msFirstPass: number;
  readonly msTotal: number;
}

export async function renderWithWorkers(packed: PackedScene, workers: number): Promise<RenderResult> {
  const started = performance.now();
  const pool = createNodePool(workers);
  try {
    const width = packed.globals[GlobalField.BufferWidth];
    const height = packed.globals[GlobalField.BufferHeight];
    const samples = new SampleImage(width, height);
    const firstPassTiles = planTiles(width, height).filter((tile) => tile.pass === 0).length;
    let firstPassDone = 0;
    let msFirstPass = 0;
    const handle = pool.render(packed, {
      onTile(tile, data) {
        samples.paintTile(tile, data);
        if (tile.pass === 0 && ++firstPassDone === firstPassTiles) msFirstPass = performance.now() - started;
      },
      onWorkerError: (message) => process.stderr.write(`warning: ${message}\n`),
    });
    const stats = await handle.done;
    return { image: shownImage(packed, samples), samples: width * height, rays: stats.rays, msFirstPass, msTotal: performance.now() - started };
  } finally {
    pool.close();
  }
}
