/**
 * The `.rt` parser. It never throws on any input: it returns the blocks it could read and a
 * diagnostic for everything it could not, then carries on with the next line, so one typo never
 * hides the rest of the file.
 *
 * It reads the text in segments: from a line start where no block is open or pending to the next
 * such line start. A segment's blocks and problems depend on its own text only, so `reparse` can
 * read again just the segments an edit touched and keep the others (see `document.ts`). Entries
 * go into typed-array columns (`EntryColumns`), not an object each.
 *
 * Beside it: `line-tokens.ts` cuts a line into tokens, from the text as one byte per character
 * (`text-codes.ts`), which `key-lookup.ts` finds block names and keys in and `read-number.ts` reads
 * values from, `scene-parse.ts` holds what a parse keeps (its segments and their
 * problems) and `reparse.ts` reads again only what an edit touched.
 */

import { EntryColumns, EntryFlag, ParsedBlock, UNKNOWN_KEY } from './ast.ts';
import type { Severity } from './diagnostics.ts';
import * as readNumber from './read-number.ts';
import { KEYS as KEY_TABLE, MAX_SCENE_LENGTH, describeExpected, keySpec, type BlockName, type KeySpec } from './keys.ts';
import * as keyLookup from './key-lookup.ts';
import type { KeyLookup } from './key-lookup.ts';
import { LineTokens } from './line-tokens.ts';
import { HASH_COLOUR } from './value-words.ts';
import { nearestKey } from './key-suggestion.ts';
import { SceneParse, SegmentTable, type ParseResult, type SegmentProblems } from './scene-parse.ts';

// Module-level copies of imported bindings that the hot loops read: a per-file TypeScript loader
// (tsx, vitest) turns each read of an import into a getter call.
const KEYS = KEY_TABLE;
const VALID = EntryFlag.Valid;
const UNKNOWN = UNKNOWN_KEY;
const scanDecimalCodes = readNumber.scanDecimalCodes;
const decimalRead = readNumber.decimalRead;
const readColourCodes = readNumber.readColourCodes;
const colourByte = readNumber.colourByte;
const keyIdAt = keyLookup.keyIdAt;
const blockNameAt = keyLookup.blockNameAt;
const keyLookups = keyLookup.keyLookups;
const BLOCK_NAMES = keyLookup.BLOCK_NAMES;
const CHOICE_WORDS = keyLookup.CHOICE_WORDS;
const choiceAt = keyLookup.choiceAt;

const OPEN = 123;
const CLOSE = 125;

const quote = (text: string) => JSON.stringify(text.length > 40 ? `${text.slice(0, 40)}…` : text);

/** How a key's values are read, as the hot loop tells them apart. */
const enum Reading {
  /** Numbers, percentages and degrees. */
  Decimal,
  Whole,
  Flag,
  Colour,
  Path,
  Choice,
}

const readingOf = (spec: KeySpec): Reading =>
  spec.kind === 'integer' ? Reading.Whole
    : spec.kind === 'flag' ? Reading.Flag
      : spec.kind === 'colour' ? Reading.Colour
        : spec.kind === 'path' ? Reading.Path
          : spec.kind === 'choice' ? Reading.Choice
            : Reading.Decimal;

// The facts of the key table that every entry reads, by key id, in typed arrays: the specs
// themselves differ in shape by their optional fields, which makes reading them slow in a hot loop.
const KEY_READING = Uint8Array.from(KEYS, readingOf);
const KEY_MIN_VALUES = Uint8Array.from(KEYS, (spec) => spec.minValues);
const KEY_MAX_VALUES = Uint8Array.from(KEYS, (spec) => spec.maxValues);
const KEY_LOWEST = Float64Array.from(KEYS, (spec) => spec.min ?? -Infinity);
const KEY_HIGHEST = Float64Array.from(KEYS, (spec) => spec.max ?? Infinity);

/** `radius expects 1 number`: the start of most value messages (made only for a message). */
const expects = (spec: KeySpec) => `${spec.key} expects ${describeExpected(spec)}`;

