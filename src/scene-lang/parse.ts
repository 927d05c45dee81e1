/**
 * The `.rt` parser. It never throws on any input: it returns the blocks it could read and a
 * diagnostic for everything it could not, then carries on with the next line, so one typo never
 * hides the rest of the file.
 */

import type { Block, Entry, SceneAst, Span } from './ast.ts';
import { DiagnosticSink, type Diagnostic } from './diagnostics.ts';
import { BLOCKS, MAX_SCENE_LENGTH, blockSpec, describeExpected, keySpec, keysOf, type BlockName, type KeySpec } from './keys.ts';

export interface ParseResult {
  readonly ast: SceneAst;
  readonly diagnostics: Diagnostic[];
}

/**
 * The tokens of one line, as offsets into the text: token i runs from `starts[i]` to `ends[i]`.
 * Braces are tokens of their own, `#` starts a comment. Reused from line to line, so reading a
 * file makes no object per token.
 */
class LineTokens {
  starts = new Int32Array(64);
  ends = new Int32Array(64);
  count = 0;
  /** End of the line's content before any comment and trailing white space. */
  contentEnd = 0;

  constructor(readonly text: string) {}

  /** Reads the line starting at `from`; returns where the next line starts. */
  read(from: number): number {
    const text = this.text;
    this.count = 0;
    this.contentEnd = from;
    let wordStart = -1;
    let i = from;
    for (; i < text.length; i++) {
      const code = text.charCodeAt(i);
      if (code === 10) break;
      if (code === 35 /* # */) {
        if (wordStart >= 0) this.push(wordStart, i);
        wordStart = -1;
        const newline = text.indexOf('\n', i);
        i = newline < 0 ? text.length : newline;
        break;
      }
      if (code === 32 || code === 9 || code === 13 || code === 12 || code === 11) {
        if (wordStart >= 0) this.push(wordStart, i);
        wordStart = -1;
      } else if (code === 123 /* { */ || code === 125 /* } */) {
        if (wordStart >= 0) this.push(wordStart, i);
        wordStart = -1;
        this.push(i, i + 1);
      } else if (wordStart < 0) {
        wordStart = i;
      }
    }
    if (wordStart >= 0) this.push(wordStart, i);
    return i + 1;
  }

  private push(from: number, to: number): void {
    if (this.count === this.starts.length) {
      const starts = new Int32Array(this.count * 2);
      const ends = new Int32Array(this.count * 2);
      starts.set(this.starts);
      ends.set(this.ends);
      this.starts = starts;
      this.ends = ends;
    }
    this.starts[this.count] = from;
    this.ends[this.count] = to;
    this.count++;
    this.contentEnd = to;
  }

  /** The character code of a one-character token, or −1. */
  single(i: number): number {
    return this.ends[i] - this.starts[i] === 1 ? this.text.charCodeAt(this.starts[i]) : -1;
  }

  word(i: number): string {
    return this.text.slice(this.starts[i], this.ends[i]);
  }
}

const BLOCK_NAMES = BLOCKS.map((b) => b.name).join(', ');
const OPEN = 123;
const CLOSE = 125;

/** A token kept past its line: a block name waiting for its brace, or an open block's name. */
interface Token {
  readonly text: string;
  readonly from: number;
  readonly to: number;
}

/**
 * The value spans of every entry of one parse, two offsets per value (from, to), one after
 * another: entries point into it rather than each holding span objects.
 */
class SpanArena {
  data = new Int32Array(4096);
  length = 0;

  /** Appends a span; returns its index. */
  push(from: number, to: number): number {
    if (this.length + 2 > this.data.length) {
      const grown = new Int32Array(this.data.length * 2);
      grown.set(this.data);
      this.data = grown;
    }
    this.data[this.length] = from;
    this.data[this.length + 1] = to;
    this.length += 2;
    return (this.length >> 1) - 1;
  }
}

/**
 * An entry as the parser makes it: its offsets kept as numbers, the span objects of the `Entry`
 * interface made only when asked for (by a diagnostic, mostly), so that a large file's entries
 * cost one object and their numbers.
 */
