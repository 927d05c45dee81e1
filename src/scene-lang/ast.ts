/**
 * The syntax tree of a `.rt` file: blocks of key/value entries, each with its source range, and
 * values already read into the type the key table gives them. Entries whose values were bad are
 * kept (so the editor can still offer completion there) but marked `valid: false`.
 */

import type { BlockName, KeySpec } from './keys.ts';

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
  readonly blocks: readonly Block[];
}

/** The last valid entry of `key` in a block: a key given twice takes its last value. */
export function lastEntry(block: Block, key: string): Entry | undefined {
  for (let i = block.entries.length - 1; i >= 0; i--) {
    const entry = block.entries[i];
    if (entry.key === key && entry.valid) return entry;
  }
  return undefined;
}
