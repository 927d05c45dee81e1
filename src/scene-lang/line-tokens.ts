/** The parser's tokenizer: the tokens of one line of `.rt` text, as offsets into the text. */

/**
 * The tokens of one line, as offsets into the text: token i runs from `starts[i]` to `ends[i]`.
 * Braces are tokens of their own, `#` starts a comment. Reused from line to line, so reading a
 * file makes no object per token.
 */
export class LineTokens {
  starts = new Int32Array(64);
  ends = new Int32Array(64);
  count = 0;
  /** End of the line's content before any comment and trailing white space. */
  contentEnd = 0;

  constructor(readonly text: string) {}

  /** Reads the line starting at `from`; returns where the next line starts. */
  read(from: number): number {
    const text = this.text;
    const length = text.length;
    this.count = 0;
    this.contentEnd = from;
    let wordStart = -1;
    let i = from;
    for (; i < length; i++) {
      const code = text.charCodeAt(i);
      // Most characters are word characters: letters, digits, '.', '-' (all above '#').
      if (code > 35 && code !== 123 && code !== 125) {
        if (wordStart < 0) wordStart = i;
        continue;
      }
      if (code === 10) break;
      if (code === 32 || code === 9 || code === 13 || code === 12 || code === 11) {
        if (wordStart >= 0) this.push(wordStart, i);
        wordStart = -1;
      } else if (code === 35 /* # */) {
        if (wordStart >= 0) this.push(wordStart, i);
        wordStart = -1;
        const newline = text.indexOf('\n', i);
        i = newline < 0 ? length : newline;
        break;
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