class ParsedEntry implements Entry {
  constructor(
    readonly key: string,
    readonly spec: KeySpec | undefined,
    readonly valid: boolean,
    readonly numbers: readonly number[],
    readonly text: string,
    private readonly keyFrom: number,
    private readonly keyTo: number,
    private readonly end: number,
    private readonly arena: SpanArena,
    private readonly firstValue: number,
    private readonly valueCount: number,
  ) {}

  get keySpan(): Span {
    return { from: this.keyFrom, to: this.keyTo };
  }

  get span(): Span {
    return { from: this.keyFrom, to: this.end };
  }

  get valueSpans(): readonly Span[] {
    const spans: Span[] = [];
    const data = this.arena.data;
    for (let i = 0; i < this.valueCount; i++) {
      const at = (this.firstValue + i) * 2;
      spans.push({ from: data[at], to: data[at + 1] });
    }
    return spans;
  }
}

const tokenAt = (line: LineTokens, i: number): Token => ({ text: line.word(i), from: line.starts[i], to: line.ends[i] });

const quote = (text: string) => JSON.stringify(text.length > 40 ? `${text.slice(0, 40)}…` : text);

const isDigit = (code: number) => code >= 48 && code <= 57;

/**
 * Whether text[from, to) is a decimal number: sign, digits with an optional point, or a leading
 * point, and an optional exponent (`[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?`).
 */
function isNumber(text: string, from: number, to: number): boolean {
  let i = from;
  let code = text.charCodeAt(i);
  if (code === 43 || code === 45) code = text.charCodeAt(++i);
  let digits = 0;
  while (i < to && isDigit(text.charCodeAt(i))) {
    i++;
    digits++;
  }
  if (i < to && text.charCodeAt(i) === 46 /* . */) {
    i++;
    while (i < to && isDigit(text.charCodeAt(i))) {
      i++;
      digits++;
    }
  }
  if (digits === 0) return false;
  if (i < to && (text.charCodeAt(i) | 32) === 101 /* e */) {
    i++;
    code = text.charCodeAt(i);
    if (i < to && (code === 43 || code === 45)) i++;
    let exponent = 0;
    while (i < to && isDigit(text.charCodeAt(i))) {
      i++;
      exponent++;
    }
    if (exponent === 0) return false;
  }
  return i === to;
}

/** Whether text[from, to) is six hex digits. */
function isColour(text: string, from: number, to: number): boolean {
  if (to - from !== 6) return false;
  for (let i = from; i < to; i++) {
    const code = text.charCodeAt(i);
    const lower = code | 32;
    if (!(isDigit(code) || (lower >= 97 && lower <= 102))) return false;
  }
  return true;
}

/** What `readValues` read: reused from entry to entry. */
const read = { valid: false, numbers: [] as number[], text: '' };

function readDone(valid: boolean, numbers: number[], value: string): typeof read {
  read.valid = valid;
  read.numbers = numbers;
  read.text = value;
  return read;
}

function readFailed(sink: DiagnosticSink, from: number, to: number, message: string): typeof read {
  sink.error(from, to, message);
  return readDone(false, [], '');
}

/** `radius expects 1 number`: the start of most value messages (made only for a message). */
const expects = (spec: KeySpec) => `${spec.key} expects ${describeExpected(spec)}`;
const NO_NUMBERS: readonly number[] = Object.freeze([]);

/**
 * Reads the value tokens [first, end) of one entry against its spec into `read`, reporting what
 * does not fit. A path is the rest of the line, up to `lineEnd`.
 */