/**
 * The message for a key with no value, whose name ends at `keyTo` of `text`. A value written
 * after a `#` is a comment, which is why nothing was read: `color #E0322C` is said to be that,
 * since a web colour's `#` is the likeliest slip of all (made only for a message).
 */
function nothingMessage(spec: KeySpec, text: string, keyTo: number): string {
  let at = keyTo;
  while (text[at] === ' ' || text[at] === '\t') at++;
  if (text[at] !== '#') return `${expects(spec)}, got nothing`;
  if (spec.kind === 'colour') {
    const written = HASH_COLOUR.exec(text.slice(at, at + 8));
    return `\`#\` starts a comment: write colours without it${written ? ` (${spec.key} ${written[1]})` : ''}; ${expects(spec)}`;
  }
  return `${expects(spec)}, got nothing: \`#\` starts a comment, so what follows it on the line is not read`;
}

/**
 * Reads segments of one text from a clean line start, into one set of entry columns. `stopAt`
 * says, at each clean line start, whether the rest is already known (`reparse` splices it in).
 */
export class SegmentReader {
  readonly segments: SegmentTable;
  readonly blocks: ParsedBlock[] = [];
  private readonly line: LineTokens;
  private readonly columns: EntryColumns;
  /** The segment being read: its start, its blocks so far and its problems. */
  private segmentStart: number;
  private segmentBlocks = 0;
  private segmentProblems: SegmentProblems | undefined = undefined;

  /** A block name read and waiting for its `{` (from, or −1), its end and the block it names (null for none). */
  private pendingFrom = -1;
  private pendingTo = -1;
  private pendingName: BlockName | null = null;
  private open = false;
  /** The open block's name, or null for an unknown block (read to its brace, its keys unchecked). */
  private openName: BlockName | null = null;
  /** The open block's key lookup (null for an unknown block). */
  private openKeys: KeyLookup | null = null;
  private openFrom = 0;
  private openTo = 0;
  private openFirstEntry = 0;
  /** The start of the line where a second entry was last reported, so a one-line block gets one error. */
  private secondEntryReportedOn = -1;

  constructor(
    private readonly text: string,
    from: number,
    expectedEntries: number,
  ) {
    this.line = new LineTokens(text);
    this.columns = new EntryColumns(expectedEntries);
    this.columns.strings.push(...CHOICE_WORDS);
    this.segments = new SegmentTable(expectedEntries >> 2);
    this.segmentStart = from;
  }

  /** Reads from the reader's start to the end, or to the first clean line start `stopAt` accepts; returns whether it stopped there. */
  read(stopAt: ((offset: number) => boolean) | null): boolean {
    const text = this.text;
    let lineStart = this.segmentStart;
    while (lineStart <= text.length) {
      if (stopAt && !this.open && this.pendingFrom < 0 && stopAt(lineStart)) {
        this.endSegment(lineStart, true);
        return true;
      }
      const thisLine = lineStart;
      lineStart = this.line.read(lineStart);
      this.readLine(thisLine);
      if (!this.open && this.pendingFrom < 0 && this.line.count > 0 && lineStart <= text.length) this.endSegment(lineStart, true);
    }
    this.finish();
    return false;
  }

  private endSegment(at: number, atLineStart: boolean): void {
    const length = at - this.segmentStart;
    if (length > 0 || this.segmentBlocks > 0 || this.segmentProblems) {
      this.segments.push(this.segmentStart, length, this.segmentBlocks, atLineStart, this.segmentProblems);
    }
    this.segmentStart = at;
    this.segmentBlocks = 0;
    this.segmentProblems = undefined;
  }

  private finish(): void {
    const text = this.text;
    if (this.pendingFrom >= 0) {
      this.error(this.pendingFrom, this.pendingTo, `expected "{" after block name ${quote(text.slice(this.pendingFrom, this.pendingTo))}`);
    }
    if (this.open) {
      this.error(this.openFrom, this.openTo, `block ${quote(text.slice(this.openFrom, this.openTo))} is never closed; add "}" at its end`);
      this.closeBlock(text.length);
    }
    this.endSegment(text.length, false);
  }

