/**
 * Rewriting a key's values in `.rt` text from its parse, for the gestures (camera, items,
 * numbers): the changes touch only the value tokens they replace (or insert one line, or one
 * block), so the rest of the text stays byte for byte. Pure: text and syntax tree in, changes out.
 */

import type { Block, Entry, SceneAst } from '../scene-lang/ast.ts';
import type { BlockName } from '../scene-lang/keys.ts';
import type { Camera, Vec3 } from './camera-math.ts';

/** One replacement of the text: offsets of the text it applies to (CodeMirror's change spec). */
export interface TextEdit {
  readonly from: number;
  readonly to: number;
  readonly insert: string;
}

/** Decimals kept for coordinates: 0.01 of a unit, where the gallery's scenes span hundreds of units. */
export const COORD_DECIMALS = 2;
/** Decimals kept for angles: 0.01° moves a point by under 0.2 pixels at `distscreen` 1000. */
export const ANGLE_DECIMALS = 2;

/**
 * `value` rounded to `decimals` places and written as briefly as it reads: no trailing zeros, no
 * `-0`, no exponent (`1e-7` rounds to `0`).
 */
export function formatNumber(value: number, decimals: number): string {
  if (!Number.isFinite(value)) return '0';
  const fixed = value.toFixed(decimals);
  const trimmed = fixed.includes('.') ? fixed.replace(/0+$/, '').replace(/\.$/, '') : fixed;
  return trimmed === '-0' ? '0' : trimmed;
}

/** Three numbers as a key's values, separated by one space. */
export function formatVec3(values: Vec3, decimals: number): string {
  return values.map((v) => formatNumber(v, decimals)).join(' ');
}

/** The last entry of `key` in `block` (a key given twice takes its last value), or undefined. */
export function lastEntry(block: Block, key: string): Entry | undefined {
  let found: Entry | undefined;
  for (const entry of block.entries) if (entry.key === key) found = entry;
  return found;
}

/** The blocks named `name`, in text order. */
export function blocksNamed(ast: SceneAst, name: BlockName): Block[] {
  return ast.blocks.filter((block) => block.name === name);
}

/** The block whose span holds `offset` (its ends included), or undefined. */
export function blockAt(ast: SceneAst, offset: number): Block | undefined {
  return ast.blocks.find((block) => block.nameSpan.from <= offset && offset <= block.span.to);
}

/** Characters a key is padded to, as the gallery's scenes align their values (`coords  `, `rot     `). */
const KEY_COLUMN = 8;

const keyLine = (indent: string, key: string, values: string) => `${indent}${key.padEnd(KEY_COLUMN - 1)} ${values}`;

/** The leading white space of the line that holds `offset`. */
function indentAt(text: string, offset: number): string {
  const start = text.lastIndexOf('\n', offset - 1) + 1;
  return /^[ \t]*/.exec(text.slice(start, offset))![0];
}

/**
 * The change that sets `key` of `block` to `values`: its last entry's values replaced (all of
 * them, from the first value to the end of the entry, so a wrong count or bad token is mended),
 * or, when the block lacks the key, a new line before the block's closing brace.
 */
export function setKey(text: string, block: Block, key: string, values: string): TextEdit {
  const entry = lastEntry(block, key);
  if (entry) {
    const from = entry.valueSpans.length > 0 ? entry.valueSpans[0].from : entry.keySpan.to;
    const to = entry.valueSpans.length > 0 ? entry.valueSpans[entry.valueSpans.length - 1].to : entry.keySpan.to;
    return { from, to, insert: entry.valueSpans.length > 0 ? values : ` ${values}` };
  }
  const first = block.entries[0];
  const indent = first ? indentAt(text, first.keySpan.from) : '  ';
  const closed = text[block.span.to - 1] === '}';
  const brace = closed ? block.span.to - 1 : block.span.to;
  const lineStart = text.lastIndexOf('\n', brace - 1) + 1;
  if (closed && /^[ \t]*$/.test(text.slice(lineStart, brace))) {
    // The brace has a line of its own: the key goes on a new line just above it.
    return { from: lineStart, to: lineStart, insert: `${keyLine(indent, key, values)}\n` };
  }
  return { from: brace, to: brace, insert: `\n${keyLine(indent, key, values)}\n` };
}

/**
 * The changes that make the text's eye `camera`: `coords` and `rot` rounded (`COORD_DECIMALS`,
 * `ANGLE_DECIMALS`), each written where it takes effect (a later `eye` block overrides an
 * earlier one's keys, so each key's last entry over all `eye` blocks; a key no block has goes
 * into the last one). A scene with no `eye` block gets one at its end.
 */
export function eyeEdits(text: string, ast: SceneAst, camera: Camera): TextEdit[] {
  const values: [string, string][] = [
    ['coords', formatVec3(camera.position, COORD_DECIMALS)],
    ['rot', formatVec3(camera.rotDegrees, ANGLE_DECIMALS)],
  ];
  const eyes = blocksNamed(ast, 'eye');
  if (eyes.length === 0) {
    const lead = text.length === 0 || text.endsWith('\n') ? (text.length === 0 ? '' : '\n') : '\n\n';
    const body = values.map(([key, v]) => `${keyLine('  ', key, v)}\n`).join('');
    return [{ from: text.length, to: text.length, insert: `${lead}eye\n{\n${body}}\n` }];
  }
  const edits: TextEdit[] = [];
  for (const [key, v] of values) {
    const holder = [...eyes].reverse().find((block) => lastEntry(block, key)) ?? eyes[eyes.length - 1];
    edits.push(setKey(text, holder, key, v));
  }
  return mergeInserts(edits);
}

/**
 * Edits in text order; two inserts at one offset become one (both keys missing from a block),
 * as CodeMirror wants changes that do not overlap.
 */
function mergeInserts(edits: TextEdit[]): TextEdit[] {
  const sorted = [...edits].sort((a, b) => a.from - b.from);
  const out: TextEdit[] = [];
  for (const edit of sorted) {
    const last = out[out.length - 1];
    if (last && last.from === edit.from && last.to === last.from && edit.to === edit.from) {
      out[out.length - 1] = { from: last.from, to: last.to, insert: last.insert + edit.insert };
    } else {
      out.push(edit);
    }
  }
  return out;
}

/** The camera the text's eye blocks make (the last valid value of each key, defaults 0 0 0). */
export function cameraOf(ast: SceneAst): Camera {
  let position: Vec3 = [0, 0, 0];
  let rotDegrees: Vec3 = [0, 0, 0];
  for (const block of blocksNamed(ast, 'eye')) {
    for (const entry of block.entries) {
      if (!entry.valid || entry.numbers.length !== 3) continue;
      const v = entry.numbers as unknown as Vec3;
      if (entry.key === 'coords') position = [v[0], v[1], v[2]];
      if (entry.key === 'rot') rotDegrees = [v[0], v[1], v[2]];
    }
  }
  return { position, rotDegrees };
}

/** Applies edits (offsets of `text`, not overlapping) to `text`: for tests and for previews. */
export function applyEdits(text: string, edits: readonly TextEdit[]): string {
  let out = text;
  for (const edit of [...edits].sort((a, b) => b.from - a.from)) out = out.slice(0, edit.from) + edit.insert + out.slice(edit.to);
  return out;
}
