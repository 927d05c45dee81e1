/**
 * The kernel's tiles against its other paths: each sample's item id is what the probe
 * of that sample's first camera ray hits (so a tile's samples are in `forEachSample`'s order, the
 * order the painter reads them in), for every project scene and corpus scene over the first passes
 * and for each sampling strategy; the hierarchy and the pairs give the bytes and rays of the plain
 * loop over every item; the camera rays are as many as the sampling says. The bytes of the project
 * scenes and of the corpus are held to their images by `tests/golden` and `tests/conformance`,
 * and its three builds to one another by `engines.test.ts`.
 */

import { readdirSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { loadSceneFile } from '../../src/node/load-scene.ts';
import { KernelProbe, REFINE_PASS, drawnItemCount, forEachSample, packScene, renderSamples, sampleBufferSize, samplingSetup, type PackedScene } from '../../src/tracer/index.ts';
import { MAX_TREE_RAYS } from '../../src/scene-lang/keys.ts';
import { Header, ITEM_STRIDE, ItemField, PAIR_STRIDE, PairField, PairKind } from '../../src/tracer/layout.ts';
import { sceneViews } from '../../src/tracer/pack/packed-scene.ts';
import { OPTICS_SCENES, OPTICS_TEXTURE, PAIRED_SCENE, SAMPLING_CASES, differingBytes, meshEdgeScenes, samplingScene, traceCoarsePasses } from '../support/kernel-cases.ts';
import { buildClean } from '../support/scenes.ts';
import { sceneNames, scenePath } from '../golden/goldens.ts';
import { CORPUS_DIR, corpusSkipReason } from '../support/shared.ts';

const corpusSkip = corpusSkipReason();
const corpus = corpusSkip ? [] : readdirSync(join(CORPUS_DIR, 'scenes')).filter((f) => f.endsWith('.rt')).map((f) => join(CORPUS_DIR, 'scenes', f));

/**
 * The ids of `traceCoarsePasses`'s tiles that are not the item the probe of their sample's first
 * camera ray hits, the sample taken where `forEachSample` says (at most 5, as x, y, id, probed),
 * and how many ids there were.
 */
function idsUnlikeProbes(packed: PackedScene, passes: number) {
  const { tiles, ids } = traceCoarsePasses(packed, undefined, passes);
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

describe('the WebAssembly kernel with each sampling strategy', () => {
  it.each(SAMPLING_CASES)('with sampling %s and highdef %s, writes the probed item as each id and traces the camera rays the sampling asks for', (sampling, highdef) => {
    const { packed } = buildClean(samplingScene(sampling, highdef));
    expect(idsUnlikeProbes(packed, REFINE_PASS).unlike).toEqual([]);
    // Passes 32…1 trace every sample once, with the rays the sampling gives a sample.
    const { rays } = traceCoarsePasses(packed, undefined, REFINE_PASS);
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

describe('the kernel on refraction and soft shadows', () => {
  it.each(Object.entries(OPTICS_SCENES))('traces %s with a hierarchy or without to the same bytes and rays, bending rays', (name, text) => {
    const { scene } = buildClean(text, new Map([['t.png', OPTICS_TEXTURE]]));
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
  const scenes = meshEdgeScenes();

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
