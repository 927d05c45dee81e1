/** The editor's value handles: a line's value tokens by kind, and scrubbing a number as written. */

import { describe, expect, it } from 'vitest';
import { colourText, decimalsOf, inputColour, scrubNumber, scrubbable, valueTokens } from '../../src/app/value-tokens.ts';

describe('valueTokens', () => {
  it('finds colours after colour keys and numbers after number keys, not in comments', () => {
    const tokens = valueTokens('  color   E0322C   # red, 000000 is black', 100, 'item');
    expect(tokens).toEqual([{ from: 110, to: 116, text: 'E0322C', kind: 'colour' }]);
    const coords = valueTokens('  coords  40 -90.5 0', 0, 'item');
    expect(coords.map((t) => [t.text, t.kind, t.from])).toEqual([['40', 'number', 10], ['-90.5', 'number', 13], ['0', 'number', 19]]);
    expect(coords.every(scrubbable)).toBe(true);
    expect(valueTokens('  tex  a.png', 0, 'item')).toEqual([]);
    expect(valueTokens('  type sphere', 0, 'item')).toEqual([]);
    expect(valueTokens('  nonsense 4', 0, 'item')).toEqual([]);
    expect(valueTokens('  rot 0 24 0', 0, 'eye').map((t) => t.kind)).toEqual(['degrees', 'degrees', 'degrees']);
    expect(valueTokens('  l_color 000000', 0, 'global')[0].kind).toBe('colour');
  });
});

describe('scrubNumber', () => {
  it('moves by the last written digit and keeps the decimals', () => {
    expect(decimalsOf('40')).toBe(0);
    expect(decimalsOf('0.25')).toBe(2);
    expect(decimalsOf('.5')).toBe(1);
    expect(decimalsOf('1e-3')).toBe(3);
    expect(scrubNumber('40', 3, 'number')).toBe('43');
    expect(scrubNumber('0.25', -5, 'number')).toBe('0.20');
    expect(scrubNumber('1', -2, 'number')).toBe('-1');
    expect(scrubNumber('0.1', -1, 'number')).toBe('0.0');
    expect(scrubNumber('640', 7, 'integer')).toBe('647');
  });
});

describe('colours', () => {
  it('passes colours to and from a colour input in the token’s case', () => {
    expect(inputColour('E0322C')).toBe('#e0322c');
    expect(colourText('#00ff80', 'E0322C')).toBe('00FF80');
    expect(colourText('#00ff80', 'e0322c')).toBe('00ff80');
  });
});
