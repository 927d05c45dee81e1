/** The parser's tokenizer: the tokens of one line of `.rt` text, as offsets into the text. */

import { TextCodes } from './text-codes.ts';

/** The codes that end a word, 1 each: white space and line ends (9 to 13, 32), `#` and the braces; every other code (up to 128) is part of one. */
const ENDS_WORD = new Uint8Array(256);
for (const code of [9, 10, 11, 12, 13, 32, 35, 123, 125]) ENDS_WORD[code] = 1;

/**
 * The tokens of one line, as offsets into the text: token i runs from `starts[i]` to `ends[i]`.
 * Braces are tokens of their own, `#` starts a comment. Reused from line to line, so reading a
 * file makes no object per token.
 *
 * The text is read from `source`, a window of it as one byte per character (`TextCodes`), which
 * the parser's key, name and number readers read too.
 */
export class LineTokens {
  starts = new Int32Array(64);
  ends = new Int32Array(64);
  /** Per token: `{` or `}` as its code when the token is that brace, else 0. */
  braces = new Uint8Array(64);
  count = 0;
  /** End of the line's content before any comment and trailing white space. */
  contentEnd = 0;
  /** The line's characters as codes (its window holds whole lines). */
  readonly source: TextCodes;

  constructor(readonly text: string) {
    this.source = new TextCodes(text);
  }

  /** Reads the line starting at `from`; returns where the next line starts. */
  read(from: number): number {
    const text = this.text;
    const source = this.source;
    source.cover(from, Math.min(from + 1, text.length));
    const codes = source.codes;
    const base = source.from;
    const length = source.to - base;
    // Kept in locals while the line is read: a store to `this` per token costs more than the token.
    let starts = this.starts;
    let ends = this.ends;
    let braces = this.braces;
    let count = 0;
    let i = from - base;
    while (i < length) {
      let code = codes[i];
      // White space between tokens (and a CR before the line's end).
      while (code === 32 || code === 9 || code === 13 || code === 12 || code === 11) {
        if (++i === length) break;
        code = codes[i];
      }
      if (i === length || code === 10) break;
      if (code === 35 /* # */) {
        const newline = text.indexOf('\n', base + i);
        i = (newline < 0 ? text.length : newline) - base;
        break;
      }
      if (count === starts.length) {
        starts = grown(starts, new Int32Array(count * 2));
        ends = grown(ends, new Int32Array(count * 2));
        braces = grown(braces, new Uint8Array(count * 2));
      }
      starts[count] = base + i;
      if (code === 123 /* { */ || code === 125 /* } */) {
        braces[count] = code;
        ends[count++] = base + ++i;
        continue;
      }
      // A word: up to white space, a line end, a comment or a brace.
      for (i++; i < length && ENDS_WORD[codes[i]] === 0; i++);
      braces[count] = 0;
      ends[count++] = base + i;
    }
    this.starts = starts;
    this.ends = ends;
    this.braces = braces;
    this.count = count;
    this.contentEnd = count > 0 ? ends[count - 1] : from;
    return base + i + 1;
  }

  word(i: number): string {
    return this.text.slice(this.starts[i], this.ends[i]);
  }
}

function grown<T extends Int32Array | Uint8Array>(from: T, to: T): T {
  to.set(from);
  return to;
}
