/**
 * The kernel's three builds against each other (`scalar` and `js` held to `simd`): the same bytes,
 * item ids and ray counts for every project scene and every corpus scene, and for each scene of
 * `kernel-cases.ts` made to reach an edge (ties inside pairs, axis-parallel rays, each sampling
 * strategy, meshes, optics). And the fallback a host without WebAssembly takes by itself.
 */

import { execFile } from 'node:child_process';
import { readdirSync } from 'node:fs';
import { join } from 'node:path';
import { promisify } from 'node:util';
import { describe, expect, it } from 'vitest';
import { loadSceneFile } from '../../src/node/load-scene.ts';
import { REFINE_PASS, packScene, renderSamples, type PackedScene } from '../../src/tracer/index.ts';
import { OPTICS_SCENES, OPTICS_TEXTURE, PAIRED_SCENE, SAMPLING_CASES, differingBytes, meshEdgeScenes, samplingScene, traceCoarsePasses } from '../support/kernel-cases.ts';
import { buildClean } from '../support/scenes.ts';
import { CORNELL_BOX, CORNELL_ITEMS, asPathScene, everyLobeScene, pathScene, tracePathFrame } from '../support/path-scenes.ts';
import { meshScene } from '../support/mesh-scenes.ts';
import { icosphere } from '../../src/meshes/generate.ts';
import { sceneNames, scenePath } from '../golden/goldens.ts';
import { CORPUS_DIR, REPO_ROOT, corpusSkipReason } from '../support/shared.ts';

const run = promisify(execFile);
const NO_WASM_PROBE = join(REPO_ROOT, 'tests/support/no-wasm-probe.ts');
const corpusSkip = corpusSkipReason();
const corpus = corpusSkip ? [] : readdirSync(join(CORPUS_DIR, 'scenes')).filter((f) => f.endsWith('.rt')).map((f) => join(CORPUS_DIR, 'scenes', f));

/** The builds held to `simd`: the scalar WebAssembly, and wasm2js's JavaScript of it. */
const OTHER_BUILDS = ['scalar', 'js'] as const;

/**
 * Traces the first `passes` passes of `packed` (every sample, by default) with `simd` and with each
 * of `engines`, and expects the same bytes, item ids and rays.
 */
function expectBuildsAgree(packed: PackedScene, passes = REFINE_PASS + 1, engines: readonly (typeof OTHER_BUILDS)[number][] = OTHER_BUILDS): void {
  const simd = traceCoarsePasses(packed, 'simd', passes);
  expect(simd.rays.camera).toBeGreaterThan(0);
  for (const engine of engines) {
    const other = traceCoarsePasses(packed, engine, passes);
    expect(differingBytes(other.bytes, simd.bytes), `${engine}: bytes differing from simd`).toBe(0);
    expect(other.ids, `${engine}: item ids`).toEqual(simd.ids);
    expect(other.rays, `${engine}: rays`).toEqual(simd.rays);
  }
}

describe("the kernel's three builds", () => {
  it('fall back to js where there is no WebAssembly at all, with the bytes of simd', async () => {
    const scene = scenePath('portals');
    const { stdout } = await run(process.execPath, ['--import', 'tsx', NO_WASM_PROBE, scene], { cwd: REPO_ROOT, maxBuffer: 64 * 1024 * 1024 });
    const probe = JSON.parse(stdout.trim().split('\n').pop()!);
    expect([probe.engine, probe.hasWebAssembly]).toEqual(['js', false]);
    const { packed } = await loadSceneFile(scene);
    const simd = renderSamples(packed!, 'simd');
    expect(probe.rays).toEqual(simd.rays);
    expect(differingBytes(new Uint8Array(Buffer.from(probe.samples, 'base64')), simd.image.samples)).toBe(0);
  });

  it.each(sceneNames())('trace the project scene %s to the same bytes, item ids and rays', async (name) => {
    const { packed } = await loadSceneFile(scenePath(name));
    expectBuildsAgree(packed!);
  });

  // Whole for scalar; for js (several times slower) the first four passes, a sixteenth of the
  // samples spread over the image: the CLI's tests (cli.test.ts) render some of these whole with it.
  it.skipIf(corpusSkip !== null).each(corpus)('trace the corpus scene %s to the same bytes, item ids and rays', async (file) => {
    const { packed } = await loadSceneFile(file);
    expectBuildsAgree(packed!, REFINE_PASS + 1, ['scalar']);
    expectBuildsAgree(packed!, 4, ['js']);
  });

  it.each(SAMPLING_CASES)('trace sampling %s with highdef %s to the same bytes, item ids and rays', (sampling, highdef) => {
    expectBuildsAgree(buildClean(samplingScene(sampling, highdef)).packed);
  });

  it.each(['0', '5', '40', '255'])('refine the same samples at sampling_threshold %s', (threshold) => {
    expectBuildsAgree(buildClean(samplingScene('adaptive', '4', threshold)).packed);
  });

  // The scalar builds test each pair's items one by one: the same nearest hits and ties.
  it.each([true, false])('trace ties and axis-parallel rays to the same bytes, item ids and rays (hierarchy: %s)', (hierarchy) => {
    expectBuildsAgree(packScene(buildClean(PAIRED_SCENE).scene, { hierarchy }));
  });

  it.each(Object.entries(OPTICS_SCENES))('trace the optics scene %s to the same bytes, item ids and rays', (_name, text) => {
    expectBuildsAgree(buildClean(text, new Map([['t.png', OPTICS_TEXTURE]])).packed);
  });

  // The scalar builds take each node's x and y slabs one after the other.
  const meshes = meshEdgeScenes();
  it.each(Object.keys(meshes))('trace the mesh scene "%s" to the same bytes, item ids and rays', (name) => {
    expectBuildsAgree(packScene(meshes[name]()), 6);
  });

  // Path tiles: the same sums (exact doubles), item ids, rays and non-finite count.
  const pathScenes = {
    'the Cornell-like box': () => pathScene(CORNELL_BOX, { items: CORNELL_ITEMS }),
    'every lobe and emitter': () => everyLobeScene(),
    // A smooth icosphere mesh emitting over a glossy floor.
    'an emitting mesh': () =>
      asPathScene(packScene(meshScene(CORNELL_BOX + 'item {\n type sphere\n coords 0 0 20\n rot 10 20 30\n}\n', [icosphere(1, 8)], [{ mesh: 0, smooth: true }], undefined, 2)), {
        items: [...CORNELL_ITEMS.slice(0, 5), {}, { albedo: [0.5, 0.5, 0.5], roughness: 0.2 }, { albedo: [0.5, 0.5, 0.5] }, { emission: [5, 4, 3] }],
      }),
  };
  it.each(Object.keys(pathScenes))('trace path tiles of %s to the same sums, item ids and rays', (name) => {
    const packed = pathScenes[name as keyof typeof pathScenes]();
    const simd = tracePathFrame(packed, 0, 3, 'simd');
    expect(simd.rays.shadow).toBeGreaterThan(0);
    for (const engine of OTHER_BUILDS) {
      const other = tracePathFrame(packed, 0, 3, engine);
      expect(other.sums, `${engine}: sums`).toEqual(simd.sums);
      expect(other.ids, `${engine}: item ids`).toEqual(simd.ids);
      expect([other.rays, other.nonFinite], `${engine}: rays`).toEqual([simd.rays, simd.nonFinite]);
    }
  });
});
