/**
 * What the Node and browser hosts agree on when they read a texture file: its format, known by
 * its signature rather than its name, the largest file read, and the words of a failure.
 */

import { MAX_TEXTURE_SIDE, type TextureLoad } from '../scene-lang/index.ts';

/** Largest texture file read, in bytes; a bigger one is refused before decoding. */
export const MAX_TEXTURE_FILE_BYTES = 64 * 1024 * 1024;

export type ImageFormat = 'png' | 'jpeg';

/** The format of an image file by its first bytes, or null for neither PNG nor JPEG. */
export function imageFormat(bytes: Uint8Array): ImageFormat | null {
  if (bytes.length >= 8 && bytes[0] === 0x89 && bytes[1] === 0x50 && bytes[2] === 0x4e && bytes[3] === 0x47) return 'png';
  if (bytes.length >= 3 && bytes[0] === 0xff && bytes[1] === 0xd8 && bytes[2] === 0xff) return 'jpeg';
  return null;
}

export const NOT_AN_IMAGE: TextureLoad = { error: 'it is neither a PNG nor a JPEG file' };

/** A decoder's exception, as the compiler reports it. */
export function decodeFailure(error: unknown): TextureLoad {
  return { error: `it could not be decoded (${(error as Error)?.message ?? String(error)})` };
}

/** Width and height as a PNG's IHDR or a JPEG's first frame header states them, or null when the header cannot be read. */
export function declaredSize(bytes: Uint8Array): { width: number; height: number } | null {
  const format = imageFormat(bytes);
  const u16 = (at: number) => (bytes[at] << 8) | bytes[at + 1];
  if (format === 'png') {
    // Signature (8), IHDR length (4) and type (4), then width and height, 4 bytes each, big-endian.
    if (bytes.length < 24) return null;
    const u32 = (at: number) => ((bytes[at] << 24) | (bytes[at + 1] << 16) | (bytes[at + 2] << 8) | bytes[at + 3]) >>> 0;
    return { width: u32(16), height: u32(20) };
  }
  if (format === 'jpeg') {
    let at = 2;
    while (at + 3 < bytes.length) {
      if (bytes[at] !== 0xff) return null;
      const marker = bytes[at + 1];
      if (marker === 0xff) {
        at++; // fill byte
        continue;
      }
      // Markers without a length: RSTn, SOI, EOI, TEM.
      if ((marker >= 0xd0 && marker <= 0xd9) || marker === 0x01) {
        at += 2;
        continue;
      }
      // SOF0–SOF15, except DHT (C4), JPG (C8) and DAC (CC): length, precision, height, width.
      if (marker >= 0xc0 && marker <= 0xcf && marker !== 0xc4 && marker !== 0xc8 && marker !== 0xcc) {
        return at + 8 < bytes.length ? { width: u16(at + 7), height: u16(at + 5) } : null;
      }
      at += 2 + u16(at + 2);
    }
  }
  return null;
}

/**
 * Why an image is not decoded because of the size its header claims, or null. Checked before
 * decoding, so a small file claiming 100000×100000 texels costs no allocation.
 */
export function declaredTooLarge(bytes: Uint8Array): TextureLoad | null {
  const size = declaredSize(bytes);
  if (!size || (size.width <= MAX_TEXTURE_SIDE && size.height <= MAX_TEXTURE_SIDE)) return null;
  return { error: `its header says ${size.width}×${size.height} texels, more than the limit of ${MAX_TEXTURE_SIDE} on a side; it was not decoded` };
}