  /** Keeps a problem of the segment being read (offsets absolute; kept relative to the segment). */
  private hold(kind: keyof SegmentProblems, severity: Severity, from: number, to: number, message: string, lineOf = -1, messageEnd = ''): void {
    const base = this.segmentStart;
    const problems = (this.segmentProblems ??= { found: null, missingKeys: null, repeatedKeys: null });
    (problems[kind] ??= []).push({ severity, from: from - base, to: to - base, message, lineOf: lineOf < 0 ? -1 : lineOf - base, messageEnd });
  }

  private error(from: number, to: number, message: string, lineOf = -1, messageEnd = ''): void {
    this.hold('found', 'error', from, to, message, lineOf, messageEnd);
  }

  private warning(from: number, to: number, message: string): void {
    this.hold('found', 'warning', from, to, message);
  }

  private startBlock(from: number, to: number, name: BlockName | null): void {
    if (!name) {
      this.error(from, to, `unknown block ${quote(this.text.slice(from, to))}; expected one of ${BLOCK_NAMES}`);
    }
    // An unknown block is still read to its brace so that its keys do not raise more errors.
    this.open = true;
    this.openName = name;
    this.openKeys = name ? keyLookups.get(name)! : null;
    this.openFrom = from;
    this.openTo = to;
    this.openFirstEntry = this.columns.count;
  }

  private closeBlock(to: number): void {
    const name = this.openName;
    this.open = false;
    this.openName = null;
    if (!name) return;
    const block = new ParsedBlock(
      name,
      this.openFrom,
      this.columns,
      this.openFirstEntry,
      this.columns.count - this.openFirstEntry,
      to - this.openFrom,
    );
    this.blocks.push(block);
    this.segmentBlocks++;
    this.checkRequiredKeys(block);
    this.checkRepeatedKeys(block);
  }

  private checkRequiredKeys(block: ParsedBlock): void {
    for (const id of this.openKeys!.required) {
      if (block.hasKeyId(id)) continue;
      const spec = KEYS[id];
      this.hold(
        'missingKeys',
        'error',
        this.openFrom,
        this.openTo,
        `${block.name} has no ${spec.key}; expected ${spec.key} ${describeExpected(spec)}`,
      );
    }
  }

  /**
   * A key given twice in a block: legal (the last counts, and the corpus relies on it), but worth a
   * warning where it is overridden. Blocks hold a handful of entries, so each is compared with the
   * later ones rather than indexed.
   */
  private checkRepeatedKeys(block: ParsedBlock): void {
    const columns = this.columns;
    const first = block.firstEntry;
    const base = block.from;
    for (let i = block.entryCount - 1; i >= 0; i--) {
      const row = first + i;
      const id = columns.keyId[row];
      if ((columns.flags[row] & VALID) === 0 || id === UNKNOWN) continue;
      // The one that counts: the last valid entry of the key, when it comes after this one.
      for (let j = block.entryCount - 1; j > i; j--) {
        const counting = first + j;
        if (columns.keyId[counting] !== id || (columns.flags[counting] & VALID) === 0) continue;
        this.hold(
          'repeatedKeys',
          'warning',
          base + columns.keyFrom[row],
          base + columns.keyTo[row],
          `${KEYS[id].key} is given again on line `,
          base + columns.keyFrom[counting],
          '; the last one counts',
        );
        break;
      }
    }
  }

