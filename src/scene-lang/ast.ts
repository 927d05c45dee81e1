/**
 * The syntax tree of a `.rt` file: blocks of key/value entries, each with its source range, and
 * values already read into the type the key table gives them. Entries whose values were bad are
 * kept (so the editor can still offer completion there) but marked `valid: false`.
 *
 * The model and the layout are kept apart: `Block` and `Entry` are the convenient objects, while
 * the parser writes entries into `EntryColumns`, typed arrays shared by every block of one parse
 * run, and a `ParsedBlock` hands out `Entry` views of its rows only when asked. Readers in a hot
 * loop ask by key id instead (`keyIdOf`, `ParsedBlock.lastValidIndex`, `ParsedBlock.numberAt`).
 */

import { KEYS, type BlockName, type KeySpec } from './keys.ts';

/** Offsets into the source text: `from` inclusive, `to` exclusive. */
export interface Span {
  readonly from: number;
  readonly to: number;
}

export interface Entry {
  readonly key: string;
  readonly keySpan: Span;
  /** From the key to the end of its last value. */
  readonly span: Span;
  /** The spans of each value token, in order (a path is one value). */
  readonly valueSpans: readonly Span[];
  /** The table entry, or undefined for a key the block does not have. */
  readonly spec: KeySpec | undefined;
  /** True when the values matched the spec; the compiler ignores invalid entries. */
  readonly valid: boolean;
  /** Numeric values: numbers, percentages and degrees as written; a colour as [R, G, B] in 0–255. */
  readonly numbers: readonly number[];
  /** Word or path values (`type`, `tex`). */
  readonly text: string;
}

export interface Block {
  readonly name: BlockName;
  readonly nameSpan: Span;
  /** From the block name to its closing brace (or the end of what was read). */
  readonly span: Span;
  readonly entries: readonly Entry[];
}

export interface SceneAst {
  /**
   * The blocks in text order; those made by the parser are `ParsedBlock`s. Across the parses of
   * a `SceneDocument`, a block that an edit did not touch stays the same object (its offsets
   * move with the text, its entries and values do not change), so per-block work can be cached
   * in a `WeakMap` keyed on the block. A block that was read again is a new object.
   */
  readonly blocks: readonly Block[];
}

/** A key's id: its index in `KEYS`, the one table, so ids are the same in every parse. */
export type KeyId = number;

const keyIdsByBlock = new Map<BlockName, Map<string, KeyId>>();
for (const [id, spec] of KEYS.entries()) {
  let ofBlock = keyIdsByBlock.get(spec.block);
  if (!ofBlock) keyIdsByBlock.set(spec.block, (ofBlock = new Map()));
  ofBlock.set(spec.key, id);
}

const NO_KEY_IDS: ReadonlyMap<string, KeyId> = new Map();

/** The ids of a block's keys by key, for a reader that looks many keys up in one block. */
export function keyIdsOf(block: BlockName): ReadonlyMap<string, KeyId> {
  return keyIdsByBlock.get(block) ?? NO_KEY_IDS;
}

/** The id of `key` in `block`, or −1 when the block has no such key. */
export function keyIdOf(block: BlockName, key: string): KeyId {
  return keyIdsOf(block).get(key) ?? -1;
}

/** What the flags column of an entry holds. */
export const enum EntryFlag {
  Valid = 1,
}

/** An entry row's key id when the block has no such key (its written key is then in `strings`). */
export const UNKNOWN_KEY = -1;

/**
 * The entries of one parse run, one row per entry, in typed arrays that grow by doubling. Offsets
 * are relative to the name of the row's block, so a block keeps its rows when the text before it
 * changes length. Row i's values are value spans [firstValue, +valueCount) and
 * numbers [firstNumber, +numberCount); its text is `strings[textIndex]`.
 */
export class EntryColumns {
  count = 0;
  keyId: Int16Array;
  flags: Uint8Array;
  keyFrom: Int32Array;
  keyTo: Int32Array;
  end: Int32Array;
  firstValue: Int32Array;
  valueCount: Int32Array;
  firstNumber: Int32Array;
  numberCount: Int32Array;
  textIndex: Int32Array;
  /** Value spans, two relative offsets (from, to) per value. */
  valueSpans: Int32Array;
  valueSpanCount = 0;
  numbers: Float64Array;
  numberTotal = 0;
  /** Text values and unknown keys; index 0 is the empty string. */
  readonly strings: string[] = [''];

