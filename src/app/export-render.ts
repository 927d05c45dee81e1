/**
 * An export's render: a packed scene traced on the page's worker pool into a sample buffer of its
 * own, off-screen (no canvas on the page is touched), and resolved at the end into a canvas the
 * PNG is made from. The tiles (`planScene`), their weights (`tileWeigher`), the sample buffer and the
 * resolving are the ones the CLI's `renderOnPool` uses, so the exported PNG is the CLI's image of the same
 * scene and size. It does not call `renderOnPool` itself: that one paints into a Node image and reports to stderr.
 */

import { PathAccumulator, SampleImage, exposureScale, imageSize, isPathTraced, resolvePixels, sampleBufferSize, supersampling, type PackedScene } from '../tracer/index.ts';
import type { BrowserPool } from '../workers/browser-pool.ts';
import { planScene, tileWeigher, type RenderHandle } from '../workers/tile-pool.ts';

/** One export's render under way. */
export interface ExportRender {
  /** The finished image on a canvas of its own (never in the page), or a rejection: `RenderCancelled` after `cancel`. */
  readonly done: Promise<HTMLCanvasElement>;
  /** The share of the work done, from 0 to 1 (tiles weighted by what their samples cost, as the CLI's progress line). */
  progress(): number;
  /** Stops handing out tiles; `done` rejects. */
  cancel(): void;
}

/** Renders `packed` on `pool` off-screen. The pool traces one render at a time: this one replaces any running. */
export function renderOffScreen(pool: BrowserPool, packed: PackedScene, onWorkerError: (message: string) => void): ExportRender {
  const buffer = sampleBufferSize(packed);
  const samples = new SampleImage(buffer.width, buffer.height);
  const weight = tileWeigher(packed);
  const totalWeight = planScene(packed).reduce((sum, tile) => sum + weight(tile), 0);
  let doneWeight = 0;
  // A path traced scene's samples are its accumulated means, as the CLI's.
  const accumulator = isPathTraced(packed) ? new PathAccumulator(buffer.width, buffer.height, exposureScale(packed)) : null;
  const handle: RenderHandle = pool.render(packed, {
    onTile: (tile, data) => {
      samples.paintTile(tile, data);
      doneWeight += weight(tile);
    },
    onPathTile: (tile, sums) => {
      accumulator!.add(tile, sums);
      doneWeight += weight(tile);
    },
    onWorkerError,
  });
  return {
    done: handle.done.then(() => {
      accumulator?.writeImage(samples.samples);
      const { width, height } = imageSize(packed);
      const canvas = document.createElement('canvas');
      canvas.width = width;
      canvas.height = height;
      const context = canvas.getContext('2d', { alpha: false });
      if (!context) throw new Error('the browser gave no 2D context for the exported image');
      const pixels = context.createImageData(width, height);
      resolvePixels(samples, supersampling(packed), width, height, pixels.data);
      context.putImageData(pixels, 0, 0);
      return canvas;
    }),
    progress: () => (totalWeight > 0 ? doneWeight / totalWeight : 1),
    cancel: () => handle.cancel(),
  };
}
