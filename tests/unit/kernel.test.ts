/**
 * The kernel's three builds against each other (`scalar` and `js` held to `simd`): the same bytes,
 * item ids and ray counts for every project scene and every corpus scene, whole, and for each
 * scene below made to reach an edge (ties inside pairs, axis-parallel rays, meshes, optics).
 *
 * And, until it is removed, the SIMD kernel against the hand-written JavaScript tracer
 * (`handwritten`): every project scene, whole, and every corpus scene over its first four passes
 * (a sixteenth of its samples, spread over the whole image: it is the slow side of the test).
 */

import { execFile } from 'node:child_process';
import { readdirSync } from 'node:fs';
import { join } from 'node:path';
import { promisify } from 'node:util';
import { describe, expect, it } from 'vitest';
import { loadSceneFile } from '../../src/node/load-scene.ts';
import {
  REFINE_PASS,
  SAMPLE_BYTES,
  createTileTracer,
  drawnItemCount,
  packScene,
  planTiles,
  refinesEdges,
  renderSamples,
  sampleBufferSize,
  sampleCount,
  type PackedScene,
  type TraceEngine,
} from '../../src/tracer/index.ts';
import { SAMPLING_STRATEGIES } from '../../src/scene-lang/index.ts';
import { MAX_TREE_RAYS } from '../../src/scene-lang/keys.ts';
import { icosphere, terrain, torusKnot } from '../../src/meshes/generate.ts';
import { Header, ITEM_STRIDE, ItemField, PAIR_STRIDE, PairField, PairKind } from '../../src/tracer/layout.ts';
import { sceneViews } from '../../src/tracer/packed-scene.ts';
import { meshTestScenes } from '../support/mesh-scenes.ts';
import { buildClean } from '../support/scenes.ts';
import { sceneNames, scenePath } from '../golden/goldens.ts';
import { CORPUS_DIR, REPO_ROOT, corpusSkipReason } from '../support/shared.ts';

const run = promisify(execFile);
const NO_WASM_PROBE = join(REPO_ROOT, 'tests/support/no-wasm-probe.ts');
const corpusSkip = corpusSkipReason();
const corpus = corpusSkip ? [] : readdirSync(join(CORPUS_DIR, 'scenes')).filter((f) => f.endsWith('.rt')).map((f) => join(CORPUS_DIR, 'scenes', f));

/**
 * The bytes and item ids of every tile of the first `passes` passes (the adaptive refine pass
 * being the seventh), one after another, and the rays they took.
 */
function traceCoarsePasses(packed: PackedScene, engine: TraceEngine, passes: number) {
  const { width, height } = sampleBufferSize(packed);
  const tracer = createTileTracer(packed, engine);
  const tiles = planTiles(width, height, refinesEdges(packed)).filter((tile) => tile.pass < passes);
  const samples = tiles.reduce((sum, tile) => sum + sampleCount(tile), 0);
  const bytes = new Uint8Array(samples * SAMPLE_BYTES);
  const ids = new Int32Array(samples);
  let at = 0;
  for (const tile of tiles) {
    const count = sampleCount(tile);
    tracer.traceTile(tile, bytes.subarray(at * SAMPLE_BYTES, (at + count) * SAMPLE_BYTES), ids.subarray(at, at + count));
    at += count;
  }
  return { bytes, ids, rays: tracer.rayCounts() };
}

function differingBytes(a: Uint8Array, b: Uint8Array): number {
  let differing = 0;
  for (let i = 0; i < a.length; i++) if (a[i] !== b[i]) differing++;
  return differing + Math.abs(a.length - b.length);
}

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
});

