/**
 * The `.rt` parser. It never throws on any input: it returns the blocks it could read and a
 * diagnostic for everything it could not, then carries on with the next line, so one typo never
 * hides the rest of the file.
 */

import type { Block, Entry, SceneAst, Span } from './ast.ts';
import { DiagnosticSink, LineIndex, type Diagnostic } from './diagnostics.ts';
import { BLOCKS, MAX_SCENE_LENGTH, blockSpec, describeExpected, keySpec, keysOf, type BlockName, type KeySpec } from './keys.ts';

export interface ParseResult {
  readonly ast: SceneAst;
  readonly diagnostics: Diagnostic[];
}

interface Token {
  readonly text: string;
  readonly from: number;
  readonly to: number;
}

interface Line {
  readonly tokens: Token[];
  /** End of the line's content before any comment and trailing white space. */
  readonly contentEnd: number;
}

const NUMBER = /^[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?$/;
const COLOUR = /^[0-9a-fA-F]{6}$/;
const BLOCK_NAMES = BLOCKS.map((b) => b.name).join(', ');

/** Splits the text into lines of tokens; braces are tokens of their own, `#` starts a comment. */
function tokenize(text: string): Line[] {
  const lines: Line[] = [];
  let tokens: Token[] = [];
  let contentEnd = 0;
  let wordStart = -1;
  let inComment = false;
  const endWord = (at: number) => {
    if (wordStart >= 0) {
      tokens.push({ text: text.slice(wordStart, at), from: wordStart, to: at });
      contentEnd = at;
      wordStart = -1;
    }
  };
  for (let i = 0; i <= text.length; i++) {
    const code = i < text.length ? text.charCodeAt(i) : 10;
    if (code === 10) {
      endWord(i);
      lines.push({ tokens, contentEnd });
      tokens = [];
      inComment = false;
      continue;
    }
    if (inComment) continue;
    if (code === 35 /* # */) {
      endWord(i);
      inComment = true;
    } else if (code === 32 || code === 9 || code === 13 || code === 12 || code === 11) {
      endWord(i);
    } else if (code === 123 /* { */ || code === 125 /* } */) {
      endWord(i);
      tokens.push({ text: text[i], from: i, to: i + 1 });
      contentEnd = i + 1;
    } else if (wordStart < 0) {
      wordStart = i;
    }
  }
  return lines;
}

const quote = (text: string) => JSON.stringify(text.length > 40 ? `${text.slice(0, 40)}…` : text);

/** Reads the value tokens of one entry against its spec, reporting what does not fit. */
function readValues(
  spec: KeySpec,
  keyToken: Token,
  values: Token[],
  lineText: (from: number, to: number) => string,
  lineEnd: number,
  sink: DiagnosticSink,
): { valid: boolean; numbers: number[]; text: string; valueSpans: Span[] } {
  const where = `${spec.key} expects ${describeExpected(spec)}`;
  const spans: Span[] = values.map((t) => ({ from: t.from, to: t.to }));
  const fail = (from: number, to: number, message: string) => {
    sink.error(from, to, message);
    return { valid: false, numbers: [], text: '', valueSpans: spans };
  };
  if (values.length === 0) {
    return fail(keyToken.from, keyToken.to, `${where}, got nothing`);
  }
  if (spec.kind === 'path') {
    // A path is the rest of the line, so it may hold spaces.
    const from = values[0].from;
    return { valid: true, numbers: [], text: lineText(from, lineEnd), valueSpans: [{ from, to: lineEnd }] };
  }
  if (values.length < spec.minValues || values.length > spec.maxValues) {
    const got = values.map((t) => t.text).join(' ');
    const last = values[values.length - 1];
    return fail(values[0].from, last.to, `${where}, got ${values.length} value${values.length === 1 ? '' : 's'}: ${quote(got)}`);
  }
  if (spec.kind === 'choice') {
    const word = values[0].text;
    if (!spec.choices?.includes(word)) {
      return fail(values[0].from, values[0].to, `${spec.key} expects ${describeExpected(spec)}, got ${quote(word)}`);
    }
    return { valid: true, numbers: [], text: word, valueSpans: spans };
  }
  const numbers: number[] = [];
  for (const token of values) {
    if (spec.kind === 'colour') {
      if (!COLOUR.test(token.text)) {
        return fail(token.from, token.to, `${where}, got ${quote(token.text)}`);
      }
      const hex = parseInt(token.text, 16);
      numbers.push((hex >> 16) & 255, (hex >> 8) & 255, hex & 255);
      continue;
    }
    if (!NUMBER.test(token.text)) {
      return fail(token.from, token.to, `${where}, got ${quote(token.text)}`);
    }
    const value = Number(token.text);
    if (!Number.isFinite(value)) {
      return fail(token.from, token.to, `${spec.key}: ${quote(token.text)} is too large to be a number`);
    }
    if ((spec.kind === 'integer' || spec.kind === 'flag') && !Number.isInteger(value)) {
      return fail(token.from, token.to, `${where}, got ${quote(token.text)}`);
    }
    if (spec.kind === 'flag' && value !== 0 && value !== 1) {
      return fail(token.from, token.to, `${where}, got ${quote(token.text)}`);
    }
    if ((spec.min !== undefined && value < spec.min) || (spec.max !== undefined && value > spec.max)) {
      const range =
        spec.max === undefined
          ? `at least ${spec.min}`
          : spec.min === undefined
            ? `at most ${spec.max}`
            : `between ${spec.min} and ${spec.max}`;
      return fail(token.from, token.to, `${spec.key} must be ${range}, got ${token.text}`);
    }
    numbers.push(value);
  }
  return { valid: true, numbers, text: '', valueSpans: spans };
}

interface OpenBlock {
  name: BlockName | null;
  nameToken: Token;
  entries: Entry[];
}

/** Parses `.rt` text (LF or CRLF) into blocks and diagnostics. Never throws. */
export function parse(text: string): ParseResult {
  const lineIndex = new LineIndex(text);
  const sink = new DiagnosticSink(lineIndex);
  const blocks: Block[] = [];
  if (text.length > MAX_SCENE_LENGTH) {
    // Reading on would only make the page or the CLI slow for a text that is surely a mistake.
    sink.error(0, 0, `the scene is ${text.length} characters long, more than the limit of ${MAX_SCENE_LENGTH}; nothing of it was read`);
    return { ast: { blocks }, diagnostics: sink.diagnostics };
  }
  const lines = tokenize(text);
  const lineText = (from: number, to: number) => text.slice(from, to);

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

  /** The line where a second entry was last reported, so a one-line block gets one error. */
  let secondEntryReportedOn: Line | null = null;

  for (const line of lines) {
    let index = 0;
    const tokens = line.tokens;
    while (index < tokens.length) {
      const token = tokens[index];
      if (open === null) {
        if (pendingName) {
          const name = pendingName;
          pendingName = null;
          startBlock(name);
          if (token.text === '{') {
            index++;
            continue;
          }
          // Read on as if the brace were there: one error, not one per key below.
          sink.error(name.from, name.to, `expected "{" after block name ${quote(name.text)}`);
          continue;
        }
        if (token.text === '{') {
          sink.error(token.from, token.to, `"{" without a block name; expected one of ${BLOCK_NAMES} before it`);
          open = { name: null, nameToken: token, entries: [] };
          index++;
          continue;
        }
        if (token.text === '}') {
          sink.error(token.from, token.to, 'unmatched "}": no block is open here');
          index++;
          continue;
        }
        if (blockSpec(token.text) || tokens[index + 1]?.text === '{') {
          // A block name, or an unknown one directly before its brace (startBlock reports it).
          pendingName = token;
          index++;
          continue;
        }
        sink.error(token.from, line.contentEnd, `expected a block name (${BLOCK_NAMES}), got ${quote(token.text)}`);
        break; // the rest of the line is part of the same mistake
      }
      // Inside a block.
      const current: OpenBlock = open;
      if (token.text === '}') {
        closeBlock(token.to);
        index++;
        continue;
      }
      if (token.text === '{') {
        sink.error(token.from, token.to, `unexpected "{" inside ${current.name ?? 'a'} block; is a "}" missing above?`);
        index++;
        continue;
      }
      // A block name followed by "{" inside a block means the previous block lost its "}".
      const next = tokens[index + 1];
      if (blockSpec(token.text) && next && next.text === '{') {
        sink.error(
          current.nameToken.from,
          current.nameToken.to,
          `block ${quote(current.nameToken.text)} is not closed before the next block at line ${lineIndex.locate(token.from).line}; add "}"`,
        );
        closeBlock(token.from);
        startBlock(token);
        index += 2;
        continue;
      }
      // key value value … up to the end of the line or a "}".
      let end = index + 1;
      while (end < tokens.length && tokens[end].text !== '}' && tokens[end].text !== '{') end++;
      // A key of this block among the values is a second entry on the line (`item { type sphere
      // radius 3 }`): one error, and the entry is read as if it had its own line.
      const ownSpec = current.name ? keySpec(current.name, token.text) : undefined;
      if (current.name && ownSpec?.kind !== 'path') {
        const blockName = current.name;
        const split = tokens.slice(index + 2, end).findIndex((t) => keySpec(blockName, t.text) !== undefined);
        if (split >= 0) {
          const second = tokens[index + 2 + split];
          if (secondEntryReportedOn !== line) {
            secondEntryReportedOn = line;
            sink.error(second.from, second.to, `${quote(second.text)} starts a second entry on the line of ${quote(token.text)}; each key and its values go on a line of their own`);
          }
          end = index + 2 + split;
        }
      }
      const values = tokens.slice(index + 1, end);
      const valueEnd = end < tokens.length ? tokens[end].from : line.contentEnd;
      const trimmedEnd = values.length ? Math.max(values[values.length - 1].to, Math.min(valueEnd, line.contentEnd)) : token.to;
      if (current.name) {
        const spec = keySpec(current.name, token.text);
        if (!spec) {
          const known = token.text !== token.text.toLowerCase() && keySpec(current.name, token.text.toLowerCase());
          sink.warning(
            token.from,
            token.to,
            known
              ? `unknown key ${quote(token.text)} in ${current.name}: keys are lower case (did you mean "${token.text.toLowerCase()}"?); it has no effect`
              : current.name === 'group' && token.text === 'group_id'
                ? 'groups do not nest: group_id has no effect in a group, which draws the items whose group_id is its id'
                : `unknown key ${quote(token.text)} in ${current.name} has no effect and is ignored`,
          );
          current.entries.push({
            key: token.text, keySpan: { from: token.from, to: token.to }, span: { from: token.from, to: trimmedEnd },
            valueSpans: values.map((t) => ({ from: t.from, to: t.to })), spec: undefined, valid: false, numbers: [], text: '',
          });
        } else {
          const pathEnd = spec.kind === 'path' ? trimPathEnd(text, values, valueEnd) : valueEnd;
          const read = readValues(spec, token, values, lineText, pathEnd, sink);
          current.entries.push({
            key: token.text,
            keySpan: { from: token.from, to: token.to },
            span: { from: token.from, to: spec.kind === 'path' && read.valid ? pathEnd : trimmedEnd },
            valueSpans: read.valueSpans,
            spec,
            valid: read.valid,
            numbers: read.numbers,
            text: read.text,
          });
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
  checkRepeatedKeys(blocks, lineIndex, sink);
  return { ast: { blocks }, diagnostics: sink.diagnostics };
}

/** The end of a path value: the last value token before a brace or the end of the line. */
function trimPathEnd(text: string, values: Token[], limit: number): number {
  if (values.length === 0) return limit;
  let end = Math.min(limit, text.length);
  while (end > values[0].from && /\s/.test(text[end - 1])) end--;
  return Math.max(end, values[values.length - 1].to);
}

/** A key given twice in a block: legal (the last counts, and the corpus relies on it), but worth a warning where it is overridden. */
function checkRepeatedKeys(blocks: readonly Block[], lines: LineIndex, sink: DiagnosticSink): void {
  for (const block of blocks) {
    const later = new Map<string, Entry>();
    for (let i = block.entries.length - 1; i >= 0; i--) {
      const entry = block.entries[i];
      if (!entry.valid || !entry.spec) continue;
      const counting = later.get(entry.key);
      if (counting) {
        sink.warning(entry.keySpan.from, entry.keySpan.to, `${entry.key} is given again on line ${lines.locate(counting.keySpan.from).line}; the last one counts`);
      } else {
        later.set(entry.key, entry);
      }
    }
  }
}

function checkRequiredKeys(blocks: readonly Block[], sink: DiagnosticSink): void {
  for (const block of blocks) {
    for (const spec of keysOf(block.name)) {
      if (!spec.required || block.entries.some((e) => e.key === spec.key)) continue;
      sink.error(block.nameSpan.from, block.nameSpan.to, `${block.name} has no ${spec.key}; expected ${spec.key} ${describeExpected(spec)}`);
    }
  }
}
