/**
 * The WebAssembly kernel against the JavaScript tracer: the same bytes and ray counts for every
 * project scene, whole, and for every corpus scene over its first four passes (a sixteenth of its
 * samples, spread over the whole image: the JavaScript tracer is the slow side of the test).
 */

import { readdirSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { loadSceneFile } from '../../src/node/load-scene.ts';
import { SAMPLE_BYTES, createTileTracer, planTiles, renderSamples, sampleBufferSize, sampleCount, type PackedScene, type TraceEngine } from '../../src/tracer/index.ts';
import { sceneNames, scenePath } from '../golden/goldens.ts';
import { CORPUS_DIR, corpusSkipReason } from '../support/shared.ts';

const corpusSkip = corpusSkipReason();
const corpus = corpusSkip ? [] : readdirSync(join(CORPUS_DIR, 'scenes')).filter((f) => f.endsWith('.rt')).map((f) => join(CORPUS_DIR, 'scenes', f));

/** The bytes of every tile of the first `passes` passes, one after another, and the rays they took. */
function traceCoarsePasses(packed: PackedScene, engine: TraceEngine, passes: number) {
  const { width, height } = sampleBufferSize(packed);
  const tracer = createTileTracer(packed, engine);
  const tiles = planTiles(width, height).filter((tile) => tile.pass < passes);
  const bytes = new Uint8Array(tiles.reduce((sum, tile) => sum + sampleCount(tile) * SAMPLE_BYTES, 0));
  let at = 0;
  for (const tile of tiles) {
    const out = bytes.subarray(at, at + sampleCount(tile) * SAMPLE_BYTES);
    tracer.traceTile(tile, out);
    at += out.length;
  }
  return { bytes, rays: tracer.rayCounts() };
}

function differingBytes(a: Uint8Array, b: Uint8Array): number {
  let differing = 0;
  for (let i = 0; i < a.length; i++) if (a[i] !== b[i]) differing++;
  return differing + Math.abs(a.length - b.length);
}

describe('the WebAssembly kernel', () => {
  it.each(sceneNames())('traces the project scene %s to the same bytes and rays as the JavaScript tracer', async (name) => {
    const { packed } = await loadSceneFile(scenePath(name));
    const kernel = renderSamples(packed!, 'kernel');
    const javascript = renderSamples(packed!, 'javascript');
    expect(differingBytes(kernel.image.samples, javascript.image.samples)).toBe(0);
    expect(kernel.rays).toEqual(javascript.rays);
    expect(kernel.rays.camera).toBeGreaterThan(0);
  });

  it.skipIf(corpusSkip !== null).each(corpus)('traces the first four passes of %s to the same bytes and rays as the JavaScript tracer', async (file) => {
    const { packed } = await loadSceneFile(file);
    const kernel = traceCoarsePasses(packed!, 'kernel', 4);
    const javascript = traceCoarsePasses(packed!, 'javascript', 4);
    expect(differingBytes(kernel.bytes, javascript.bytes)).toBe(0);
    expect(kernel.rays).toEqual(javascript.rays);
    expect(kernel.rays.camera).toBeGreaterThan(0);
  });
});