describe('the WebAssembly kernel', () => {
  it.each(sceneNames())('traces the project scene %s to the same bytes and rays as the JavaScript tracer', async (name) => {
    const { packed } = await loadSceneFile(scenePath(name));
    const kernel = renderSamples(packed!, 'simd');
    const javascript = renderSamples(packed!, 'handwritten');
    expect(differingBytes(kernel.image.samples, javascript.image.samples)).toBe(0);
    expect(kernel.rays).toEqual(javascript.rays);
    expect(kernel.rays.camera).toBeGreaterThan(0);
  });

  it.each(sceneNames())('writes the same item ids as the JavaScript tracer for the project scene %s', async (name) => {
    const { packed } = await loadSceneFile(scenePath(name));
    const kernel = traceCoarsePasses(packed!, 'simd', REFINE_PASS + 1);
    const javascript = traceCoarsePasses(packed!, 'handwritten', REFINE_PASS + 1);
    expect(kernel.ids).toEqual(javascript.ids);
    // Every id is an item or the background, and some camera ray hits something.
    const items = drawnItemCount(packed!);
    expect(kernel.ids.every((id) => id >= -1 && id < items)).toBe(true);
    expect(kernel.ids.some((id) => id >= 0)).toBe(true);
  });

  it.skipIf(corpusSkip !== null).each(corpus)('traces the first four passes of %s to the same bytes and rays as the JavaScript tracer', async (file) => {
    const { packed } = await loadSceneFile(file);
    const kernel = traceCoarsePasses(packed!, 'simd', 4);
    const javascript = traceCoarsePasses(packed!, 'handwritten', 4);
    expect(differingBytes(kernel.bytes, javascript.bytes)).toBe(0);
    expect(kernel.ids).toEqual(javascript.ids);
    expect(kernel.rays).toEqual(javascript.rays);
    expect(kernel.rays.camera).toBeGreaterThan(0);
  });
});

/** A small scene of edges for the sampling strategies: a checkered ball, thin posts, a checker floor. */
const samplingScene = (sampling: string, highdef: string, threshold = '') =>
  `global {\n width 40\n height 30\n distscreen 60\n highdef ${highdef}\n sampling ${sampling}\n${threshold ? ` sampling_threshold ${threshold}\n` : ''}}\n` +
  'eye {\n coords -100 0 10\n}\nlight {\n coords -60 40 60\n}\n' +
  'item {\n type sphere\n radius 22\n checkerboard 9\n color FF2000\n reflect 30\n}\n' +
  'item {\n type cylinder\n coords -40 12 0\n radius 0.6\n color 20E040\n}\n' +
  'item {\n type plane\n coords 0 0 -20\n checkerboard 4\n color F0F0F0\n}\n';

describe('the WebAssembly kernel with each sampling strategy', () => {
  const cases = SAMPLING_STRATEGIES.flatMap((sampling) =>
    ['0.5', '1', '3', ...(sampling === 'corner' ? ['2 3'] : [])].map((highdef) => [sampling, highdef] as const),
  );
  it.each(cases)('traces sampling %s with highdef %s to the same bytes, item ids and rays as the JavaScript tracer', (sampling, highdef) => {
    const { packed } = buildClean(samplingScene(sampling, highdef));
    const kernel = traceCoarsePasses(packed, 'simd', REFINE_PASS + 1);
    const javascript = traceCoarsePasses(packed, 'handwritten', REFINE_PASS + 1);
    expect(differingBytes(kernel.bytes, javascript.bytes)).toBe(0);
    expect(kernel.ids).toEqual(javascript.ids);
    expect(kernel.rays).toEqual(javascript.rays);
    expect(kernel.rays.camera).toBeGreaterThan(0);
    expectBuildsAgree(packed);
  });

  it.each(['0', '5', '40', '255'])('refines the same samples as the JavaScript tracer at sampling_threshold %s', (threshold) => {
    const { packed } = buildClean(samplingScene('adaptive', '4', threshold));
    const kernel = renderSamples(packed, 'simd');
    const javascript = renderSamples(packed, 'handwritten');
    expect(differingBytes(kernel.image.samples, javascript.image.samples)).toBe(0);
    expect(kernel.rays).toEqual(javascript.rays);
    expectBuildsAgree(packed);
  });
});

/**
 * Coincident floors, cylinders and spheres (ties, inside a pair and between a pair and an
 * unpaired item), a cylinder parallel to the centre camera ray (the linear case) paired with one
 * that the ray hits, seen through transparent items and in mirrors.
 */
