/**
 * A big scene's first parse on two threads: blocks are independent once their bounds are found,
 * so another thread reads the text from a cut in its middle (`readPart`) while this one reads up
 * to the cut; `joinParts` then takes the other thread's segments from the first clean line start
 * where both readings agree. That is `reparse`'s rule for keeping the segments after an edit: from
 * a line start where no block is open or pending, a segment's blocks and problems depend on its
 * own text only, so the joined parse equals `parse(text)` in every block, entry and diagnostic.
 * Where the readings never agree (a cut inside a block that never closes), this thread reads on
 * to the end, which is the plain parse.
 */

import { EntryColumns, ParsedBlock, type EntryColumnsFields } from './ast.ts';
import { BLOCKS, MAX_SCENE_LENGTH, type BlockName } from './keys.ts';
import { SegmentReader, expectedEntries, parse } from './parse.ts';
import { SceneParse, SegmentTable, type ParseResult, type SegmentProblems } from './scene-parse.ts';

/** Texts shorter than this are parsed on one thread: the message and the join would cost more. */
export const PARSE_IN_PARTS_FROM = 1_000_000;

const BLOCK_NAME_LIST: readonly BlockName[] = BLOCKS.map((block) => block.name);

/** What another thread read of a text from `from` to its end, as one message carries it (its arrays transferable). */
export interface ParsedPart {
  readonly from: number;
  readonly textLength: number;
  readonly segments: {
    readonly count: number;
    readonly starts: Int32Array;
    readonly lengths: Int32Array;
    readonly blockCounts: Int32Array;
    readonly endsAtLineStart: Uint8Array;
    readonly problems: [number, SegmentProblems][];
  };
  /** Per block: its name (index into the block table), offset, first entry row, entry count and length. */
  readonly blocks: { readonly count: number; readonly names: Uint8Array; readonly froms: Int32Array; readonly firstEntries: Int32Array; readonly entryCounts: Int32Array; readonly lengths: Int32Array };
  readonly columns: EntryColumnsFields;
}

/**
 * Where to cut `text` for a parse in two parts: the line start after the first line at or past
 * its middle that starts with `}` (a block's end, where the readings agree at once), or −1 when
 * the text is shorter than `shortest` or has no such line.
 */
export function partCut(text: string, shortest = PARSE_IN_PARTS_FROM): number {
  if (text.length < shortest || text.length > MAX_SCENE_LENGTH) return -1;
  const close = text.indexOf('\n}', text.length >> 1);
  if (close < 0) return -1;
  const lineEnd = text.indexOf('\n', close + 2);
  return lineEnd < 0 ? -1 : lineEnd + 1;
}

/** Reads `text` from `from` (a line start) to its end: the other thread's half. */
export function readPart(text: string, from: number): ParsedPart {
  const reader = new SegmentReader(text, from, expectedEntries(text.length - from));
  reader.read(null);
  const { segments, blocks } = reader;
  const rows = segments.count;
  const names = new Uint8Array(blocks.length);
  const froms = new Int32Array(blocks.length);
  const firstEntries = new Int32Array(blocks.length);
  const entryCounts = new Int32Array(blocks.length);
  const lengths = new Int32Array(blocks.length);
  for (let i = 0; i < blocks.length; i++) {
    const block = blocks[i];
    names[i] = BLOCK_NAME_LIST.indexOf(block.name);
    froms[i] = block.from;
    firstEntries[i] = block.firstEntry;
    entryCounts[i] = block.entryCount;
    lengths[i] = block.span.to - block.from;
  }
  const columns = blocks.length > 0 ? blocks[0].columns : new EntryColumns(0);
  const { count, keyId, flags, keyFrom, keyTo, end, firstValue, valueCount, firstNumber, numberCount, textIndex, valueSpans, valueSpanCount, numbers, numberTotal, strings } = columns;
  return {
    from,
    textLength: text.length,
    segments: {
      count: rows,
      starts: segments.starts.slice(0, rows),
      lengths: segments.lengths.slice(0, rows),
      blockCounts: segments.blockCounts.slice(0, rows),
      endsAtLineStart: segments.endsAtLineStart.slice(0, rows),
      problems: [...segments.problems],
    },
    blocks: { count: blocks.length, names, froms, firstEntries, entryCounts, lengths },
    columns: { count, keyId, flags, keyFrom, keyTo, end, firstValue, valueCount, firstNumber, numberCount, textIndex, valueSpans, valueSpanCount, numbers, numberTotal, strings },
  };
}

