/**
 * PNG files for Node hosts: decoding through pngjs, encoding by our own writer, which gives the
 * bytes pngjs's `PNG.sync.write(…, { colorType: 6 })` gives (the CLI's PNGs stay byte for byte
 * what they were; `tests/unit/png.test.ts` compares the two) at a fraction of its time: it tries
 * the five row filters in one pass over a row instead of five, which is most of the cost of
 * writing a render (about a third of rendering it, for a corpus scene).
 */

import { PNG } from 'pngjs';
import { crc32, deflateSync } from 'node:zlib';

export interface RgbaImage {
  readonly width: number;
  readonly height: number;
  readonly data: Uint8Array;
}

const SIGNATURE = [0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a];
const BYTES_PER_PIXEL = 4;
/** pngjs's compression: zlib level 9 with the run-length strategy (Z_RLE), in 32 KiB steps. */
const DEFLATE = { level: 9, strategy: 3, chunkSize: 32 * 1024 } as const;

/** A chunk: length, type, data, CRC of type and data. */
function chunk(type: string, data: Uint8Array): Buffer {
  const bytes = Buffer.alloc(12 + data.length);
  bytes.writeUInt32BE(data.length, 0);
  bytes.write(type, 4, 'latin1');
  bytes.set(data, 8);
  bytes.writeUInt32BE(crc32(bytes.subarray(4, 8 + data.length)), 8 + data.length);
  return bytes;
}

/** Filter types (PNG specification, 9.2), in the order pngjs tries them. */
const NONE = 0, SUB = 1, UP = 2, AVERAGE = 3, PAETH = 4;

/**
 * The rows, each behind its filter byte. A row takes the filter (None, Sub, Up, Average, Paeth)
 * whose differences, taken as signed numbers and not modulo 256, have the least sum of absolute
 * values, the first of equals: pngjs's rule, which decides the bytes. The first pixel of a row
 * (nothing to its left) and the first row (nothing above) are walked apart from the rest, so the
 * inner loops test nothing but the data.
 */
function filterRows(data: Uint8Array, width: number, height: number): Uint8Array {
  const rowBytes = width * BYTES_PER_PIXEL;
  const out = new Uint8Array((rowBytes + 1) * height);
  for (let y = 0, row = 0, at = 0; y < height; y++, row += rowBytes, at += rowBytes + 1) {
    const filter = y === 0 ? bestFirstRowFilter(data, rowBytes) : bestFilter(data, row, rowBytes);
    out[at] = filter;
    writeFiltered(data, row, rowBytes, y > 0, filter, out, at + 1);
  }
  return out;
}

/** The absolute value of a small integer, without a call. */
const abs = (value: number) => (value < 0 ? -value : value);

/**
 * The filter of the first row: with nothing above, Up is None, Average predicts half the left
 * byte and Paeth predicts the left one (Sub).
 */
function bestFirstRowFilter(data: Uint8Array, rowBytes: number): number {
  const bpp = BYTES_PER_PIXEL;
  let none = 0, sub = 0, average = 0;
  for (let x = 0; x < Math.min(bpp, rowBytes); x++) {
    const value = data[x];
    none += value;
    sub += value;
    average += value;
  }
  for (let x = bpp; x < rowBytes; x++) {
    const value = data[x];
    const left = data[x - bpp];
    none += value;
    sub += abs(value - left);
    average += abs(value - (left >> 1));
  }
  return leastSum(none, sub, none, average, sub);
}

/** The filter of the row at `row` (not the first): the five sums in one walk. */
function bestFilter(data: Uint8Array, row: number, rowBytes: number): number {
  const bpp = BYTES_PER_PIXEL;
  let none = 0, sub = 0, up = 0, average = 0, paeth = 0;
  // The first pixel: left and upper left are 0, so Paeth predicts the byte above.
  for (let x = 0, i = row; x < Math.min(bpp, rowBytes); x++, i++) {
    const value = data[i];
    const above = data[i - rowBytes];
    none += value;
    sub += value;
    up += abs(value - above);
    average += abs(value - (above >> 1));
    paeth += abs(value - above);
  }
  for (let i = row + bpp, end = row + rowBytes; i < end; i++) {
    const value = data[i];
    const left = data[i - bpp];
    const above = data[i - rowBytes];
    const upLeft = data[i - rowBytes - bpp];
    none += value;
    sub += abs(value - left);
    up += abs(value - above);
    average += abs(value - ((left + above) >> 1));
    paeth += abs(value - paethPredictor(left, above, upLeft));
  }
  return leastSum(none, sub, up, average, paeth);
}

