/**
 * The text the page offers to insert is valid `.rt`: the New template, each block example of the
 * reference panel and each key's example line, checked by the one scene pipeline.
 */

import { describe, expect, it } from 'vitest';
import { BLOCKS, KEYS } from '../../src/scene-lang/index.ts';
import { blockExample, keyExample } from '../../src/app/reference-examples.ts';
import { NEW_SCENE_TEMPLATE } from '../../src/app/scene-template.ts';
import { build, located } from '../support/scenes.ts';

describe('the New template', () => {
  it('builds with no diagnostic at all, and draws its two items', () => {
    const built = build(NEW_SCENE_TEMPLATE);
    expect(located(built.diagnostics)).toEqual([]);
    expect(built.scene?.items.count).toBe(2);
    expect(built.scene?.lights.length).toBe(2);
  });
});

describe('the reference examples', () => {
  it('of every block, together, build with no diagnostic', () => {
    // A group draws the items of its id: the item example becomes its template.
    const text = BLOCKS.map((block) => blockExample(block.name)).join('\n') + '\nitem {\n  type sphere\n  radius 10\n  group_id 1\n}\n';
    expect(located(build(text).diagnostics)).toEqual([]);
  });

  it.each(KEYS.map((spec) => [`${spec.block}.${spec.key}`, spec] as const))('%s: its line is read without an error', (_, spec) => {
    const line = keyExample(spec);
    expect(line.startsWith(`${spec.key} `)).toBe(true);
    const host = spec.block === 'item' ? 'item {\n  type sphere\n' : spec.block === 'group' ? 'group {\n  id 1\n' : `${spec.block} {\n`;
    const text = `${host}  ${line}\n}\nitem {\n  type sphere\n  radius 10\n}\n`;
    const errors = build(text).diagnostics.filter((d) => d.severity === 'error');
    expect(located(errors)).toEqual([]);
  });
});