/** The buffers of a part, to transfer rather than copy. */
export function partBuffers(part: ParsedPart): ArrayBuffer[] {
  const { segments: s, blocks: b, columns: c } = part;
  const arrays: ArrayBufferView[] = [s.starts, s.lengths, s.blockCounts, s.endsAtLineStart, b.names, b.froms, b.firstEntries, b.entryCounts, b.lengths];
  arrays.push(c.keyId, c.flags, c.keyFrom, c.keyTo, c.end, c.firstValue, c.valueCount, c.firstNumber, c.numberCount, c.textIndex, c.valueSpans, c.numbers);
  return [...new Set(arrays.map((array) => array.buffer as ArrayBuffer))];
}

/** This thread's reading up to the cut, made while the other thread reads the rest. */
export interface PartHead {
  readonly reader: SegmentReader;
  /** The clean line start at or past the cut where it stopped, or −1 when it read to the end. */
  readonly stoppedAt: number;
}

/** Reads `text` from its start up to the first clean line start at or past `cut`. */
export function readHead(text: string, cut: number): PartHead {
  const reader = new SegmentReader(text, 0, expectedEntries(cut));
  let stoppedAt = -1;
  const stopAt = (offset: number) => {
    if (offset < cut) return false;
    stoppedAt = offset;
    return true;
  };
  reader.read(stopAt);
  return { reader, stoppedAt };
}

/**
 * The parse of `text` from `head` and the other thread's `part` of the same text (null when that
 * thread failed): equal to `parse(text)`.
 */
export function joinParts(text: string, head: PartHead, part: ParsedPart | null): ParseResult {
  if (text.length > MAX_SCENE_LENGTH) return parse(text);
  const { reader } = head;
  const segments = reader.segments;
  const blocks = reader.blocks;
  if (head.stoppedAt < 0) return new SceneParse(text, segments, blocks, null);
  let keptFrom = -1;
  let rest: SegmentReader | null = null;
  if (part && part.textLength === text.length) {
    // The part's segments from the first of its starts where this thread's reading is clean too.
    const starts = part.segments.starts;
    let row = 0;
    const stopAt = (offset: number) => {
      while (row < part.segments.count && starts[row] < offset) row++;
      return row < part.segments.count && starts[row] === offset;
    };
    if (stopAt(head.stoppedAt)) keptFrom = row;
    else {
      rest = new SegmentReader(text, head.stoppedAt, 64);
      if (rest.read(stopAt)) keptFrom = row;
    }
  } else {
    rest = new SegmentReader(text, head.stoppedAt, expectedEntries(text.length - head.stoppedAt));
    rest.read(null);
  }
  if (rest) {
    segments.replaceRows(segments.count, segments.count, rest.segments, 0);
    for (const block of rest.blocks) blocks.push(block);
  }
  if (keptFrom >= 0) appendPart(segments, blocks, part!, keptFrom);
  return new SceneParse(text, segments, blocks, null);
}

/** Appends the part's segments from row `fromRow` on, and their blocks. */
function appendPart(segments: SegmentTable, blocks: ParsedBlock[], part: ParsedPart, fromRow: number): void {
  const source = part.segments;
  const table = new SegmentTable(source.count - fromRow);
  let firstBlock = 0;
  for (let row = 0; row < fromRow; row++) firstBlock += source.blockCounts[row];
  const problems = new Map(source.problems);
  for (let row = fromRow; row < source.count; row++) {
    table.push(source.starts[row], source.lengths[row], source.blockCounts[row], source.endsAtLineStart[row] === 1, problems.get(row));
  }
  segments.replaceRows(segments.count, segments.count, table, 0);
  const columns = EntryColumns.restore(part.columns);
  const b = part.blocks;
  for (let i = firstBlock; i < b.count; i++) {
    blocks.push(new ParsedBlock(BLOCK_NAME_LIST[b.names[i]], b.froms[i], columns, b.firstEntries[i], b.entryCounts[i], b.lengths[i]));
  }
}