  private readLine(thisLine: number): void {
    const line = this.line;
    const text = this.text;
    const count = line.count;
    let index = 0;
    while (index < count) {
      const brace = line.braces[index];
      if (!this.open) {
        if (this.pendingFrom >= 0) {
          const from = this.pendingFrom;
          const to = this.pendingTo;
          this.pendingFrom = -1;
          this.startBlock(from, to, this.pendingName);
          if (brace === OPEN) {
            index++;
            continue;
          }
          // Read on as if the brace were there: one error, not one per key below.
          this.error(from, to, `expected "{" after block name ${quote(text.slice(from, to))}`);
          continue;
        }
        if (brace === OPEN) {
          this.error(line.starts[index], line.ends[index], `"{" without a block name; expected one of ${BLOCK_NAMES} before it`);
          this.open = true;
          this.openName = null;
          this.openKeys = null;
          this.openFrom = line.starts[index];
          this.openTo = line.ends[index];
          index++;
          continue;
        }
        if (brace === CLOSE) {
          this.error(line.starts[index], line.ends[index], 'unmatched "}": no block is open here');
          index++;
          continue;
        }
        const name = blockNameAt(line, index);
        if (name || (index + 1 < count && line.braces[index + 1] === OPEN)) {
          // A block name, or an unknown one directly before its brace (startBlock reports it).
          this.pendingName = name;
          this.pendingFrom = line.starts[index];
          this.pendingTo = line.ends[index];
          index++;
          continue;
        }
        this.error(line.starts[index], line.contentEnd, `expected a block name (${BLOCK_NAMES}), got ${quote(line.word(index))}`);
        break; // the rest of the line is part of the same mistake
      }
      // Inside a block.
      if (brace === CLOSE) {
        this.closeBlock(line.ends[index]);
        index++;
        continue;
      }
      const blockName = this.openName;
      if (brace === OPEN) {
        this.error(line.starts[index], line.ends[index], `unexpected "{" inside ${blockName ?? 'a'} block; is a "}" missing above?`);
        index++;
        continue;
      }
      const keyFrom = line.starts[index];
      const keyTo = line.ends[index];
      // A block name followed by "{" inside a block means the previous block lost its "}".
      const nextName = index + 1 < count && line.braces[index + 1] === OPEN ? blockNameAt(line, index) : null;
      if (nextName) {
        this.error(
          this.openFrom,
          this.openTo,
          `block ${quote(text.slice(this.openFrom, this.openTo))} is not closed before the next block at line `,
          keyFrom,
          '; add "}"',
        );
        this.closeBlock(keyFrom);
        this.startBlock(keyFrom, keyTo, nextName);
        index += 2;
        continue;
      }
      // key value value … up to the end of the line or a "}".
      let end = index + 1;
      while (end < count && line.braces[end] === 0) end++;
      const keyId = this.openKeys ? keyIdAt(this.openKeys.slots, line, index) : -1;
      const spec = keyId >= 0 ? KEYS[keyId] : undefined;
      // A key of this block among the values is a second entry on the line (`item { type sphere
      // radius 3 }`): one error, and the entry is read as if it had its own line.
      if (blockName && !(keyId >= 0 && KEY_READING[keyId] === Reading.Path)) {
        const split = secondKeyAt(line, this.openKeys!.slots, index + 2, end);
        if (split >= 0) {
          if (this.secondEntryReportedOn !== thisLine) {
            this.secondEntryReportedOn = thisLine;
            this.error(
              line.starts[split],
              line.ends[split],
              `${quote(line.word(split))} starts a second entry on the line of ${quote(text.slice(keyFrom, keyTo))}; each key and its values go on a line of their own`,
            );
          }
          end = split;
        }
      }
      if (blockName) this.readEntry(blockName, spec, keyId, index, end);
      index = end;
    }
  }