function readValues(
  spec: KeySpec,
  line: LineTokens,
  keyIndex: number,
  first: number,
  end: number,
  text: string,
  lineEnd: number,
  sink: DiagnosticSink,
): typeof read {
  const count = end - first;
  if (count === 0) {
    return readFailed(sink, line.starts[keyIndex], line.ends[keyIndex], `${expects(spec)}, got nothing`);
  }
  if (spec.kind === 'path') {
    // A path is the rest of the line, so it may hold spaces.
    return readDone(true, [], text.slice(line.starts[first], lineEnd));
  }
  if (count < spec.minValues || count > spec.maxValues) {
    const words: string[] = [];
    for (let i = first; i < end; i++) words.push(line.word(i));
    const got = words.join(' ');
    return readFailed(sink, line.starts[first], line.ends[end - 1], `${expects(spec)}, got ${count} value${count === 1 ? '' : 's'}: ${quote(got)}`);
  }
  if (spec.kind === 'choice') {
    const word = line.word(first);
    if (!spec.choices?.includes(word)) {
      return readFailed(sink, line.starts[first], line.ends[first], `${spec.key} expects ${describeExpected(spec)}, got ${quote(word)}`);
    }
    return readDone(true, [], word);
  }
  const numbers: number[] = [];
  for (let i = first; i < end; i++) {
    const from = line.starts[i];
    const to = line.ends[i];
    if (spec.kind === 'colour') {
      if (!isColour(text, from, to)) {
        return readFailed(sink, from, to, `${expects(spec)}, got ${quote(line.word(i))}`);
      }
      const hex = parseInt(text.slice(from, to), 16);
      numbers.push((hex >> 16) & 255, (hex >> 8) & 255, hex & 255);
      continue;
    }
    if (!isNumber(text, from, to)) {
      return readFailed(sink, from, to, `${expects(spec)}, got ${quote(line.word(i))}`);
    }
    const written = text.slice(from, to);
    const value = Number(written);
    if (!Number.isFinite(value)) {
      return readFailed(sink, from, to, `${spec.key}: ${quote(written)} is too large to be a number`);
    }
    if ((spec.kind === 'integer' || spec.kind === 'flag') && !Number.isInteger(value)) {
      return readFailed(sink, from, to, `${expects(spec)}, got ${quote(written)}`);
    }
    if (spec.kind === 'flag' && value !== 0 && value !== 1) {
      return readFailed(sink, from, to, `${expects(spec)}, got ${quote(written)}`);
    }
    if ((spec.min !== undefined && value < spec.min) || (spec.max !== undefined && value > spec.max)) {
      const range =
        spec.max === undefined
          ? `at least ${spec.min}`
          : spec.min === undefined
            ? `at most ${spec.max}`
            : `between ${spec.min} and ${spec.max}`;
      return readFailed(sink, from, to, `${spec.key} must be ${range}, got ${written}`);
    }
    numbers.push(value);
  }
  return readDone(true, numbers, '');
}

interface OpenBlock {
  name: BlockName | null;
  nameToken: Token;
  entries: Entry[];
}

