/** Picking: the item a pixel of the image shows, through the tracer's own camera ray. */

import { describe, expect, it } from 'vitest';
import { pickedSample, probeItem } from '../../src/tracer/index.ts';
import { buildClean } from '../support/scenes.ts';

/** A block of the language, one entry a line. */
const block = (name: string, ...entries: string[]) => `${name}\n{\n${entries.map((entry) => `  ${entry}\n`).join('')}}\n`;

/** An eye at the origin looking along +x (blocks 0 and 1); the image's centre looks straight ahead. */
const SCENE = (highdef: number, items: string) =>
  block('global', 'width 200', 'height 100', 'distscreen 100', `highdef ${highdef}`) + block('eye', 'coords 0 0 0') + items;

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
