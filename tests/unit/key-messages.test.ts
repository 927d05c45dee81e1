/**
 * The messages of two common slips: a colour written with a web colour's `#` (which starts a
 * comment, so the key reads no value), and a key misspelled by a letter or two, which names the
 * block's key it is nearest to.
 */

import { describe, expect, it } from 'vitest';
import { parse } from '../../src/scene-lang/index.ts';
import { editDistance, nearestKey } from '../../src/scene-lang/key-suggestion.ts';
import { located } from '../support/scenes.ts';

const messages = (text: string) => located(parse(text).diagnostics);

describe('a value after `#`', () => {
  it('a colour written with `#` says that `#` starts a comment, and how to write it', () => {
    expect(messages('item {\n type sphere\n color #E0322C\n}')).toEqual([
      'error 3:2-7 `#` starts a comment: write colours without it (color E0322C); color expects a colour RRGGBB (six hex digits)',
    ]);
  });

  it('another key with only a comment after it says why nothing was read', () => {
    expect(messages('item {\n type sphere\n radius #2\n}')).toEqual([
      'error 3:2-8 radius expects 1 number, got nothing: `#` starts a comment, so what follows it on the line is not read',
    ]);
  });

  it('a key with nothing after it still says "got nothing"', () => {
    expect(messages('eye {\n rot\n}')).toEqual(['error 2:2-5 rot expects 3 numbers (degrees), got nothing']);
  });
});

describe('a key close to one of its block', () => {
  it('`radis` in an item suggests `radius`', () => {
    expect(messages('item {\n type sphere\n radis 2\n}')).toEqual(['warning 3:2-7 unknown key "radis" in item (did you mean "radius"?); it has no effect']);
  });

  it('suggests only keys of the block it is in', () => {
    // `samples` is a light's key, not an item's: nothing near it among the item's keys.
    expect(nearestKey('light', 'sampels')).toBe('samples');
    expect(nearestKey('item', 'sampels')).toBeNull();
    expect(messages('item {\n type sphere\n sampels 4\n}')).toEqual(['warning 3:2-9 unknown key "sampels" in item has no effect and is ignored']);
  });

  it('suggests nothing for a word far from every key, or equally near two', () => {
    expect(nearestKey('item', 'bump')).toBeNull();
    expect(nearestKey('item', 'wobble')).toBeNull();
    // `color` and `color2` are both one edit from `colo2`.
    expect(nearestKey('item', 'colo2')).toBeNull();
    expect(nearestKey('item', 'colr')).toBe('color');
  });

  it('counts insertions, deletions, substitutions and swaps as one edit each', () => {
    expect(editDistance('radius', 'radius')).toBe(0);
    expect(editDistance('radis', 'radius')).toBe(1);
    expect(editDistance('raidus', 'radius')).toBe(1);
    expect(editDistance('radiux', 'radius')).toBe(1);
    expect(editDistance('kitten', 'sitting')).toBe(3);
    expect(editDistance('', 'abc')).toBe(3);
    // Past the limit the answer is only "more than the limit".
    expect(editDistance('coords', 'opacity', 2)).toBe(3);
  });
});