/** The filter of the least sum, the first of equals. */
function leastSum(none: number, sub: number, up: number, average: number, paeth: number): number {
  let filter = NONE, least = none;
  if (sub < least) (filter = SUB), (least = sub);
  if (up < least) (filter = UP), (least = up);
  if (average < least) (filter = AVERAGE), (least = average);
  if (paeth < least) filter = PAETH;
  return filter;
}

/** Writes the row at `row` through `filter` into `out` at `at` (bytes modulo 256). */
function writeFiltered(data: Uint8Array, row: number, rowBytes: number, hasUp: boolean, filter: number, out: Uint8Array, at: number): void {
  const bpp = BYTES_PER_PIXEL;
  const first = Math.min(bpp, rowBytes);
  const end = row + rowBytes;
  const shift = at - row;
  if (filter === NONE || (filter === UP && !hasUp)) {
    out.set(data.subarray(row, end), at);
  } else if (filter === SUB || (filter === PAETH && !hasUp)) {
    // Paeth with nothing above predicts the left byte, as Sub does.
    out.set(data.subarray(row, row + first), at);
    for (let i = row + bpp; i < end; i++) out[i + shift] = data[i] - data[i - bpp];
  } else if (filter === UP) {
    for (let i = row; i < end; i++) out[i + shift] = data[i] - data[i - rowBytes];
  } else if (filter === AVERAGE) {
    if (hasUp) {
      for (let i = row; i < row + first; i++) out[i + shift] = data[i] - (data[i - rowBytes] >> 1);
      for (let i = row + bpp; i < end; i++) out[i + shift] = data[i] - ((data[i - bpp] + data[i - rowBytes]) >> 1);
    } else {
      out.set(data.subarray(row, row + first), at);
      for (let i = row + bpp; i < end; i++) out[i + shift] = data[i] - (data[i - bpp] >> 1);
    }
  } else {
    // Paeth below the first row: the first pixel predicts the byte above.
    for (let i = row; i < row + first; i++) out[i + shift] = data[i] - data[i - rowBytes];
    for (let i = row + bpp; i < end; i++) out[i + shift] = data[i] - paethPredictor(data[i - bpp], data[i - rowBytes], data[i - rowBytes - bpp]);
  }
}

/** The PNG specification's Paeth predictor: of left, above and upper left, the nearest to left + above − upper left. */
function paethPredictor(left: number, above: number, upLeft: number): number {
  // estimate − left is above − upLeft, and so on: the estimate itself is never needed.
  const toLeft = abs(above - upLeft);
  const toAbove = abs(left - upLeft);
  const toUpLeft = abs(left + above - 2 * upLeft);
  // The first of equals in the order left, above, upper left.
  if (toLeft <= toAbove) return toLeft <= toUpLeft ? left : upLeft;
  return toAbove <= toUpLeft ? above : upLeft;
}

/** The file around compressed rows: signature, header, the one IDAT chunk, end. */
function pngFile(image: RgbaImage, compressed: Uint8Array): Buffer {
  const header = Buffer.alloc(13);
  header.writeUInt32BE(image.width, 0);
  header.writeUInt32BE(image.height, 4);
  header[8] = 8; // bits per channel
  header[9] = 6; // colour type: RGBA
  // compression, filter method and interlace: 0 each
  return Buffer.concat([Buffer.from(SIGNATURE), chunk('IHDR', header), chunk('IDAT', compressed), chunk('IEND', new Uint8Array(0))]);
}

/** Encodes an RGBA image as an 8-bit RGBA PNG (deterministic bytes for equal pixels). */
export function encodePng(image: RgbaImage): Buffer {
  return pngFile(image, deflateSync(filterRows(image.data, image.width, image.height), DEFLATE));
}

export function decodePng(bytes: Uint8Array): RgbaImage {
  const png = PNG.sync.read(Buffer.from(bytes.buffer, bytes.byteOffset, bytes.byteLength));
  return { width: png.width, height: png.height, data: new Uint8Array(png.data.buffer, png.data.byteOffset, png.data.length) };
}