  /** Reads the entry of the key at token `keyIndex`, values up to token `end`, into a new row. */
  private readEntry(blockName: BlockName, spec: KeySpec | undefined, keyId: number, keyIndex: number, end: number): void {
    const line = this.line;
    const text = this.text;
    const columns = this.columns;
    const base = this.openFrom;
    const count = line.count;
    const keyFrom = line.starts[keyIndex];
    const keyTo = line.ends[keyIndex];
    const valueCount = end - keyIndex - 1;
    const valueEnd = end < count ? line.starts[end] : line.contentEnd;
    const trimmedEnd = valueCount > 0 ? Math.max(line.ends[end - 1], Math.min(valueEnd, line.contentEnd)) : keyTo;
    columns.reserveRow();
    const row = columns.count++;
    columns.keyFrom[row] = keyFrom - base;
    columns.keyTo[row] = keyTo - base;
    columns.firstNumber[row] = columns.numberTotal;
    columns.numberCount[row] = 0;
    columns.firstValue[row] = columns.valueSpanCount;
    if (!spec) {
      const key = text.slice(keyFrom, keyTo);
      const known = key !== key.toLowerCase() && keySpec(blockName, key.toLowerCase());
      const near = known || (blockName === 'group' && key === 'group_id') ? null : nearestKey(blockName, key.toLowerCase());
      this.warning(
        keyFrom,
        keyTo,
        known
          ? `unknown key ${quote(key)} in ${blockName}: keys are lower case (did you mean "${key.toLowerCase()}"?); it has no effect`
          : blockName === 'group' && key === 'group_id'
            ? 'groups do not nest: group_id has no effect in a group, which draws the items whose group_id is its id'
            : near
              ? `unknown key ${quote(key)} in ${blockName} (did you mean "${near}"?); it has no effect`
              : `unknown key ${quote(key)} in ${blockName} has no effect and is ignored`,
      );
      columns.keyId[row] = UNKNOWN;
      columns.flags[row] = 0;
      columns.textIndex[row] = columns.addString(key);
      this.keepValueSpans(keyIndex + 1, end);
      columns.valueCount[row] = valueCount;
      columns.end[row] = trimmedEnd - base;
      return;
    }
    columns.keyId[row] = keyId;
    columns.textIndex[row] = 0;
    if (KEY_READING[keyId] === Reading.Path) {
      const pathEnd = trimPathEnd(text, line, keyIndex + 1, end, valueEnd);
      if (valueCount === 0) {
        this.error(keyFrom, keyTo, nothingMessage(spec, text, keyTo));
      } else {
        // A path is the rest of the line, so it may hold spaces: one value.
        columns.flags[row] = VALID;
        columns.textIndex[row] = columns.addString(text.slice(line.starts[keyIndex + 1], pathEnd));
        columns.pushValueSpan(line.starts[keyIndex + 1] - base, pathEnd - base);
        columns.valueCount[row] = 1;
        columns.end[row] = pathEnd - base;
        return;
      }
    } else {
      const valid = this.readValues(spec, keyId, keyIndex, end, row);
      columns.flags[row] = valid ? VALID : 0;
      if (!valid) columns.numberTotal = columns.firstNumber[row];
      columns.numberCount[row] = columns.numberTotal - columns.firstNumber[row];
    }
    this.keepValueSpans(keyIndex + 1, end);
    columns.valueCount[row] = valueCount;
    columns.end[row] = trimmedEnd - base;
  }

  private keepValueSpans(first: number, end: number): void {
    const base = this.openFrom;
    const { starts, ends } = this.line;
    const columns = this.columns;
    for (let i = first; i < end; i++) columns.pushValueSpan(starts[i] - base, ends[i] - base);
  }

