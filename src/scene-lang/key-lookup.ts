/**
 * Block names and keys as the parser finds them in the text: from the codes of a line's tokens
 * (`LineTokens`), with no string made per token.
 */

import { keyIdOf } from './ast.ts';
import { BLOCKS, KEYS as KEY_TABLE, keysOf, type BlockName } from './keys.ts';
import type { LineTokens } from './line-tokens.ts';

// Module-level copies of imported bindings that the hot loops read: a per-file TypeScript loader
// (tsx, vitest) turns each read of an import into a getter call.
const KEYS = KEY_TABLE;

/** The block names, in the table's order. */
const BLOCK_NAME_LIST: readonly BlockName[] = BLOCKS.map((block) => block.name);
/** The block names as a message lists them. */
export const BLOCK_NAMES = BLOCK_NAME_LIST.join(', ');

/** Words' letters as character codes, one after another, for comparing with a line's codes: `text.startsWith` is a call per comparison. */
class WordCodes {
  readonly codes: Uint8Array;
  readonly starts: Int32Array;

  constructor(words: readonly string[]) {
    this.starts = new Int32Array(words.length + 1);
    for (let i = 0; i < words.length; i++) this.starts[i + 1] = this.starts[i] + words[i].length;
    this.codes = new Uint8Array(this.starts[words.length]);
    for (let i = 0; i < words.length; i++) for (let c = 0; c < words[i].length; c++) this.codes[this.starts[i] + c] = words[i].charCodeAt(c);
  }

  /** Whether word `index` is token `token` of `line`. */
  isAt(index: number, line: LineTokens, token: number): boolean {
    const start = this.starts[index];
    const from = line.starts[token] - line.source.from;
    const length = line.ends[token] - line.starts[token];
    if (this.starts[index + 1] - start !== length) return false;
    const words = this.codes;
    const codes = line.source.codes;
    for (let i = 0; i < length; i++) if (codes[from + i] !== words[start + i]) return false;
    return true;
  }
}

/** Keys and block names are shorter than this (the longest, `sampling_threshold`, has 18 letters). */
const SLOT_LENGTHS = 24;
/** Words are looked up by their length and first letter, their slot. */
const slotOf = (length: number, first: number) => length * 32 + ((first - 97) & 31);
/** The slot of token `token` of `line`, or −1 when it cannot be a key or a block name (too long, or not starting with a lower-case letter). */
function tokenSlot(line: LineTokens, token: number): number {
  const length = line.ends[token] - line.starts[token];
  const first = line.source.codes[line.starts[token] - line.source.from];
  return length >= SLOT_LENGTHS || first < 97 || first > 122 ? -1 : slotOf(length, first);
}

const BLOCK_NAME_CODES = new WordCodes(BLOCK_NAME_LIST);
/** The block name of each slot (index into the list), or −1: no two names share one. */
const BLOCK_OF_SLOT = new Int8Array(SLOT_LENGTHS * 32).fill(-1);
for (const [index, name] of BLOCK_NAME_LIST.entries()) {
  const slot = slotOf(name.length, name.charCodeAt(0));
  if (BLOCK_OF_SLOT[slot] >= 0) throw new Error(`block names ${name} and ${BLOCK_NAME_LIST[BLOCK_OF_SLOT[slot]]} share a slot of the name lookup`);
  BLOCK_OF_SLOT[slot] = index;
}

/** The block named by token `token` of `line`, or null. */
export function blockNameAt(line: LineTokens, token: number): BlockName | null {
  const slot = tokenSlot(line, token);
  const index = slot < 0 ? -1 : BLOCK_OF_SLOT[slot];
  return index >= 0 && BLOCK_NAME_CODES.isAt(index, line, token) ? BLOCK_NAME_LIST[index] : null;
}

/**
 * What the parser looks up per block name, found once when a block opens: its keys by (length,
 * first letter), for lookup from character codes with no string made (`keyIdAt`), and the ids of
 * its required keys.
 */
export interface KeyLookup {
  /** The first key id of each (length, first letter) slot, or −1; further ones chain through `nextKeyOfSlot`. */
  readonly slots: Int16Array;
  readonly required: readonly number[];
}

/** Words of `choice` keys, interned: every `EntryColumns` starts its strings with them, after the empty string. */
export const CHOICE_WORDS: readonly string[] = [...new Set(KEYS.flatMap((spec) => spec.choices ?? []))];
const CHOICE_CODES = new WordCodes(CHOICE_WORDS);
/** A choice key's words as indices into `CHOICE_WORDS`, by key id. */
const KEY_CHOICES: readonly (readonly number[])[] = KEYS.map((spec) => (spec.choices ?? []).map((word) => CHOICE_WORDS.indexOf(word)));

/** The index in `CHOICE_WORDS` of the word of choice key `keyId` that is token `token` of `line`, or −1. */
export function choiceAt(keyId: number, line: LineTokens, token: number): number {
  const choices = KEY_CHOICES[keyId];
  for (let c = 0; c < choices.length; c++) if (CHOICE_CODES.isAt(choices[c], line, token)) return choices[c];
  return -1;
}

const KEY_CODES = new WordCodes(KEYS.map((spec) => spec.key));
const nextKeyOfSlot = new Int16Array(KEYS.length).fill(-1);
/** Each block's `KeyLookup`, by block name. */
export const keyLookups = new Map<BlockName, KeyLookup>(
  BLOCKS.map(({ name }) => [
    name,
    { slots: new Int16Array(SLOT_LENGTHS * 32).fill(-1), required: keysOf(name).filter((spec) => spec.required).map((spec) => keyIdOf(name, spec.key)) },
  ]),
);
for (let id = KEYS.length - 1; id >= 0; id--) {
  const { block, key } = KEYS[id];
  if (key.length >= SLOT_LENGTHS) throw new Error(`key ${key} is too long for the key lookup`);
  const slots = keyLookups.get(block)!.slots;
  const slot = slotOf(key.length, key.charCodeAt(0));
  nextKeyOfSlot[id] = slots[slot];
  slots[slot] = id;
}

/** The id of the key that is token `token` of `line` among a block's `slots`, or −1. */
export function keyIdAt(slots: Int16Array, line: LineTokens, token: number): number {
  const slot = tokenSlot(line, token);
  if (slot < 0) return -1;
  for (let id = slots[slot]; id >= 0; id = nextKeyOfSlot[id]) {
    if (KEY_CODES.isAt(id, line, token)) return id;
  }
  return -1;
}