  constructor(expectedEntries: number) {
    const rows = Math.max(16, expectedEntries | 0);
    this.keyId = new Int16Array(rows);
    this.flags = new Uint8Array(rows);
    this.keyFrom = new Int32Array(rows);
    this.keyTo = new Int32Array(rows);
    this.end = new Int32Array(rows);
    this.firstValue = new Int32Array(rows);
    this.valueCount = new Int32Array(rows);
    this.firstNumber = new Int32Array(rows);
    this.numberCount = new Int32Array(rows);
    this.textIndex = new Int32Array(rows);
    this.valueSpans = new Int32Array(rows * 4);
    this.numbers = new Float64Array(rows * 2);
  }

  /** Columns made elsewhere (another thread's parse, `parse-parts.ts`): `fields` as that parse left them. */
  static restore(fields: EntryColumnsFields): EntryColumns {
    const { strings, ...arrays } = fields;
    const columns = Object.assign(new EntryColumns(0), arrays);
    columns.strings.length = 0;
    for (const text of strings) columns.strings.push(text);
    return columns;
  }

  /** Makes room for one more row. */
  reserveRow(): void {
    if (this.count < this.keyId.length) return;
    const rows = this.keyId.length * 2;
    this.keyId = grow(this.keyId, new Int16Array(rows));
    this.flags = grow(this.flags, new Uint8Array(rows));
    this.keyFrom = grow(this.keyFrom, new Int32Array(rows));
    this.keyTo = grow(this.keyTo, new Int32Array(rows));
    this.end = grow(this.end, new Int32Array(rows));
    this.firstValue = grow(this.firstValue, new Int32Array(rows));
    this.valueCount = grow(this.valueCount, new Int32Array(rows));
    this.firstNumber = grow(this.firstNumber, new Int32Array(rows));
    this.numberCount = grow(this.numberCount, new Int32Array(rows));
    this.textIndex = grow(this.textIndex, new Int32Array(rows));
  }

  pushValueSpan(from: number, to: number): void {
    if (this.valueSpanCount * 2 + 2 > this.valueSpans.length) this.valueSpans = grow(this.valueSpans, new Int32Array(this.valueSpans.length * 2));
    this.valueSpans[this.valueSpanCount * 2] = from;
    this.valueSpans[this.valueSpanCount * 2 + 1] = to;
    this.valueSpanCount++;
  }

  pushNumber(value: number): void {
    if (this.numberTotal === this.numbers.length) this.numbers = grow(this.numbers, new Float64Array(this.numbers.length * 2));
    this.numbers[this.numberTotal++] = value;
  }

  /** Index of a string in `strings` (appended; text values are rare apart from interned words). */
  addString(text: string): number {
    this.strings.push(text);
    return this.strings.length - 1;
  }
}

/** The data of `EntryColumns`, as a message carries it. */
export type EntryColumnsFields = { -readonly [Field in keyof EntryColumns as EntryColumns[Field] extends (...args: never[]) => unknown ? never : Field]: EntryColumns[Field] };

function grow<T extends Int16Array | Uint8Array | Int32Array | Float64Array>(from: T, to: T): T {
  to.set(from as never);
  return to;
}

/**
 * A block as the parser makes it: a view of rows of `EntryColumns` whose offsets are relative to
 * the block's name. A `SceneDocument` keeps a block an edit did not touch, and moves it by
 * changing `from` alone.
 */
export class ParsedBlock implements Block {
  /** The entry views made so far, by index (all of them once `entries` was read). */
  private views: Entry[] | null = null;

  constructor(
    readonly name: BlockName,
    /** Offset of the block name in the current text; every other offset of the block is relative to it. */
    public from: number,
    readonly columns: EntryColumns,
    readonly firstEntry: number,
    readonly entryCount: number,
    /** From the name to the block's end. */
    private readonly length: number,
  ) {}

  get nameSpan(): Span {
    return { from: this.from, to: this.from + this.name.length };
  }

  get span(): Span {
    return { from: this.from, to: this.from + this.length };
  }

