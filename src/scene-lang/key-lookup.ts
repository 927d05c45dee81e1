/**
 * Block names and keys as the parser finds them in the text: from character codes, with no
 * string made per token.
 */

import { keyIdOf } from './ast.ts';
import { BLOCKS, KEYS as KEY_TABLE, keysOf, type BlockName } from './keys.ts';

// Module-level copies of imported bindings that the hot loops read: a per-file TypeScript loader
// (tsx, vitest) turns each read of an import into a getter call.
const KEYS = KEY_TABLE;

/** The block names, in the table's order. */
const BLOCK_NAME_LIST: readonly BlockName[] = BLOCKS.map((block) => block.name);
/** The block names as a message lists them. */
export const BLOCK_NAMES = BLOCK_NAME_LIST.join(', ');

/** The block named by text[from, to), or null. */
export function blockNameAt(text: string, from: number, to: number): BlockName | null {
  for (let i = 0; i < BLOCK_NAME_LIST.length; i++) {
    const name = BLOCK_NAME_LIST[i];
    if (name.length === to - from && text.startsWith(name, from)) return name;
  }
  return null;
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

/** Keys are shorter than this (the longest, `sampling_threshold`, has 18 letters). */
const KEY_SLOT_LENGTHS = 24;
const nextKeyOfSlot = new Int16Array(KEYS.length).fill(-1);
const keySlot = (length: number, first: number) => length * 32 + ((first - 97) & 31);
/** Each block's `KeyLookup`, by block name. */
export const keyLookups = new Map<BlockName, KeyLookup>(
  BLOCKS.map(({ name }) => [
    name,
    { slots: new Int16Array(KEY_SLOT_LENGTHS * 32).fill(-1), required: keysOf(name).filter((spec) => spec.required).map((spec) => keyIdOf(name, spec.key)) },
  ]),
);
for (let id = KEYS.length - 1; id >= 0; id--) {
  const { block, key } = KEYS[id];
  if (key.length >= KEY_SLOT_LENGTHS) throw new Error(`key ${key} is too long for the key lookup`);
  const slots = keyLookups.get(block)!.slots;
  const slot = keySlot(key.length, key.charCodeAt(0));
  nextKeyOfSlot[id] = slots[slot];
  slots[slot] = id;
}

/** The id of the key written at text[from, to) among a block's `slots`, or −1. */
export function keyIdAt(slots: Int16Array, text: string, from: number, to: number): number {
  const length = to - from;
  const first = text.charCodeAt(from);
  if (length >= KEY_SLOT_LENGTHS || first < 97 || first > 122) return -1;
  for (let id = slots[keySlot(length, first)]; id >= 0; id = nextKeyOfSlot[id]) {
    if (text.startsWith(KEYS[id].key, from)) return id;
  }
  return -1;
}
