/**
 * Renders a whole packed scene on the calling thread, pass by pass. Tests and single-threaded
 * tools use it; the CLI and the browser hand the same tiles to worker pools instead.
 */

import { SampleImage } from './image.ts';
import { sampleBufferSize, type PackedScene } from './packed-scene.ts';
import { planTiles, sampleCount } from './passes.ts';
import { SAMPLE_BYTES, TileRenderer } from './render-tile.ts';

export function renderSamples(packed: PackedScene): { image: SampleImage; renderer: TileRenderer } {
  const { width, height } = sampleBufferSize(packed);
  const renderer = new TileRenderer(packed);
  const image = new SampleImage(width, height);
  const tiles = planTiles(width, height);
  let scratch = new Uint8Array(0);
  for (const tile of tiles) {
    const bytes = sampleCount(tile) * SAMPLE_BYTES;
    if (scratch.length < bytes) scratch = new Uint8Array(bytes);
    const out = scratch.subarray(0, bytes);
    renderer.traceTile(tile, out);
    image.paintTile(tile, out);
  }
  return { image, renderer };
}