  get entries(): readonly Entry[] {
    for (let i = 0; i < this.entryCount; i++) this.entryAt(i);
    return (this.views ??= []);
  }

  /** The `Entry` view of the block's i-th entry: the same object every time it is asked for. */
  entryAt(i: number): Entry {
    const views = (this.views ??= new Array<Entry>(this.entryCount));
    return (views[i] ??= new EntryView(this, this.firstEntry + i));
  }

  /** The block's last valid entry of a key (by id), as an index into the block, or −1. */
  lastValidIndex(keyId: KeyId): number {
    const columns = this.columns;
    for (let i = this.entryCount - 1; i >= 0; i--) {
      const row = this.firstEntry + i;
      if (columns.keyId[row] === keyId && (columns.flags[row] & EntryFlag.Valid) !== 0) return i;
    }
    return -1;
  }

  /** The first number of the block's i-th entry (read from the columns, no view made). */
  numberAt(i: number, valueIndex = 0): number {
    const columns = this.columns;
    return columns.numbers[columns.firstNumber[this.firstEntry + i] + valueIndex];
  }

  /** The text of the block's i-th entry, a known key's (a choice's word, a path; read from the columns, no view made). */
  textAt(i: number): string {
    const columns = this.columns;
    return columns.strings[columns.textIndex[this.firstEntry + i]];
  }

  /** Whether any entry of the block (valid or not) has the key. */
  hasKeyId(keyId: KeyId): boolean {
    const columns = this.columns;
    for (let i = 0; i < this.entryCount; i++) if (columns.keyId[this.firstEntry + i] === keyId) return true;
    return false;
  }
}

/** One row of `EntryColumns` seen as an `Entry`; offsets follow the block's `from`. */
class EntryView implements Entry {
  private numbersRead: readonly number[] | null = null;

  constructor(
    private readonly block: ParsedBlock,
    private readonly row: number,
  ) {}

  get spec(): KeySpec | undefined {
    const id = this.block.columns.keyId[this.row];
    return id === UNKNOWN_KEY ? undefined : KEYS[id];
  }

  get key(): string {
    const columns = this.block.columns;
    const id = columns.keyId[this.row];
    return id === UNKNOWN_KEY ? columns.strings[columns.textIndex[this.row]] : KEYS[id].key;
  }

  get valid(): boolean {
    return (this.block.columns.flags[this.row] & EntryFlag.Valid) !== 0;
  }

  get text(): string {
    const columns = this.block.columns;
    return columns.keyId[this.row] === UNKNOWN_KEY ? '' : columns.strings[columns.textIndex[this.row]];
  }

  get numbers(): readonly number[] {
    if (!this.numbersRead) {
      const columns = this.block.columns;
      const first = columns.firstNumber[this.row];
      const count = columns.numberCount[this.row];
      this.numbersRead = count === 0 ? NO_NUMBERS : Array.from(columns.numbers.subarray(first, first + count));
    }
    return this.numbersRead;
  }

  get keySpan(): Span {
    const columns = this.block.columns;
    const base = this.block.from;
    return { from: base + columns.keyFrom[this.row], to: base + columns.keyTo[this.row] };
  }

  get span(): Span {
    const columns = this.block.columns;
    const base = this.block.from;
    return { from: base + columns.keyFrom[this.row], to: base + columns.end[this.row] };
  }

  get valueSpans(): readonly Span[] {
    const columns = this.block.columns;
    const base = this.block.from;
    const spans: Span[] = [];
    const first = columns.firstValue[this.row];
    for (let i = 0; i < columns.valueCount[this.row]; i++) {
      const at = (first + i) * 2;
      spans.push({ from: base + columns.valueSpans[at], to: base + columns.valueSpans[at + 1] });
    }
    return spans;
  }
}

const NO_NUMBERS: readonly number[] = Object.freeze([]);

/** The last valid entry of `key` in a block: a key given twice takes its last value. */
export function lastEntry(block: Block, key: string): Entry | undefined {
  if (block instanceof ParsedBlock) {
    const index = block.lastValidIndex(keyIdOf(block.name, key));
    return index < 0 ? undefined : block.entryAt(index);
  }
  for (let i = block.entries.length - 1; i >= 0; i--) {
    const entry = block.entries[i];
    if (entry.key === key && entry.valid) return entry;
  }
  return undefined;
}
