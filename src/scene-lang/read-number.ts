/**
 * Numbers and colours read straight from the characters of a scene's text, with no string made
 * for the common case: the parser reads every value of a file through these, decimals from the
 * codes of its line (`TextCodes`), and other readers (the OBJ reader) from a string, through a
 * window of codes of their own.
 */

import { TextCodes } from './text-codes.ts';

const isDigit = (code: number) => code >= 48 && code <= 57;

/** 10^0 … 10^22, every one exact in a double. */
const EXACT_POWERS_OF_TEN = Float64Array.from({ length: 23 }, (_, i) => Number(`1e${i}`));
/** A mantissa up to this times 10 plus a digit stays at most 2^53, so every step is exact. */
const MANTISSA_GROWS_EXACTLY = Math.floor((2 ** 53 - 9) / 10);
/** Exponents past this are not read digit by digit (the slow path reads them). */
const LARGEST_READ_EXPONENT = 100_000;

/**
 * The decimal number text[from, to) (`[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?`), exactly as
 * `Number()` reads it, or NaN when the text is not one.
 */
export function readDecimal(text: string, from: number, to: number): number {
  return scanDecimal(text, from, to) ? decimalRead[0] : NaN;
}

/**
 * Where `scanDecimal` leaves the number it read: a double returned from a call that is not inlined
 * would be boxed, one heap object per number of the file.
 */
export const decimalRead = new Float64Array(1);

/** Reads the decimal number text[from, to) into `decimalRead[0]`; false when the text is not one. */
export function scanDecimal(text: string, from: number, to: number): boolean {
  return scanDecimalPrefix(text, from, to) === to;
}

/** The codes of the last text a string was read from by `scanDecimalPrefix` or `readColour`. */
const stringCodes = new TextCodes('');

/** `stringCodes` holding text[from, to); returns `to` within the text. */
function codesOf(text: string, from: number, to: number): number {
  stringCodes.read(text);
  const end = Math.min(to, text.length);
  stringCodes.cover(from, end);
  return end;
}

/** `scanDecimalCodes` of a string: its characters are coded a window at a time. */
export function scanDecimalPrefix(text: string, from: number, to: number): number {
  const end = codesOf(text, from, to);
  return scanDecimalCodes(stringCodes, from, end);
}

/**
 * Reads the decimal number that starts at `from` (and ends at `to` at the latest, both in the
 * window of `source`) into `decimalRead[0]` and returns where it ends, or −1 when no number starts
 * there. A reader of space-separated numbers (the OBJ reader) checks what follows instead of
 * finding each end first.
 * Fast path (Clinger): the digits make an integer m ≤ 2^53 and the power of ten k has |k| ≤ 22, so
 * m and 10^k are exact doubles and one correctly rounded division or multiplication gives the
 * correctly rounded value, the one `Number()` gives. Anything else goes to `Number()`.
 */
export function scanDecimalCodes(source: TextCodes, from: number, to: number): number {
  const codes = source.codes;
  const base = source.from;
  const end = to - base;
  const start = from - base;
  let i = start;
  let code = codes[i];
  const negative = code === 45;
  if (code === 43 || code === 45) i++;
  let mantissa = 0;
  let exact = true;
  let digits = 0;
  let scale = 0;
  for (; i < end; i++) {
    const digit = codes[i] - 48;
    if (digit < 0 || digit > 9) break;
    if (mantissa <= MANTISSA_GROWS_EXACTLY) mantissa = mantissa * 10 + digit;
    else exact = false;
    digits++;
  }
  if (i < end && codes[i] === 46 /* . */) {
    for (i++; i < end; i++) {
      const digit = codes[i] - 48;
      if (digit < 0 || digit > 9) break;
      if (mantissa <= MANTISSA_GROWS_EXACTLY) mantissa = mantissa * 10 + digit;
      else exact = false;
      scale--;
      digits++;
    }
  }
  if (digits === 0) return -1;
  if (i < end && (codes[i] | 32) === 101 /* e */) {
    i++;
    code = codes[i];
    let exponentSign = 1;
    if (i < end && (code === 43 || code === 45)) {
      if (code === 45) exponentSign = -1;
      i++;
    }
    let exponent = 0;
    let exponentDigits = 0;
    for (; i < end; i++) {
      const digit = codes[i] - 48;
      if (digit < 0 || digit > 9) break;
      if (exponent <= LARGEST_READ_EXPONENT) exponent = exponent * 10 + digit;
      else exact = false;
      exponentDigits++;
    }
    if (exponentDigits === 0) return -1;
    scale += exponentSign * exponent;
  }
  if (!exact || scale < -22 || scale > 22) {
    decimalRead[0] = Number(source.text.slice(from, base + i));
    return base + i;
  }
  const magnitude = scale < 0 ? mantissa / EXACT_POWERS_OF_TEN[-scale] : mantissa * EXACT_POWERS_OF_TEN[scale];
  decimalRead[0] = negative ? -magnitude : magnitude;
  return base + i;
}

/** The value of a hex digit's character code, or −1. */
function hexDigit(code: number): number {
  if (isDigit(code)) return code - 48;
  const lower = code | 32;
  return lower >= 97 && lower <= 102 ? lower - 87 : -1;
}

/** Channel `channel` (0 red, 1 green, 2 blue) of a colour read by `readColour`, as the byte the syntax tree holds. */
export function colourByte(rgb: number, channel: 0 | 1 | 2): number {
  return (rgb >> (16 - 8 * channel)) & 255;
}

/** text[from, to) as a colour RRGGBB (24 bits), or −1 when it is not six hex digits. */
export function readColour(text: string, from: number, to: number): number {
  if (to - from !== 6) return -1;
  return readColourCodes(stringCodes, from, codesOf(text, from, to));
}

/** Characters [from, to) of `source`'s window as a colour RRGGBB (24 bits), or −1 when they are not six hex digits. */
export function readColourCodes(source: TextCodes, from: number, to: number): number {
  if (to - from !== 6) return -1;
  const codes = source.codes;
  const base = source.from;
  let value = 0;
  for (let i = from - base; i < to - base; i++) {
    const digit = hexDigit(codes[i]);
    if (digit < 0) return -1;
    value = value * 16 + digit;
  }
  return value;
}
