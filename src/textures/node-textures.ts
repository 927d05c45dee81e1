/**
 * Loads textures from disk for Node hosts (the CLI, tests): PNG through pngjs, which honours a
 * PNG's tRNS colour key, and JPEG through jpeg-js. Failures come back as data for the compiler.
 */

import { PNG } from 'pngjs';
import type { TextureLoad, TextureRequest } from '../scene-lang/index.ts';
import { MAX_TEXTURE_FILE_BYTES, NOT_AN_IMAGE, declaredTooLarge, decodeFailure, imageFormat } from './formats.ts';
import { decodeJpeg } from './jpeg.ts';
import { loadNodeAssets } from '../assets/node-assets.ts';

/** Decodes PNG or JPEG bytes, chosen by their signature rather than the file name. */
export function decodeImage(bytes: Uint8Array): TextureLoad {
  const refused = declaredTooLarge(bytes);
  if (refused) return refused;
  try {
    switch (imageFormat(bytes)) {
      case 'png': {
        const png = PNG.sync.read(Buffer.from(bytes.buffer, bytes.byteOffset, bytes.byteLength));
        return { width: png.width, height: png.height, rgba: new Uint8Array(png.data.buffer, png.data.byteOffset, png.data.length) };
      }
      case 'jpeg':
        return decodeJpeg(bytes);
      default:
        return NOT_AN_IMAGE;
    }
  } catch (error) {
    return decodeFailure(error);
  }
}

/**
 * Loads every requested texture, resolving paths against the scene file's folder. With `roots`,
 * only files inside one of those folders are read (see `loadNodeAssets`).
 */
export function loadTextures(
  requests: readonly TextureRequest[],
  sceneFile: string,
  roots?: readonly string[],
): Promise<Map<string, TextureLoad>> {
  return loadNodeAssets({ noun: 'textures', maxBytes: MAX_TEXTURE_FILE_BYTES, decode: decodeImage }, requests, sceneFile, roots);
}
