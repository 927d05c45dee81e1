/**
 * Renders a whole packed scene on the calling thread, pass by pass. Tests and single-threaded
 * tools use it; the CLI and the browser hand the same tiles to worker pools instead.
 */

import type { TraceEngine } from '../kernel/engine.ts';
import { createTileTracer } from '../kernel/kernel.ts';
import { SampleImage } from './sample-image.ts';
import type { RayCounts } from '../tile-tracer.ts';
import { refinesEdges, sampleBufferSize, type PackedScene } from '../pack/packed-scene.ts';
import { planTiles, sampleCount } from '../passes.ts';
import { SAMPLE_BYTES } from '../tile-tracer.ts';

export function renderSamples(packed: PackedScene, engine?: TraceEngine): { image: SampleImage; rays: RayCounts } {
  const { width, height } = sampleBufferSize(packed);
  const tracer = createTileTracer(packed, engine);
  const image = new SampleImage(width, height);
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
