/**
 * The edge scenes' images pinned to exact bytes. The kernel's builds are held to one another
 * (`engines.test.ts`) and its tiles to its probes (`kernel.test.ts`), but a change that alters all
 * three builds alike would pass both: so the samples and item ids of every pass of each edge
 * scene must give the SHA-256 digests frozen in `tests/support/edge-digests.json`, taken at
 * d4e19e2, where the hand-written JavaScript tracer (since removed) and the kernel traced them
 * byte for byte alike. How they were made, and how to make them again on purpose: the header of
 * `scripts/edge-digests.ts`.
 */

import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { icosphere, terrain, torusKnot } from '../../src/meshes/generate.ts';
import { buildSceneWith } from '../../src/scene-lang/index.ts';
import { SAMPLE_BYTES, createTileTracer, packScene, planTiles, refinesEdges, sampleBufferSize, sampleCount } from '../../src/tracer/index.ts';
import { EDGE_DIGESTS_FILE, edgeCases, edgeDigest, type EdgeDigest, type TracerModules } from '../support/edge-digests.ts';
import { meshTestScenes } from '../support/mesh-scenes.ts';

const frozen = (JSON.parse(readFileSync(EDGE_DIGESTS_FILE, 'utf8')) as { digests: Record<string, EdgeDigest> }).digests;
const modules = { buildSceneWith, packScene, createTileTracer, planTiles, refinesEdges, sampleBufferSize, sampleCount, SAMPLE_BYTES, torusKnot, terrain, icosphere, meshTestScenes } as unknown as TracerModules;
const cases = edgeCases(modules);

describe('the edge scenes, traced by simd', () => {
  it('are the cases the digests were frozen for, no more and no fewer', () => {
    expect(Object.keys(cases).sort()).toEqual(Object.keys(frozen).sort());
  });

  it.each(Object.keys(cases))('%s gives the samples and item ids of d4e19e2', (name) => {
    expect(edgeDigest(modules, cases[name](), 'simd')).toEqual(frozen[name]);
  });
});