  /**
   * Reads the value tokens (keyIndex, end) of one entry against its spec into the columns (numbers
   * and the text of row `row`), reporting what does not fit; returns whether they fit.
   */
  private readValues(spec: KeySpec, keyId: number, keyIndex: number, end: number, row: number): boolean {
    const line = this.line;
    const text = this.text;
    const columns = this.columns;
    const first = keyIndex + 1;
    const count = end - first;
    const reading = KEY_READING[keyId];
    if (count === 0) {
      this.error(line.starts[keyIndex], line.ends[keyIndex], nothingMessage(spec, text, line.ends[keyIndex]));
      return false;
    }
    if (count < KEY_MIN_VALUES[keyId] || count > KEY_MAX_VALUES[keyId]) {
      const words: string[] = [];
      for (let i = first; i < end; i++) words.push(line.word(i));
      const got = words.join(' ');
      this.error(line.starts[first], line.ends[end - 1], `${expects(spec)}, got ${count} value${count === 1 ? '' : 's'}: ${quote(got)}`);
      return false;
    }
    if (reading === Reading.Choice) {
      const choice = choiceAt(keyId, line, first);
      if (choice >= 0) {
        // The columns' strings start with the empty string, then `CHOICE_WORDS`.
        columns.textIndex[row] = 1 + choice;
        return true;
      }
      this.error(line.starts[first], line.ends[first], `${spec.key} expects ${describeExpected(spec)}, got ${quote(line.word(first))}`);
      return false;
    }
    if (reading === Reading.Colour) {
      for (let i = first; i < end; i++) {
        const rgb = readColourCodes(line.source, line.starts[i], line.ends[i]);
        if (rgb < 0) {
          this.error(line.starts[i], line.ends[i], `${expects(spec)}, got ${quote(line.word(i))}`);
          return false;
        }
        columns.pushNumber(colourByte(rgb, 0));
        columns.pushNumber(colourByte(rgb, 1));
        columns.pushNumber(colourByte(rgb, 2));
      }
      return true;
    }
    for (let i = first; i < end; i++) {
      const from = line.starts[i];
      const to = line.ends[i];
      if (scanDecimalCodes(line.source, from, to) !== to) {
        this.error(from, to, `${expects(spec)}, got ${quote(line.word(i))}`);
        return false;
      }
      const value = decimalRead[0];
      if (value === Infinity || value === -Infinity) {
        this.error(from, to, `${spec.key}: ${quote(line.word(i))} is too large to be a number`);
        return false;
      }
      if ((reading === Reading.Whole || reading === Reading.Flag) && !Number.isInteger(value)) {
        this.error(from, to, `${expects(spec)}, got ${quote(line.word(i))}`);
        return false;
      }
      if (reading === Reading.Flag && value !== 0 && value !== 1) {
        this.error(from, to, `${expects(spec)}, got ${quote(line.word(i))}`);
        return false;
      }
      if (value < KEY_LOWEST[keyId] || value > KEY_HIGHEST[keyId]) {
        const range =
          spec.max === undefined
            ? `at least ${spec.min}`
            : spec.min === undefined
              ? `at most ${spec.max}`
              : `between ${spec.min} and ${spec.max}`;
        this.error(from, to, `${spec.key} must be ${range}, got ${line.word(i)}`);
        return false;
      }
      columns.pushNumber(value);
    }
    return true;
  }
}

/**
 * The first token of [from, end) that is a key of `block`, or −1. Keys are lower-case words, so
 * only tokens that start with a letter are looked up (numbers, the usual values, never are).
 */
function secondKeyAt(line: LineTokens, slots: Int16Array, from: number, end: number): number {
  for (let i = from; i < end; i++) {
    if (keyIdAt(slots, line, i) >= 0) return i;
  }
  return -1;
}

/** The end of a path value (tokens [first, end)): the last value token before a brace or the end of the line. */
function trimPathEnd(text: string, line: LineTokens, first: number, end: number, limit: number): number {
  if (first === end) return limit;
  let at = Math.min(limit, text.length);
  while (at > line.starts[first] && /\s/.test(text[at - 1])) at--;
  return Math.max(at, line.ends[end - 1]);
}

/**
 * Rows to make room for at first: about one entry per 16 characters, as in generated scenes, but
 * no more than 4 M rows (about 270 MB of columns), so that a huge text of comments does not
 * reserve for entries it does not have; a larger scene's columns grow as it is read.
 */
export const expectedEntries = (characters: number) => Math.min(characters >> 4, 1 << 22);

const tooLong = (text: string) =>
  // Reading on would only make the page or the CLI slow for a text that is surely a mistake.
  `the scene is ${text.length} characters long, more than the limit of ${MAX_SCENE_LENGTH}; nothing of it was read`;

/** Parses `.rt` text (LF or CRLF) into blocks and diagnostics. Never throws. */
export function parse(text: string): ParseResult {
  if (text.length > MAX_SCENE_LENGTH) return new SceneParse(text, new SegmentTable(0), [], tooLong(text));
  const reader = new SegmentReader(text, 0, expectedEntries(text.length));
  reader.read(null);
  return new SceneParse(text, reader.segments, reader.blocks, null);
}
