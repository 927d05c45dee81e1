/**
 * Reading a block's keys for the compiler: the value a block (or the last of several merged
 * blocks) gives a key, else the key table's default, without making an entry object per key.
 */

import { EntryFlag, ParsedBlock, keyIdsOf, lastEntry, type Block, type Entry, type KeyId } from './ast.ts';
import { colourByte, readColour } from './read-number.ts';
import { KEYS, keySpec, type BlockName } from './keys.ts';
import type { Rgb, Vec3 } from './scene-graph.ts';

/**
 * Reads keys of one block (or of several merged blocks) with the table's defaults. Parsed blocks
 * are indexed once, in one pass over their entry rows: where each key's last valid entry is, by
 * key id, so every key read after that is a lookup, not a scan. An `Entry` view is made only for
 * `entry`, `numbers` and `word`. (Item blocks, read by the thousand, have `ItemBlockScan`.)
 */
export class BlockReader {
  /** Whether every block is a `ParsedBlock`, read through the index (else through `lastEntry`). */
  private readonly indexed: boolean;
  /** The index, by key id: the block (an index into `blocks`, −1 for none) and the entry index in it of the key's last valid entry. */
  private readonly foundBlock = new Int32Array(KEYS.length).fill(-1);
  private readonly foundEntry = new Int32Array(KEYS.length);
  private readonly keyIds: ReadonlyMap<string, KeyId>;

  constructor(
    private readonly blockName: BlockName,
    private readonly blocks: readonly Block[],
  ) {
    this.keyIds = keyIdsOf(blockName);
    this.indexed = blocks.every((block) => block instanceof ParsedBlock);
    // Later blocks overwrite earlier ones: the last valid entry counts.
    if (this.indexed) for (let b = 0; b < blocks.length; b++) this.indexBlock(blocks[b] as ParsedBlock, b);
  }

  /** Indexes the valid entries of `block`, the reader's `b`-th, later entries over earlier ones. */
  private indexBlock(block: ParsedBlock, b: number): void {
    const { columns, firstEntry, entryCount } = block;
    const { keyId, flags } = columns;
    for (let i = 0; i < entryCount; i++) {
      const id = keyId[firstEntry + i];
      if (id < 0 || (flags[firstEntry + i] & EntryFlag.Valid) === 0) continue;
      this.foundBlock[id] = b;
      this.foundEntry[id] = i;
    }
  }

  /** Whether the blocks give key `id` (a key of this reader's kind of block) a valid value. */
  given(id: KeyId): boolean {
    return this.indexed ? this.foundBlock[id] >= 0 : this.entry(KEYS[id].key) !== undefined;
  }

  /** Value `i` of key `id`: the last valid entry's, else the table's default. */
  valueOf(id: KeyId, i = 0): number {
    if (!this.indexed) return this.numbers(KEYS[id].key)[i];
    if (this.foundBlock[id] < 0) return defaultsOf(id)[i];
    return (this.blocks[this.foundBlock[id]] as ParsedBlock).numberAt(this.foundEntry[id], i);
  }

  entry(key: string): Entry | undefined {
    for (let i = this.blocks.length - 1; i >= 0; i--) {
      const found = lastEntry(this.blocks[i], key);
      if (found) return found;
    }
    return undefined;
  }

  has(key: string): boolean {
    const id = this.keyIds.get(key);
    return id === undefined ? this.entry(key) !== undefined : this.given(id);
  }

  numbers(key: string): readonly number[] {
    const found = this.entry(key);
    return found ? found.numbers : defaultNumbers(this.blockName, key);
  }

  number(key: string): number {
    const id = this.keyIds.get(key);
    return id === undefined ? this.numbers(key)[0] : this.valueOf(id);
  }

  vec3(key: string): Vec3 {
    const id = this.keyIds.get(key);
    if (id === undefined) {
      const [x, y, z] = this.numbers(key);
      return [x, y, z];
    }
    return [this.valueOf(id, 0), this.valueOf(id, 1), this.valueOf(id, 2)];
  }

  /** A colour key as channels in [0, 1]. */
  colour(key: string): Rgb {
    const id = this.keyIds.get(key);
    if (id === undefined) {
      const [r, g, b] = this.numbers(key);
      return [r / 255, g / 255, b / 255];
    }
    return [this.valueOf(id, 0) / 255, this.valueOf(id, 1) / 255, this.valueOf(id, 2) / 255];
  }

  /** A `choice` key's word (the parser accepts only the table's words), or the table's default. */
  word(key: string): string {
    return this.entry(key)?.text ?? keySpec(this.blockName, key)!.defaultText!;
  }

  /** A percentage key as a fraction. */
  fraction(key: string): number {
    return this.number(key) / 100;
  }
}

/** The table's defaults, by key id, as the numbers they would parse to: each worked out once. */
const defaultsById: (readonly number[] | undefined)[] = [];

/** The table's default of key `id`, as the numbers it would parse to. */
export function defaultsOf(id: KeyId): readonly number[] {
  const known = defaultsById[id];
  if (known) return known;
  const spec = KEYS[id];
  const text = spec.defaultText;
  if (text == null) throw new Error(`key ${spec.block}.${spec.key} has no default`);
  const numbers = Object.freeze(spec.kind === 'colour' ? colourChannels(readColour(text, 0, text.length)) : text.split(' ').map(Number));
  defaultsById[id] = numbers;
  return numbers;
}

/** The table's default of `key` in `block`, as the numbers it would parse to. */
function defaultNumbers(block: BlockName, key: string): readonly number[] {
  const id = keyIdsOf(block).get(key);
  if (id === undefined) throw new Error(`key ${block}.${key} has no default`);
  return defaultsOf(id);
}

/** A colour's three bytes, as the parser reads them (`colourByte`). */
const colourChannels = (rgb: number) => [colourByte(rgb, 0), colourByte(rgb, 1), colourByte(rgb, 2)];
