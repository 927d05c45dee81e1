/** The parser's tokenizer: the tokens of one line of `.rt` text, as offsets into the text. */

/** Characters of text held as codes at a time: a reading from a line start (`reparse`) codes no more than it may read. */
const WINDOW = 1 << 16;
/** A non-ASCII character's code in `codes`: a word character, like every code above `#` but the braces. */
const WIDE = 128;
const encoder = new TextEncoder();

/**
 * The tokens of one line, as offsets into the text: token i runs from `starts[i]` to `ends[i]`.
 * Braces are tokens of their own, `#` starts a comment. Reused from line to line, so reading a
 * file makes no object per token.
 *
 * The text is read from `codes`, a window of it as one byte per character (ASCII as itself, any
 * other as `WIDE`), which the parser's key and name lookups read too: a typed array reads several
 * times faster than `charCodeAt` does, and `TextEncoder` fills it at memory speed for ASCII text.
 */
export class LineTokens {
  starts = new Int32Array(64);
  ends = new Int32Array(64);
  /** Per token: `{` or `}` as its code when the token is that brace, else 0. */
  braces = new Uint8Array(64);
  count = 0;
  /** End of the line's content before any comment and trailing white space. */
  contentEnd = 0;
  /** Characters [codesFrom, codesTo) of the text, one byte each; it ends at a line start (or the text's end). */
  codes = new Uint8Array(0);
  codesFrom = 0;
  codesTo = 0;

  constructor(readonly text: string) {}

  /** Reads the line starting at `from`; returns where the next line starts. */
  read(from: number): number {
    const text = this.text;
    if (from < this.codesFrom || from >= this.codesTo) this.code(from);
    const codes = this.codes;
    const base = this.codesFrom;
    const length = this.codesTo - base;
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
      // A word: up to white space, a line end, a comment or a brace (all but `!` and `"` of the codes up to `#`).
      for (i++; i < length; i++) {
        code = codes[i];
        if (code > 35 ? code === 123 || code === 125 : code === 32 || code === 35 || (code >= 9 && code <= 13)) break;
      }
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

  /** Codes the window of the text from `from`: about `WINDOW` characters, to the end of a line. */
  private code(from: number): void {
    const text = this.text;
    let to = Math.min(text.length, from + WINDOW);
    if (to < text.length) {
      const newline = text.indexOf('\n', to - 1);
      to = newline < 0 ? text.length : newline + 1;
    }
    const length = to - from;
    if (this.codes.length < length) this.codes = new Uint8Array(Math.max(length, WINDOW));
    const codes = this.codes;
    const coded = encoder.encodeInto(text.slice(from, to), codes);
    if (coded.read !== length || coded.written !== length) {
      // Not all ASCII, so UTF-8 is not one byte per character: code each one.
      for (let i = 0; i < length; i++) {
        const code = text.charCodeAt(from + i);
        codes[i] = code < WIDE ? code : WIDE;
      }
    }
    this.codesFrom = from;
    this.codesTo = to;
  }

  word(i: number): string {
    return this.text.slice(this.starts[i], this.ends[i]);
  }
}

function grown<T extends Int32Array | Uint8Array>(from: T, to: T): T {
  to.set(from);
  return to;
}
