/**
 * Loads textures from disk for Node hosts (the CLI, tests): PNG through pngjs, which honours a
 * PNG's tRNS colour key, and JPEG through jpeg-js. Failures come back as data for the compiler.
 */

import { readFile } from 'node:fs/promises';
import { dirname, resolve } from 'node:path';
import { PNG } from 'pngjs';
import type { TextureLoad, TextureRequest } from '../scene-lang/index.ts';
import { NOT_AN_IMAGE, decodeFailure, fileTooLarge, imageFormat } from '../textures/formats.ts';
import { decodeJpeg } from '../textures/jpeg.ts';

/** Decodes PNG or JPEG bytes, chosen by their signature rather than the file name. */
export function decodeImage(bytes: Uint8Array): TextureLoad {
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

/** Loads every requested texture, resolving paths against the scene file's folder. */
export async function loadTextures(requests: readonly TextureRequest[], sceneFile: string): Promise<Map<string, TextureLoad>> {
  const loads = new Map<string, TextureLoad>();
  const folder = dirname(sceneFile);
  await Promise.all(
    requests.map(async ({ path }) => {
      const file = resolve(folder, path);
      try {
        const bytes = await readFile(file);
        loads.set(path, fileTooLarge(bytes.length) ?? decodeImage(bytes));
      } catch (error) {
        const code = (error as NodeJS.ErrnoException).code;
        loads.set(path, { error: code === 'ENOENT' ? `no file at ${file}` : `it could not be read (${(error as Error).message})` });
      }
    }),
  );
  return loads;
}
