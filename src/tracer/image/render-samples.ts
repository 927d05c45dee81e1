/**
 * Renders a whole packed scene on the calling thread, pass by pass. Tests and single-threaded
 * tools use it; the CLI and the browser hand the same tiles to worker pools instead.
 */

import type { TraceEngine } from '../kernel/engine.ts';
import { createTileTracer } from '../kernel/kernel.ts';
import { PATH_SUM_FIELDS } from '../layout.ts';
import { PathAccumulator } from './path-accumulator.ts';
import { SampleImage } from './sample-image.ts';
import type { RayCounts } from '../tile-tracer.ts';
import { exposureScale, isPathTraced, refinesEdges, sampleBufferSize, samplesPerPixel, type PackedScene } from '../pack/packed-scene.ts';
import { planPathTiles, planTiles, sampleCount } from '../passes.ts';
import { SAMPLE_BYTES } from '../tile-tracer.ts';

export function renderSamples(packed: PackedScene, engine?: TraceEngine): { image: SampleImage; rays: RayCounts } {
  const { width, height } = sampleBufferSize(packed);
  const tracer = createTileTracer(packed, engine);
  const image = new SampleImage(width, height);
  if (isPathTraced(packed)) {
    // A path traced scene's buffer is its image: its samples are the accumulated means.
    const accumulator = new PathAccumulator(width, height, exposureScale(packed));
    let sums = new Float64Array(0);
    for (const tile of planPathTiles(width, height, samplesPerPixel(packed))) {
      const length = sampleCount(tile) * PATH_SUM_FIELDS;
      if (sums.length < length) sums = new Float64Array(length);
      const out = sums.subarray(0, length).fill(0);
      tracer.tracePathTile(tile, tile.firstSample, tile.endSample, out);
      accumulator.add(tile, out);
    }
    accumulator.writeImage(image.samples);
    return { image, rays: tracer.rayCounts() };
  }
  const tiles = planTiles(width, height, refinesEdges(packed));
  let scratch = new Uint8Array(0);
  for (const tile of tiles) {
    const bytes = sampleCount(tile) * SAMPLE_BYTES;
    if (scratch.length < bytes) scratch = new Uint8Array(bytes);
    const out = scratch.subarray(0, bytes);
    tracer.traceTile(tile, out);
    image.paintTile(tile, out);
  }
  return { image, rays: tracer.rayCounts() };
}
