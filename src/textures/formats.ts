/**
 * What the Node and browser hosts agree on when they read a texture file: its format, known by
 * its signature rather than its name, the largest file read, and the words of a failure.
 */

import type { TextureLoad } from '../scene-lang/index.ts';

/** Largest texture file read, in bytes; a bigger one is refused before decoding. */
const MAX_TEXTURE_FILE_BYTES = 64 * 1024 * 1024;

/** Why a file of `length` bytes is not read, or null when it may be. */
export function fileTooLarge(length: number): TextureLoad | null {
  return length > MAX_TEXTURE_FILE_BYTES ? { error: `the file is ${length} bytes, more than the limit of ${MAX_TEXTURE_FILE_BYTES}` } : null;
}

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
