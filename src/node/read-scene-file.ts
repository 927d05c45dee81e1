/**
 * Reading a scene file for the CLI: bounded in size, and UTF-8 or refused with the place of the
 * first byte that is not (Node's own decoding would turn it silently into U+FFFD).
 */

import { readFile, stat } from 'node:fs/promises';
import { MAX_SCENE_LENGTH } from '../scene-lang/index.ts';

export type SceneFileRead =
  | { readonly text: string }
  /** Why the file was not read; `line` and `column` (1-based) when the problem has a place. */
  | { readonly error: string; readonly line?: number; readonly column?: number };

/** Offset of the first byte that is not part of a well-formed UTF-8 sequence, or −1. */
export function firstInvalidUtf8(bytes: Uint8Array): number {
  let i = 0;
  while (i < bytes.length) {
    const b = bytes[i];
    if (b < 0x80) {
      i++;
      continue;
    }
    // Lead byte → sequence length and the allowed range of the second byte (no overlongs, no surrogates, ≤ U+10FFFF).
    let length: number, low = 0x80, high = 0xbf;
    if (b >= 0xc2 && b <= 0xdf) length = 2;
    else if (b >= 0xe0 && b <= 0xef) {
      length = 3;
      if (b === 0xe0) low = 0xa0;
      if (b === 0xed) high = 0x9f;
    } else if (b >= 0xf0 && b <= 0xf4) {
      length = 4;
      if (b === 0xf0) low = 0x90;
      if (b === 0xf4) high = 0x8f;
    } else return i;
    for (let k = 1; k < length; k++) {
      const c = bytes[i + k];
      if (c === undefined) return i;
      if (k === 1 ? c < low || c > high : c < 0x80 || c > 0xbf) return i;
    }
    i += length;
  }
  return -1;
}

export async function readSceneFile(file: string): Promise<SceneFileRead> {
  let bytes: Uint8Array;
  try {
    const { size } = await stat(file);
    if (size > MAX_SCENE_LENGTH) return { error: `the file is ${size} bytes, more than the limit of ${MAX_SCENE_LENGTH} for a scene; it was not read` };
    bytes = await readFile(file);
  } catch (error) {
    return { error: `cannot read the scene: ${(error as Error).message}` };
  }
  const invalid = firstInvalidUtf8(bytes);
  if (invalid >= 0) {
    const before = new TextDecoder().decode(bytes.subarray(0, invalid));
    const line = before.split('\n').length;
    const column = before.length - (before.lastIndexOf('\n') + 1) + 1;
    const byte = bytes[invalid].toString(16).toUpperCase().padStart(2, '0');
    return { error: `the scene is not UTF-8 text: byte 0x${byte} here does not belong to a character; save it as UTF-8`, line, column };
  }
  return { text: new TextDecoder().decode(bytes) };
}
