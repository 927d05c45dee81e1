/** Picking: the item a pixel of the image shows, through the tracer's own camera ray. */

import { describe, expect, it } from 'vitest';
import {
  PixelItemIds,
  SAMPLE_BYTES,
  createTileTracer,
  imageSize,
  pickedSample,
  planTiles,
  probeItem,
  refinesEdges,
  sampleBufferSize,
  sampleCount,
  supersampling,
  type PackedScene,
} from '../../src/tracer/index.ts';
import { buildClean } from '../support/scenes.ts';

/** A block of the language, one entry a line. */
const block = (name: string, ...entries: string[]) => `${name}\n{\n${entries.map((entry) => `  ${entry}\n`).join('')}}\n`;

/** An eye at the origin looking along +x (blocks 0 and 1); the image's centre looks straight ahead. */
const SCENE = (highdef: number, items: string, sampling = 'corner') =>
  block('global', 'width 200', 'height 100', 'distscreen 100', `highdef ${highdef}`, `sampling ${sampling}`) + block('eye', 'coords 0 0 0') + items;

const SPHERE_AHEAD = block('item', 'type sphere', 'coords 300 0 0', 'radius 40', 'color FF0000');

describe('probeItem', () => {
  it('picks the sphere at the pixel at its centre', () => {
    const { packed } = buildClean(SCENE(1, block('item', 'type sphere', 'coords 300 0 300', 'radius 10') + SPHERE_AHEAD));
    expect(probeItem(packed, 100, 50)).toBe(1);
  });

  it('gives −1 for a pixel of the background', () => {
    const { packed } = buildClean(SCENE(1, SPHERE_AHEAD));
    expect(probeItem(packed, 0, 0)).toBe(-1);
    expect(probeItem(packed, 199, 99)).toBe(-1);
  });

  it('picks the same item with supersampling, through the pixel’s picked sample', () => {
    const { packed } = buildClean(SCENE(3, SPHERE_AHEAD));
    expect(pickedSample(3, 100, 50)).toEqual({ x: 300, y: 150 });
    expect(probeItem(packed, 100, 50)).toBe(0);
    expect(probeItem(packed, 0, 0)).toBe(-1);
  });

  it('maps a group copy to its template’s block and its group block', () => {
    const text = SCENE(
      1,
      block('item', 'type plane', 'coords 0 0 -500') +
        block('item', 'type sphere', 'radius 40', 'group_id 7') +
        block('group', 'id 7', 'coords 300 200 0') +
        block('group', 'id 7', 'coords 300 0 0'),
    );
    const { packed, scene } = buildClean(text);
    const picked = probeItem(packed, 100, 50);
    // Drawn order: the plane, then one copy of the template per group block.
    expect(picked).toBe(2);
    expect(scene.items.sourceBlock[picked]).toBe(3);
    expect(scene.items.groupBlock[picked]).toBe(5);
  });
});

/** The item id of every pixel, assembled from the ids the kernel writes beside the colours. */
function pixelIds(packed: PackedScene): PixelItemIds {
  const { width, height } = sampleBufferSize(packed);
  const size = imageSize(packed);
  const tracer = createTileTracer(packed, 'simd');
  const pixels = new PixelItemIds(size.width, size.height, supersampling(packed));
  // Finest pass first: the ids do not depend on the order tiles arrive in.
  for (const tile of planTiles(width, height, refinesEdges(packed)).reverse()) {
    const ids = new Int32Array(sampleCount(tile));
    tracer.traceTile(tile, new Uint8Array(ids.length * SAMPLE_BYTES), ids);
    pixels.paintTile(tile, ids);
  }
  return pixels;
}

describe('the item ids of a traced image', () => {
  const cases = [
    ...[1, 2, 0.5].map((highdef) => [highdef, 'corner'] as const),
    ...(['middle', 'grid', 'random', 'jittered', 'adaptive'] as const).flatMap((sampling) => [[2, sampling] as const, [0.5, sampling] as const]),
  ];
  it.each(cases)('are what probeItem picks at every pixel (highdef %s, sampling %s)', (highdef, sampling) => {
    const { packed } = buildClean(
      SCENE(
        highdef,
        block('light', 'coords 0 100 100') +
          block('item', 'type plane', 'coords 0 0 -60', 'checkerboard 20') +
          block('item', 'type sphere', 'radius 30', 'group_id 2') +
          block('group', 'id 2', 'coords 300 60 0') +
          block('group', 'id 2', 'coords 300 -60 0'),
        sampling,
      ),
    );
    const { ids, width, height } = pixelIds(packed);
    const seen = new Set<number>();
    for (let y = 0; y < height; y++) {
      for (let x = 0; x < width; x++) {
        const id = ids[y * width + x];
        if (id !== probeItem(packed, x, y)) expect({ x, y, id }).toEqual({ x, y, id: probeItem(packed, x, y) });
        seen.add(id);
      }
    }
    // The background, the plane and both copies of the sphere; no pixel left without an id.
    expect([...seen].sort()).toEqual([-1, 0, 1, 2]);
  });
});
