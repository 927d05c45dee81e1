/**
 * Syntax highlighting for `.rt` text: a stream tokenizer that knows blocks, keys and what kind of
 * values each key takes (from the key table), so `000000` reads as a colour after `color` and
 * as a number after `coords`. The tokenizer never judges: errors are the linter's job.
 */

import { HighlightStyle, StreamLanguage, type StringStream } from '@codemirror/language';
import { tags } from '@lezer/highlight';
import { blockSpec, keySpec, type BlockName, type KeySpec } from '../scene-lang/index.ts';
import { COLOUR_WORD, DECIMAL_WORD } from '../scene-lang/value-words.ts';

interface RtState {
  /** The block being read: its name, 'unknown', or null outside every block. */
  block: BlockName | 'unknown' | null;
  /** A block name read outside any block, waiting for its `{` (possibly on a later line). */
  pendingBlock: BlockName | 'unknown' | null;
  /** The next word inside a block is a key (at a line's start or after `{`). */
  expectKey: boolean;
  /** The key whose values are being read on this line; undefined for an unknown key. */
  key: KeySpec | undefined;
}

const WORD = /^[^\s#{}]+/;

function valueToken(word: string, key: KeySpec | undefined): string | null {
  switch (key?.kind) {
    case 'colour':
      return COLOUR_WORD.test(word) ? 'color' : 'invalid';
    case 'choice':
      return 'atom';
    case undefined:
      return COLOUR_WORD.test(word) && !DECIMAL_WORD.test(word) ? 'color' : DECIMAL_WORD.test(word) ? 'number' : null;
    default:
      return DECIMAL_WORD.test(word) ? 'number' : 'invalid';
  }
}

function token(stream: StringStream, state: RtState): string | null {
  if (stream.sol()) {
    state.expectKey = state.block !== null;
    state.key = undefined;
  }
  if (stream.eatSpace()) return null;
  if (stream.peek() === '#') {
    stream.skipToEnd();
    return 'comment';
  }
  const ch = stream.next();
  if (ch === '{') {
    state.block = state.pendingBlock ?? 'unknown';
    state.pendingBlock = null;
    state.expectKey = true;
    return 'brace';
  }
  if (ch === '}') {
    state.block = null;
    state.expectKey = false;
    state.key = undefined;
    return 'brace';
  }
  stream.backUp(1);
  const match = stream.match(WORD) as RegExpMatchArray | null;
  if (!match) {
    stream.next();
    return null;
  }
  const word = match[0];
  if (state.block === null) {
    const spec = blockSpec(word);
    state.pendingBlock = spec ? spec.name : 'unknown';
    return spec ? 'keyword' : 'invalid';
  }
  if (state.expectKey) {
    state.expectKey = false;
    state.key = state.block === 'unknown' ? undefined : keySpec(state.block, word);
    return state.key ? 'propertyName' : 'variableName';
  }
  if (state.key?.kind === 'path') {
    // A path is the rest of the line up to a comment, spaces included.
    stream.match(/^[^#]*[^\s#]/);
    return 'string';
  }
  return valueToken(word, state.key);
}

/** The `.rt` language: tokenizer, indentation inside blocks, `#` comments. */
export const rtLanguage = StreamLanguage.define<RtState>({
  name: 'rt',
  startState: () => ({ block: null, pendingBlock: null, expectKey: false, key: undefined }),
  token,
  indent: (state, textAfter, context) => (state.block !== null && !/^\s*\}/.test(textAfter) ? context.unit : 0),
  languageData: {
    commentTokens: { line: '#' },
    indentOnInput: /^\s*\}$/,
    closeBrackets: { brackets: ['{'] },
  },
});

/** Colours of the `.rt` tokens, for the editor's dark theme. */
export const rtHighlightStyle = HighlightStyle.define([
  { tag: tags.keyword, color: '#c792ea', fontWeight: '600' },
  { tag: tags.propertyName, color: '#82aaff' },
  { tag: tags.variableName, color: '#8a93a6', fontStyle: 'italic' },
  { tag: tags.number, color: '#f78c6c' },
  { tag: tags.color, color: '#ffcb6b' },
  { tag: tags.atom, color: '#c3e88d' },
  { tag: tags.string, color: '#c3e88d' },
  { tag: tags.comment, color: '#6b7489', fontStyle: 'italic' },
  { tag: tags.brace, color: '#a6accd' },
  { tag: tags.invalid, color: '#ff5370' },
]);
