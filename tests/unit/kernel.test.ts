/**
 * The WebAssembly kernel's tiles against its other paths: each sample's item id is what the probe
 * of that sample's first camera ray hits (so a tile's samples are in `forEachSample`'s order, the
 * order the painter reads them in), for every project scene and corpus scene over the first passes
 * and for each sampling strategy; the hierarchy and the pairs give the bytes and rays of the plain
 * loop over every item; the camera rays are as many as the sampling says. The bytes of the project
 * scenes and of the corpus are held to their images by `tests/golden` and `tests/conformance`.
 */

import { readdirSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { loadSceneFile } from '../../src/node/load-scene.ts';
import {
  KernelProbe,
  REFINE_PASS,
  SAMPLE_BYTES,
  createTileTracer,
  drawnItemCount,
  forEachSample,
  packScene,
  planTiles,
  refinesEdges,
  renderSamples,
  sampleBufferSize,
  sampleCount,
  samplingSetup,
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
import { CORPUS_DIR, corpusSkipReason } from '../support/shared.ts';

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
  return { tiles, bytes, ids, rays: tracer.rayCounts() };
}

/**
 * The ids of `traceCoarsePasses`'s tiles that are not the item the probe of their sample's first
 * camera ray hits, the sample taken where `forEachSample` says (at most 5, as x, y, id, probed),
 * and how many ids there were.
 */
function idsUnlikeProbes(packed: PackedScene, passes: number) {
  const { tiles, ids } = traceCoarsePasses(packed, 'kernel', passes);
  const probe = new KernelProbe(packed);
  const unlike: number[][] = [];
  let at = 0;
  for (const tile of tiles) {
    forEachSample(tile, (x, y) => {
      const probed = probe.probe(...probe.firstRay(x, y))?.item ?? -1;
      if (probed !== ids[at] && unlike.length < 5) unlike.push([x, y, ids[at], probed]);
      at++;
    });
  }
  expect(at).toBe(ids.length);
  return { unlike, ids };
}

function differingBytes(a: Uint8Array, b: Uint8Array): number {
  let differing = 0;
  for (let i = 0; i < a.length; i++) if (a[i] !== b[i]) differing++;
  return differing + Math.abs(a.length - b.length);
}

describe('the WebAssembly kernel', () => {
  it.each(sceneNames())('writes as the item id of each sample, in forEachSample order, what the probe of its first ray hits: project scene %s', async (name) => {
    const { packed } = await loadSceneFile(scenePath(name));
    const { unlike, ids } = idsUnlikeProbes(packed!, 4);
    expect(unlike).toEqual([]);
    // Every id is an item or the background, and some camera ray hits something.
    const items = drawnItemCount(packed!);
    expect(ids.every((id) => id >= -1 && id < items)).toBe(true);
    expect(ids.some((id) => id >= 0)).toBe(true);
  });

  it.skipIf(corpusSkip !== null).each(corpus)('writes as the item id of each sample what the probe of its first ray hits: %s, first four passes', async (file) => {
    const { packed } = await loadSceneFile(file);
    expect(idsUnlikeProbes(packed!, 4).unlike).toEqual([]);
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
  it.each(cases)('with sampling %s and highdef %s, writes the probed item as each id and traces the camera rays the sampling asks for', (sampling, highdef) => {
    const { packed } = buildClean(samplingScene(sampling, highdef));
    expect(idsUnlikeProbes(packed, REFINE_PASS).unlike).toEqual([]);
    // Passes 32…1 trace every sample once, with the rays the sampling gives a sample.
    const { rays } = traceCoarsePasses(packed, 'kernel', REFINE_PASS);
    const { width, height } = sampleBufferSize(packed);
    const { raysPerSample } = samplingSetup(sceneViews(packed).header);
    expect(rays.camera).toBe(width * height * raysPerSample);
  });

  it.each(['0', '5', '40', '255'])('traces adaptive sampling at sampling_threshold %s with a hierarchy or without, to the same bytes and rays', (threshold) => {
    const { scene } = buildClean(samplingScene('adaptive', '4', threshold));
    const fast = renderSamples(packScene(scene));
    const plain = renderSamples(packScene(scene, { hierarchy: false }));
    expect(differingBytes(fast.image.samples, plain.image.samples)).toBe(0);
    expect(fast.rays).toEqual(plain.rays);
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

  it('trace ties and axis-parallel rays to the bytes and rays of a packing without a hierarchy, whose pairs differ', () => {
    const { scene } = buildClean(PAIRED_SCENE);
    const fast = renderSamples(packScene(scene));
    const plain = renderSamples(packScene(scene, { hierarchy: false }));
    expect(differingBytes(fast.image.samples, plain.image.samples)).toBe(0);
    expect(fast.rays).toEqual(plain.rays);
    expect(fast.rays.camera).toBeGreaterThan(0);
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
  it.each(Object.entries(OPTICS_SCENES))('traces %s with a hierarchy or without to the same bytes and rays, bending rays', (name, text) => {
    const { scene } = buildClean(text, new Map([['t.png', texture]]));
    const fast = renderSamples(packScene(scene));
    const plain = renderSamples(packScene(scene, { hierarchy: false }));
    expect(differingBytes(fast.image.samples, plain.image.samples)).toBe(0);
    expect(fast.rays).toEqual(plain.rays);
    expect(fast.rays.transmitted).toBeGreaterThan(0);
    // Every camera ray's tree in the deep scene is cut at the limit.
    if (name === 'deepTree') expect(fast.rays.reflected + fast.rays.transmitted).toBe(MAX_TREE_RAYS * fast.rays.camera);
  });
});

describe('the kernel on triangle meshes', () => {
  const scenes = meshTestScenes({
    knot: torusKnot({ radius: 8, tube: 2.5, tubularSegments: 96, radialSegments: 12 }),
    terrain: terrain(30, { size: 60, height: 4 }),
    sphere: icosphere(3, 9),
  });

  it.each(Object.keys(scenes))('writes the probed item as the id of each sample of the mesh scene "%s", and sees its meshes', (name) => {
    const packed = packScene(scenes[name]());
    const { unlike, ids } = idsUnlikeProbes(packed, 6);
    expect(unlike).toEqual([]);
    // The mesh items are seen (the floor is item 0).
    expect(ids.some((id) => id > 0)).toBe(true);
  });

  it('draws a group of one mesh twice from one packed copy of its triangles', () => {
    const packed = packScene(scenes.group());
    const views = sceneViews(packed);
    expect(views.header[Header.ItemCount]).toBe(3);
    expect(views.header[Header.MeshCount]).toBe(1);
    expect([1, 2].map((i) => views.items[i * ITEM_STRIDE + ItemField.Mesh])).toEqual([0, 0]);
  });
});