/** Parses `.rt` text (LF or CRLF) into blocks and diagnostics. Never throws. */
export function parse(text: string): ParseResult {
  const sink = new DiagnosticSink(text);
  const blocks: Block[] = [];
  if (text.length > MAX_SCENE_LENGTH) {
    // Reading on would only make the page or the CLI slow for a text that is surely a mistake.
    sink.error(0, 0, `the scene is ${text.length} characters long, more than the limit of ${MAX_SCENE_LENGTH}; nothing of it was read`);
    return { ast: { blocks }, diagnostics: sink.diagnostics };
  }
  const line = new LineTokens(text);
  const arena = new SpanArena();
  // The spans of values [first, end) of the current line, in the arena; returns the first's index.
  const keepSpans = (first: number, end: number) => {
    const at = arena.length >> 1;
    for (let i = first; i < end; i++) arena.push(line.starts[i], line.ends[i]);
    return at;
  };

  /** A block name that has been read, waiting for its `{`. */
  let pendingName: Token | null = null;
  let open: OpenBlock | null = null;

  const closeBlock = (to: number) => {
    if (open && open.name) {
      blocks.push({
        name: open.name,
        nameSpan: { from: open.nameToken.from, to: open.nameToken.to },
        span: { from: open.nameToken.from, to },
        entries: open.entries,
      });
    }
    open = null;
  };

  const startBlock = (nameToken: Token) => {
    const spec = blockSpec(nameToken.text);
    if (!spec) {
      sink.error(nameToken.from, nameToken.to, `unknown block ${quote(nameToken.text)}; expected one of ${BLOCK_NAMES}`);
    }
    // An unknown block is still read to its brace so that its keys do not raise more errors.
    open = { name: spec ? spec.name : null, nameToken, entries: [] };
  };

  /** The start of the line where a second entry was last reported, so a one-line block gets one error. */
  let secondEntryReportedOn = -1;

  for (let lineStart = 0; lineStart <= text.length; ) {
    const thisLine = lineStart;
    lineStart = line.read(lineStart);
    let index = 0;
    const count = line.count;
    while (index < count) {
      const brace = line.single(index);
      if (open === null) {
        if (pendingName) {
          const name = pendingName;
          pendingName = null;
          startBlock(name);
          if (brace === OPEN) {
            index++;
            continue;
          }
          // Read on as if the brace were there: one error, not one per key below.
          sink.error(name.from, name.to, `expected "{" after block name ${quote(name.text)}`);
          continue;
        }
        if (brace === OPEN) {
          sink.error(line.starts[index], line.ends[index], `"{" without a block name; expected one of ${BLOCK_NAMES} before it`);
          open = { name: null, nameToken: tokenAt(line, index), entries: [] };
          index++;
          continue;
        }
        if (brace === CLOSE) {
          sink.error(line.starts[index], line.ends[index], 'unmatched "}": no block is open here');
          index++;
          continue;
        }
        const word = line.word(index);
        if (blockSpec(word) || (index + 1 < count && line.single(index + 1) === OPEN)) {
          // A block name, or an unknown one directly before its brace (startBlock reports it).
          pendingName = tokenAt(line, index);
          index++;
          continue;
        }
        sink.error(line.starts[index], line.contentEnd, `expected a block name (${BLOCK_NAMES}), got ${quote(word)}`);
        break; // the rest of the line is part of the same mistake
      }
      // Inside a block.
      const current: OpenBlock = open;
      if (brace === CLOSE) {
        closeBlock(line.ends[index]);
        index++;
        continue;
      }
      if (brace === OPEN) {
        sink.error(line.starts[index], line.ends[index], `unexpected "{" inside ${current.name ?? 'a'} block; is a "}" missing above?`);
        index++;
        continue;
      }
      const key = line.word(index);
      // A block name followed by "{" inside a block means the previous block lost its "}".
      if (index + 1 < count && line.single(index + 1) === OPEN && blockSpec(key)) {
        sink.error(
          current.nameToken.from,
          current.nameToken.to,
          `block ${quote(current.nameToken.text)} is not closed before the next block at line ${sink.lineOf(line.starts[index])}; add "}"`,
        );
        closeBlock(line.starts[index]);
        startBlock(tokenAt(line, index));
        index += 2;
        continue;
      }
      // key value value … up to the end of the line or a "}".
      let end = index + 1;
      while (end < count && line.single(end) !== CLOSE && line.single(end) !== OPEN) end++;
      // A key of this block among the values is a second entry on the line (`item { type sphere
      // radius 3 }`): one error, and the entry is read as if it had its own line.
      if (current.name && keySpec(current.name, key)?.kind !== 'path') {
        const split = secondKeyAt(line, current.name, index + 2, end);
        if (split >= 0) {
          if (secondEntryReportedOn !== thisLine) {
            secondEntryReportedOn = thisLine;
            sink.error(
              line.starts[split],
              line.ends[split],
              `${quote(line.word(split))} starts a second entry on the line of ${quote(key)}; each key and its values go on a line of their own`,
            );
          }
          end = split;
        }
      }
      const keyFrom = line.starts[index];
      const keyTo = line.ends[index];
      const valueCount = end - index - 1;
      const valueEnd = end < count ? line.starts[end] : line.contentEnd;
      const trimmedEnd = valueCount > 0 ? Math.max(line.ends[end - 1], Math.min(valueEnd, line.contentEnd)) : keyTo;
      if (current.name) {
        const spec = keySpec(current.name, key);
        if (!spec) {
          const known = key !== key.toLowerCase() && keySpec(current.name, key.toLowerCase());
          sink.warning(
            keyFrom,
            keyTo,
            known
              ? `unknown key ${quote(key)} in ${current.name}: keys are lower case (did you mean "${key.toLowerCase()}"?); it has no effect`
              : current.name === 'group' && key === 'group_id'
                ? 'groups do not nest: group_id has no effect in a group, which draws the items whose group_id is its id'
                : `unknown key ${quote(key)} in ${current.name} has no effect and is ignored`,
          );
          const first = keepSpans(index + 1, end);
          current.entries.push(new ParsedEntry(key, undefined, false, NO_NUMBERS, '', keyFrom, keyTo, trimmedEnd, arena, first, valueCount));
        } else {
          const isPath = spec.kind === 'path';
          const pathEnd = isPath ? trimPathEnd(text, line, index + 1, end, valueEnd) : valueEnd;
          const { valid, numbers, text: value } = readValues(spec, line, index, index + 1, end, text, pathEnd, sink);
          // A read path is one value, to the end of the line; otherwise each token is one.
          const pathRead = isPath && valid;
          const first = pathRead ? arena.push(line.starts[index + 1], pathEnd) : keepSpans(index + 1, end);
          const spanEnd = pathRead ? pathEnd : trimmedEnd;
          current.entries.push(
            // The table's own string for the key: one string for every entry of that key.
            new ParsedEntry(spec.key, spec, valid, numbers.length ? numbers : NO_NUMBERS, value, keyFrom, keyTo, spanEnd, arena, first, pathRead ? 1 : valueCount),
          );
        }
      }
      index = end;
    }
  }

  if (pendingName !== null) {
    const name: Token = pendingName;
    sink.error(name.from, name.to, `expected "{" after block name ${quote(name.text)}`);
  }
  if (open !== null) {
    const unclosed: OpenBlock = open;
    sink.error(
      unclosed.nameToken.from,
      unclosed.nameToken.to,
      `block ${quote(unclosed.nameToken.text)} is never closed; add "}" at its end`,
    );
    closeBlock(text.length);
  }
  checkRequiredKeys(blocks, sink);
  checkRepeatedKeys(blocks, sink);
  return { ast: { blocks }, diagnostics: sink.diagnostics };
}