const PAIRED_SCENE =
  'global {\n width 64\n height 48\n max_reflect 4\n}\neye {\n coords -100 0 0\n}\nlight {\n coords -50 30 40\n}\n' +
  'item {\n type plane\n coords 0 0 -20\n color ff0000\n reflect 30\n}\n' +
  'item {\n type plane\n coords 0 0 -20\n color 00ff00\n}\n' +
  'item {\n type plane\n coords 0 0 -20\n color 0000ff\n}\n' +
  'item {\n type plane\n coords 0 0 40\n opacity 50\n}\n' +
  'item {\n type cylinder\n radius 3\n coords 0 20 0\n rot 0 90 0\n opacity 60\n}\n' +
  'item {\n type cylinder\n radius 5\n coords 30 0 0\n color ff00ff\n}\n' +
  'item {\n type cylinder\n radius 5\n coords 30 0 0\n color 00ffff\n}\n' +
  'item {\n type cylinder\n radius 4\n coords 50 -20 0\n rot 20 0 0\n reflect 50\n}\n' +
  'item {\n type cylinder\n radius 2\n coords 60 0 0\n limits 0 0 0 0 -5 5\n}\n' +
  'item {\n type sphere\n radius 10\n coords 40 -10 5\n reflect 40\n}\n' +
  'item {\n type sphere\n radius 10\n coords 40 -10 5\n color 00ff00\n}\n' +
  'item {\n type sphere\n radius 6\n coords 20 15 -10\n opacity 50\n}\n' +
  'item {\n type sphere\n radius 4\n coords 60 20 -12\n}\n' +
  'item {\n type sphere\n radius 4\n coords 60 -25 8\n reflect 60\n}\n';

describe('the pairs of unbounded items the kernel tests two at a time', () => {
  it('pair unbounded items of one kind without limits, and list the rest apart in drawn order', () => {
    const { scene } = buildClean(PAIRED_SCENE);
    const lanes = (packed: PackedScene) => {
      const { pairs, unpaired } = sceneViews(packed);
      const paired: [number, number, number][] = [];
      for (let at = 0; at < pairs.length; at += PAIR_STRIDE) {
        paired.push([pairs[at + PairField.Kind * 2], pairs[at + PairField.Item * 2], pairs[at + PairField.Item * 2 + 1]]);
      }
      return { paired, unpaired: Array.from(unpaired) };
    };
    expect(lanes(packScene(scene))).toEqual({
      paired: [[PairKind.Plane, 0, 1], [PairKind.Plane, 2, 3], [PairKind.Cylinder, 4, 5], [PairKind.Cylinder, 6, 7]],
      unpaired: [],
    });
    expect(lanes(packScene(scene, { hierarchy: false }))).toEqual({
      paired: [[PairKind.Plane, 0, 1], [PairKind.Plane, 2, 3], [PairKind.Cylinder, 4, 5], [PairKind.Cylinder, 6, 7], [PairKind.WorldSphere, 9, 10], [PairKind.WorldSphere, 11, 12]],
      unpaired: [8, 13],
    });
  });

  it('take in the items of a hierarchy that would be one leaf', () => {
    const { packed } = buildClean('item {\n type plane\n}\nitem {\n type sphere\n}\nitem {\n type sphere\n coords 5 0 0\n}\n');
    const views = sceneViews(packed);
    expect(views.nodes.length).toBe(0);
    expect(Array.from(views.unbounded)).toEqual([0, 1, 2]);
    expect(views.pairs.length / PAIR_STRIDE).toBe(1);
    expect(Array.from(views.unpaired)).toEqual([0]);
  });

  it.each([true, false])('trace ties and axis-parallel rays to the same bytes and rays as the JavaScript tracer (hierarchy: %s)', (hierarchy) => {
    const { scene } = buildClean(PAIRED_SCENE);
    const packed = packScene(scene, { hierarchy });
    const kernel = renderSamples(packed, 'simd');
    const javascript = renderSamples(packed, 'handwritten');
    expect(differingBytes(kernel.image.samples, javascript.image.samples)).toBe(0);
    expect(kernel.rays).toEqual(javascript.rays);
    // The scalar builds test each pair's items one by one: the same nearest hits and ties.
    expectBuildsAgree(packed);
  });
});

/**
 * The optics at their edges: a glass ball inside water and one crossing its surface (nested and
 * overlapping media), a slab of two planes, a camera under water (it starts inside a medium no
 * ray entered), total internal reflection, a refracting mirror ball (three rays per hit) deep
 * enough to reach the ray-tree limit, a holed texture on glass, and a disc light beside a point
 * light with random rays.
 */
