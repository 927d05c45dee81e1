/**
 * Loads textures from disk for Node hosts (the CLI, tests): PNG through pngjs, which honours a
 * PNG's tRNS colour key, and JPEG through jpeg-js. Failures come back as data for the compiler.
 */

import { readFile } from 'node:fs/promises';
import { dirname, resolve } from 'node:path';
import jpeg from 'jpeg-js';
import { PNG } from 'pngjs';
import type { TextureLoad, TextureRequest } from '../scene-lang/index.ts';
import { MAX_TEXTURE_SIDE } from '../scene-lang/index.ts';

/** Largest texture file read, in bytes; a bigger one is refused before decoding. */
const MAX_TEXTURE_FILE_BYTES = 64 * 1024 * 1024;

/** Decodes PNG or JPEG bytes, chosen by their signature rather than the file name. */
export function decodeImage(bytes: Uint8Array): TextureLoad {
  try {
    const buffer = Buffer.from(bytes.buffer, bytes.byteOffset, bytes.byteLength);
    if (buffer.length >= 8 && buffer.readUInt32BE(0) === 0x89504e47) {
      const png = PNG.sync.read(buffer);
      return { width: png.width, height: png.height, rgba: new Uint8Array(png.data.buffer, png.data.byteOffset, png.data.length) };
    }
    if (buffer.length >= 3 && buffer[0] === 0xff && buffer[1] === 0xd8 && buffer[2] === 0xff) {
      const image = jpeg.decode(buffer, {
        useTArray: true,
        formatAsRGBA: true,
        maxResolutionInMP: (MAX_TEXTURE_SIDE * MAX_TEXTURE_SIDE) / 1e6,
        maxMemoryUsageInMB: 1024,
      });
      return { width: image.width, height: image.height, rgba: image.data };
    }
    return { error: 'it is neither a PNG nor a JPEG file' };
  } catch (error) {
    return { error: `it could not be decoded (${(error as Error).message})` };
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
        if (bytes.length > MAX_TEXTURE_FILE_BYTES) {
          loads.set(path, { error: `the file is ${bytes.length} bytes, more than the limit of ${MAX_TEXTURE_FILE_BYTES}` });
          return;
        }
        loads.set(path, decodeImage(bytes));
      } catch (error) {
        const code = (error as NodeJS.ErrnoException).code;
        loads.set(path, { error: code === 'ENOENT' ? `no file at ${file}` : `it could not be read (${(error as Error).message})` });
      }
    }),
  );
  return loads;
}