/**
 * The first token of [from, end) that is a key of `block`, or −1. Keys are lower-case words, so
 * only tokens that start with a letter are looked up (numbers, the usual values, never are).
 */
function secondKeyAt(line: LineTokens, block: BlockName, from: number, end: number): number {
  for (let i = from; i < end; i++) {
    const first = line.text.charCodeAt(line.starts[i]);
    if (first >= 97 && first <= 122 && keySpec(block, line.word(i)) !== undefined) return i;
  }
  return -1;
}

/**
 * A key given twice in a block: legal (the last counts, and the corpus relies on it), but worth a
 * warning where it is overridden. Blocks hold a handful of entries, so each is compared with the
 * later ones rather than indexed.
 */
function checkRepeatedKeys(blocks: readonly Block[], sink: DiagnosticSink): void {
  for (const block of blocks) {
    const entries = block.entries;
    for (let i = entries.length - 1; i >= 0; i--) {
      const entry = entries[i];
      if (!entry.valid || !entry.spec) continue;
      // The one that counts: the last valid entry of the key, when it comes after this one.
      for (let j = entries.length - 1; j > i; j--) {
        const counting = entries[j];
        if (counting.key !== entry.key || !counting.valid || !counting.spec) continue;
        const keySpan = entry.keySpan;
        sink.warning(keySpan.from, keySpan.to, `${entry.key} is given again on line ${sink.lineOf(counting.keySpan.from)}; the last one counts`);
        break;
      }
    }
  }
}

/** The end of a path value (tokens [first, end)): the last value token before a brace or the end of the line. */
function trimPathEnd(text: string, line: LineTokens, first: number, end: number, limit: number): number {
  if (first === end) return limit;
  let at = Math.min(limit, text.length);
  while (at > line.starts[first] && /\s/.test(text[at - 1])) at--;
  return Math.max(at, line.ends[end - 1]);
}

function checkRequiredKeys(blocks: readonly Block[], sink: DiagnosticSink): void {
  for (const block of blocks) {
    for (const spec of keysOf(block.name)) {
      if (!spec.required || hasKey(block, spec.key)) continue;
      sink.error(block.nameSpan.from, block.nameSpan.to, `${block.name} has no ${spec.key}; expected ${spec.key} ${describeExpected(spec)}`);
    }
  }
}

function hasKey(block: Block, key: string): boolean {
  for (const entry of block.entries) if (entry.key === key) return true;
  return false;
}