const OPTICS_SCENES = {
  media:
    'global {\n width 64\n height 48\n max_reflect 8\n}\neye {\n coords -120 0 40\n rot 0 20 0\n}\nlight {\n coords -50 30 80\n size 20\n samples 5\n}\nlight {\n coords 0 -60 60\n}\n' +
    'item {\n type plane\n opacity 10\n color 3080c0\n refract_index 1.33\n limits -60 60 -60 60 0 0\n}\n' +
    'item {\n type sphere\n coords 10 -10 -15\n radius 12\n opacity 5\n refract_index 1.5\n}\n' +
    'item {\n type sphere\n coords 0 25 0\n radius 12\n opacity 0\n refract_index 1.6\n reflect 20\n}\n' +
    'item {\n type plane\n coords 0 0 -40\n checkerboard 10\n}\n' +
    'item {\n type plane\n coords 60 0 0\n rot 0 -80 0\n opacity 0\n refract_index 1.5\n}\n' +
    'item {\n type plane\n coords 70 0 0\n rot 0 100 0\n opacity 0\n refract_index 1.5\n}\n' +
    'item {\n type sphere\n coords 40 -30 10\n radius 8\n opacity 30\n refract_index 1.5\n tex t.png\n tex_rep 1\n}\n',
  underWater:
    'global {\n width 48\n height 48\n max_reflect 5\n highdef 1 2\n}\neye {\n coords 0 0 -30\n rot 0 -50 0\n}\nlight {\n coords 0 0 80\n size 30\n samples 3\n}\n' +
    'item {\n type plane\n opacity 0\n refract_index 1.33\n}\n' +
    'item {\n type plane\n coords 0 0 -80\n checkerboard 15\n}\nitem {\n type sphere\n coords 60 0 40\n radius 20\n color ff8000\n}\n',
  deepTree:
    'global {\n width 24\n height 24\n max_reflect 14\n}\neye {\n coords -60 0 0\n}\n' +
    'item {\n type sphere\n radius 20\n opacity 0\n reflect 30\n refract_index 1.5\n}\n' +
    'item {\n type sphere\n radius 8\n opacity 0\n refract_index 2\n}\nitem {\n type plane\n coords 0 0 -30\n checkerboard 8\n reflect 50\n}\n',
};

describe('the kernel on refraction and soft shadows', () => {
  const texture = { width: 4, height: 4, rgba: new Uint8Array(64).map((_, i) => (i % 4 === 3 ? (i % 8 === 3 ? 0 : 128) : i * 16)) };
  it.each(Object.entries(OPTICS_SCENES))('traces %s to the same bytes and rays as the JavaScript tracer', (name, text) => {
    const { packed } = buildClean(text, new Map([['t.png', texture]]));
    const kernel = renderSamples(packed, 'simd');
    const javascript = renderSamples(packed, 'handwritten');
    expect(differingBytes(kernel.image.samples, javascript.image.samples)).toBe(0);
    expect(kernel.rays).toEqual(javascript.rays);
    expect(kernel.rays.transmitted).toBeGreaterThan(0);
    expectBuildsAgree(packed);
    // Every camera ray's tree in the deep scene is cut at the limit.
    if (name === 'deepTree') expect(kernel.rays.reflected + kernel.rays.transmitted).toBe(MAX_TREE_RAYS * kernel.rays.camera);
  });
});

describe('the kernel on triangle meshes', () => {
  const scenes = meshTestScenes({
    knot: torusKnot({ radius: 8, tube: 2.5, tubularSegments: 96, radialSegments: 12 }),
    terrain: terrain(30, { size: 60, height: 4 }),
    sphere: icosphere(3, 9),
  });

  it.each(Object.keys(scenes))('traces the mesh scene "%s" to the same bytes, ids and rays as the JavaScript tracer', (name) => {
    const packed = packScene(scenes[name]());
    const kernel = renderSamples(packed, 'simd');
    const javascript = renderSamples(packed, 'handwritten');
    expect(differingBytes(kernel.image.samples, javascript.image.samples)).toBe(0);
    expect(kernel.rays).toEqual(javascript.rays);
    const kernelIds = traceCoarsePasses(packed, 'simd', 6).ids;
    expect(kernelIds).toEqual(traceCoarsePasses(packed, 'handwritten', 6).ids);
    // The scalar builds take each node's x and y slabs one after the other.
    expectBuildsAgree(packed, 6);
    // The mesh items are seen (the floor is item 0).
    expect(kernelIds.some((id) => id > 0)).toBe(true);
  });

  it('draws a group of one mesh twice from one packed copy of its triangles', () => {
    const packed = packScene(scenes.group());
    const views = sceneViews(packed);
    expect(views.header[Header.ItemCount]).toBe(3);
    expect(views.header[Header.MeshCount]).toBe(1);
    expect([1, 2].map((i) => views.items[i * ITEM_STRIDE + ItemField.Mesh])).toEqual([0, 0]);
  });
});
