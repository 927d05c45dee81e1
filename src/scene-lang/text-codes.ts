/**
 * A window of a text as one byte per character, for the readers of the scene language to read
 * instead of `charCodeAt`: a typed array reads several times faster, and `TextEncoder` fills it at
 * memory speed when the text is ASCII, as scenes almost always are.
 */

/** Characters coded at a time: a reading from a line start (`reparse`) codes no more than it may read. */
const WINDOW = 1 << 16;
/** A non-ASCII character's code: a word character to the tokenizer, like every code above `#` but the braces; never a digit, letter of a key or brace. */
export const WIDE_CODE = 128;
const encoder = new TextEncoder();

/** Characters [from, to) of `text` as `codes`: codes[i − from] is character i's code (ASCII), or `WIDE_CODE`; codes[to − from] is a line end. */
export class TextCodes {
  codes = new Uint8Array(0);
  from = 0;
  to = 0;

  constructor(private coded: string) {}

  /** The text coded. */
  get text(): string {
    return this.coded;
  }

  /**
   * Codes `text` from now on (its window empty, the buffer kept), unless it is the text coded. An
   * equal text that is another string is taken as the one coded, so the next check is by identity
   * rather than by every character.
   */
  read(text: string): void {
    if (this.coded !== text) {
      this.from = 0;
      this.to = 0;
    }
    this.coded = text;
  }

  /**
   * Makes the window hold characters [from, to) (`to` at most the text's length), coding anew from
   * `from` when it does not: about `WINDOW` characters, then on to the end of a line, so a window
   * always ends at a line start or the text's end and holds whole lines.
   */
  cover(from: number, to: number): void {
    if (from >= this.from && to <= this.to && from < this.to) return;
    const text = this.coded;
    let end = Math.min(text.length, Math.max(to, from + WINDOW));
    if (end < text.length) {
      const newline = text.indexOf('\n', end - 1);
      end = newline < 0 ? text.length : newline + 1;
    }
    const length = end - from;
    if (this.codes.length <= length) this.codes = new Uint8Array(Math.max(length + 1, WINDOW));
    const codes = this.codes;
    const coded = encoder.encodeInto(text.slice(from, end), codes);
    if (coded.read !== length || coded.written !== length) {
      // Not all ASCII, so UTF-8 is not one byte per character: code each one.
      for (let i = 0; i < length; i++) {
        const code = text.charCodeAt(from + i);
        codes[i] = code < WIDE_CODE ? code : WIDE_CODE;
      }
    }
    // A line end after the window, where a reader of its lines stops.
    codes[length] = 10;
    this.from = from;
    this.to = end;
  }
}
