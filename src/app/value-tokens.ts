/**
 * The values of one line of `.rt` text as the editor's handles see them (colour swatches, number
 * scrubbing): the key, then each value token with its kind from the key table, and the
 * arithmetic of scrubbing a number as written. Pure: a line's text in, offsets and text out.
 */

import { keySpec, type BlockName, type ValueKind } from '../scene-lang/keys.ts';
import { COLOUR_WORD, DECIMAL_WORD } from '../scene-lang/value-words.ts';

/** A value token of a line: its offsets in the document and its kind. */
export interface ValueToken {
  readonly from: number;
  readonly to: number;
  readonly text: string;
  readonly kind: ValueKind;
}

/** Kinds whose values are numbers a drag can scrub. */
const SCRUBBED: ReadonlySet<ValueKind> = new Set(['number', 'percent', 'degrees', 'integer']);

/**
 * The value tokens of a line (starting at document offset `lineFrom`) inside block `block`: words
 * after the key, up to a `#` comment, of the kind the key table gives the key; none for an unknown
 * key, a path or a word value.
 */
export function valueTokens(line: string, lineFrom: number, block: BlockName): ValueToken[] {
  const hash = line.indexOf('#');
  const code = hash >= 0 ? line.slice(0, hash) : line;
  const words = [...code.matchAll(/[^\s{}]+/g)];
  if (words.length < 2) return [];
  const spec = keySpec(block, words[0][0]);
  if (!spec || spec.kind === 'path' || spec.kind === 'choice') return [];
  const out: ValueToken[] = [];
  for (const word of words.slice(1)) {
    const text = word[0];
    const fits = spec.kind === 'colour' ? COLOUR_WORD.test(text) : DECIMAL_WORD.test(text);
    if (fits) out.push({ from: lineFrom + word.index!, to: lineFrom + word.index! + text.length, text, kind: spec.kind });
  }
  return out;
}

/** Whether a token is a number a drag can scrub. */
export const scrubbable = (token: ValueToken) => SCRUBBED.has(token.kind);

/** Decimals a number is written with (`40` 0, `0.25` 2; an exponent counts as written: `1e-3` 3). */
export function decimalsOf(text: string): number {
  const match = /^[+-]?\d*(?:\.(\d*))?(?:[eE]([+-]?\d+))?$/.exec(text);
  if (!match) return 0;
  return Math.max(0, (match[1]?.length ?? 0) - Number(match[2] ?? 0));
}

/**
 * `text` (a number) moved by `steps` of its last written digit (`40` by 3 is `43`, `0.25` by −5 is
 * `0.2`, written with the same decimals: `0.20`), an integer key staying whole.
 */
export function scrubNumber(text: string, steps: number, kind: ValueKind): string {
  const decimals = kind === 'integer' ? 0 : decimalsOf(text);
  const value = Number(text) + steps * 10 ** -decimals;
  const fixed = value.toFixed(decimals);
  return /^-0(\.0*)?$/.test(fixed) ? fixed.slice(1) : fixed;
}

/** A colour token as `<input type="color">` writes it (`#rrggbb`). */
export const inputColour = (text: string) => `#${text.toLowerCase()}`;

/** The value a colour input gave, written in the case of the token it replaces (upper unless the token had lower-case letters). */
export function colourText(inputValue: string, replaced: string): string {
  const hex = inputValue.replace(/^#/, '');
  return /[a-f]/.test(replaced) ? hex.toLowerCase() : hex.toUpperCase();
}
