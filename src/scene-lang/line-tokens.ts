/** The parser's tokenizer: the tokens of one line of `.rt` text, as offsets into the text. */

import { TextCodes } from './text-codes.ts';

/** What a character is to the tokenizer, by code (codes are at most 128): a word's, or one of these. */
const enum Kind {
  Word = 0,
  /** Tab, vertical tab, form feed, CR and space. */
  Space,
  LineEnd,
  Comment,
  Brace,
}
const KIND_OF_CODE = new Uint8Array(256);
for (const code of [9, 11, 12, 13, 32]) KIND_OF_CODE[code] = Kind.Space;
KIND_OF_CODE[10] = Kind.LineEnd;
KIND_OF_CODE[35] = Kind.Comment;
KIND_OF_CODE[123] = Kind.Brace;
KIND_OF_CODE[125] = Kind.Brace;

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
    // Kept in locals while the line is read: a store to `this` per token costs more than the token.
    let starts = this.starts;
    let ends = this.ends;
    let braces = this.braces;
    let count = 0;
    let i = from - base;
    // The window's codes end with a line end (`TextCodes.codes[length]`), so the loops over a line need not check for the window's end.
    for (;;) {
      // White space between tokens (and a CR before the line's end).
      let kind = KIND_OF_CODE[codes[i]];
      while (kind === Kind.Space) kind = KIND_OF_CODE[codes[++i]];
      if (kind === Kind.LineEnd) break;
      if (kind === Kind.Comment) {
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
      if (kind === Kind.Brace) {
        braces[count] = codes[i];
        ends[count++] = base + ++i;
        continue;
      }
      // A word: up to white space, a line end, a comment or a brace.
      while (KIND_OF_CODE[codes[++i]] === Kind.Word);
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
