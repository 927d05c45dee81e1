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

/**
 * The rows, each behind its filter byte. A row takes the filter (None, Sub, Up, Average, Paeth)
 * whose differences, taken as signed numbers and not modulo 256, have the least sum of absolute
 * values, the first of equals: pngjs's rule, which decides the bytes.
 */
function filterRows(data: Uint8Array, width: number, height: number): Uint8Array {
  const rowBytes = width * BYTES_PER_PIXEL;
  const out = new Uint8Array((rowBytes + 1) * height);
  const bpp = BYTES_PER_PIXEL;
  for (let y = 0, row = 0, at = 0; y < height; y++, row += rowBytes, at += rowBytes + 1) {
    const hasUp = y > 0;
    let none = 0, sub = 0, up = 0, average = 0, paeth = 0;
    for (let x = 0; x < rowBytes; x++) {
      const value = data[row + x];
      const left = x >= bpp ? data[row + x - bpp] : 0;
      const above = hasUp ? data[row + x - rowBytes] : 0;
      const upLeft = hasUp && x >= bpp ? data[row + x - rowBytes - bpp] : 0;
      none += value;
      sub += Math.abs(value - left);
      up += Math.abs(value - above);
      average += Math.abs(value - ((left + above) >> 1));
      paeth += Math.abs(value - paethPredictor(left, above, upLeft));
    }
    let filter = 0, least = none;
    if (sub < least) (filter = 1), (least = sub);
    if (up < least) (filter = 2), (least = up);
    if (average < least) (filter = 3), (least = average);
    if (paeth < least) filter = 4;
    out[at] = filter;
    for (let x = 0; x < rowBytes; x++) {
      const value = data[row + x];
      const left = x >= bpp ? data[row + x - bpp] : 0;
      const above = hasUp ? data[row + x - rowBytes] : 0;
      let predicted = 0;
      if (filter === 1) predicted = left;
      else if (filter === 2) predicted = above;
      else if (filter === 3) predicted = (left + above) >> 1;
      else if (filter === 4) predicted = paethPredictor(left, above, hasUp && x >= bpp ? data[row + x - rowBytes - bpp] : 0);
      out[at + 1 + x] = value - predicted; // stored modulo 256
    }
  }
  return out;
}

/** The PNG specification's Paeth predictor: of left, above and upper left, the nearest to left + above − upper left. */
function paethPredictor(left: number, above: number, upLeft: number): number {
  const estimate = left + above - upLeft;
  const toLeft = Math.abs(estimate - left);
  const toAbove = Math.abs(estimate - above);
  const toUpLeft = Math.abs(estimate - upLeft);
  if (toLeft <= toAbove && toLeft <= toUpLeft) return left;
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
