/**
 * Reading a block's keys for the compiler: the value a block (or the last of several merged
 * blocks) gives a key, else the key table's default, without making an entry object per key.
 */

import { ParsedBlock, keyIdsOf, lastEntry, type Block, type Entry, type KeyId } from './ast.ts';
import { colourByte, readColour } from './read-number.ts';
import { keySpec, type BlockName } from './keys.ts';
import type { Rgb, Vec3 } from './scene-graph.ts';

/**
 * Reads keys of one block (or of several merged blocks) with the table's defaults. Parsed blocks
 * are read by key id straight from their entry columns; an `Entry` view is made only for `entry`
 * and `numbers`.
 */
export class BlockReader {
  /** Where the last `find` found its key: a block of `blocks` and an entry index in it. */
  private foundBlock: ParsedBlock | null = null;
  private foundIndex = -1;
  /**
   * The key the last `find` looked up and its answer: `has` and then `number` of one key look it
   * up once (the blocks do not change while they are read).
   */
  private foundKey: string | null = null;
  private foundAnswer = false;
  private readonly keyIds: ReadonlyMap<string, KeyId>;

  constructor(
    private readonly blockName: BlockName,
    private readonly blocks: readonly Block[],
  ) {
    this.keyIds = keyIdsOf(blockName);
  }

  entry(key: string): Entry | undefined {
    for (let i = this.blocks.length - 1; i >= 0; i--) {
      const found = lastEntry(this.blocks[i], key);
      if (found) return found;
    }
    return undefined;
  }

  has(key: string): boolean {
    return this.find(key) ? this.foundIndex >= 0 : this.entry(key) !== undefined;
  }

  numbers(key: string): readonly number[] {
    const found = this.entry(key);
    return found ? found.numbers : defaultNumbers(this.blockName, key);
  }

  number(key: string): number {
    return this.find(key) ? this.foundNumber(key, 0) : this.numbers(key)[0];
  }

  vec3(key: string): Vec3 {
    if (!this.find(key)) {
      const [x, y, z] = this.numbers(key);
      return [x, y, z];
    }
    return [this.foundNumber(key, 0), this.foundNumber(key, 1), this.foundNumber(key, 2)];
  }

  /** A colour key as channels in [0, 1]. */
  colour(key: string): Rgb {
    if (!this.find(key)) {
      const [r, g, b] = this.numbers(key);
      return [r / 255, g / 255, b / 255];
    }
    return [this.foundNumber(key, 0) / 255, this.foundNumber(key, 1) / 255, this.foundNumber(key, 2) / 255];
  }

  /** A `choice` key's word (the parser accepts only the table's words), or the table's default. */
  word(key: string): string {
    return this.entry(key)?.text ?? keySpec(this.blockName, key)!.defaultText!;
  }

  /** A percentage key as a fraction. */
  fraction(key: string): number {
    return this.number(key) / 100;
  }

  /** Value `i` of the key the last `find` looked up (its default when no block gives it), read without making an entry. */
  private foundNumber(key: string, i: number): number {
    return this.foundIndex >= 0 ? this.foundBlock!.numberAt(this.foundIndex, i) : defaultNumbers(this.blockName, key)[i];
  }

  /**
   * Looks `key` up by id in the parsed blocks, last block first, into `foundBlock`/`foundIndex`
   * (index −1: no block gives it). False when some block is not a `ParsedBlock`.
   */
  private find(key: string): boolean {
    if (key === this.foundKey) return this.foundAnswer;
    this.foundKey = key;
    this.foundAnswer = this.search(this.keyIds.get(key) ?? -1);
    return this.foundAnswer;
  }

  private search(keyId: KeyId): boolean {
    this.foundBlock = null;
    this.foundIndex = -1;
    for (let i = this.blocks.length - 1; i >= 0; i--) {
      const block = this.blocks[i];
      if (!(block instanceof ParsedBlock)) return false;
      const index = block.lastValidIndex(keyId);
      if (index >= 0) {
        this.foundBlock = block;
        this.foundIndex = index;
        return true;
      }
    }
    return true;
  }
}

const defaults = new Map<BlockName, Map<string, readonly number[]>>();

/** The table's default of a key, as the numbers it would parse to (read once per key). */
function defaultNumbers(block: BlockName, key: string): readonly number[] {
  let ofBlock = defaults.get(block);
  if (!ofBlock) defaults.set(block, (ofBlock = new Map()));
  let numbers = ofBlock.get(key);
  if (!numbers) {
    const spec = keySpec(block, key);
    const text = spec?.defaultText;
    if (text == null) throw new Error(`key ${block}.${key} has no default`);
    numbers = Object.freeze(spec?.kind === 'colour' ? colourChannels(readColour(text, 0, text.length)) : text.split(' ').map(Number));
    ofBlock.set(key, numbers);
  }
  return numbers;
}

/** A colour's three bytes, as the parser reads them (`colourByte`). */
const colourChannels = (rgb: number) => [colourByte(rgb, 0), colourByte(rgb, 1), colourByte(rgb, 2)];
