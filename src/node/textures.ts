/**
 * Loads textures from disk for Node hosts (the CLI, tests): PNG through pngjs, which honours a
 * PNG's tRNS colour key, and JPEG through jpeg-js. Failures come back as data for the compiler.
 */

import { readFile, realpath } from 'node:fs/promises';
import { dirname, isAbsolute, relative, resolve } from 'node:path';
import { PNG } from 'pngjs';
import type { TextureLoad, TextureRequest } from '../scene-lang/index.ts';
import { NOT_AN_IMAGE, declaredTooLarge, decodeFailure, fileTooLarge, imageFormat } from '../textures/formats.ts';
import { decodeJpeg } from '../textures/jpeg.ts';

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

/** `file` with its symbolic links resolved, or as given when it does not exist. */
async function realFile(file: string): Promise<string> {
  try {
    return await realpath(file);
  } catch {
    return file;
  }
}

/** Why `file` may not be read as a texture when textures must come from `roots`, or null. */
async function outsideRoots(file: string, roots: readonly string[]): Promise<TextureLoad | null> {
  const real = await realFile(file);
  for (const root of roots) {
    const within = relative(await realFile(resolve(root)), real);
    if (within !== '' && !within.startsWith('..') && !isAbsolute(within)) return null;
  }
  return { error: `it resolves to ${file}, outside the folders textures are read from (${roots.join(', ')}); allow its folder with --textures` };
}

/**
 * Loads every requested texture, resolving paths against the scene file's folder. With `roots`,
 * only files inside one of those folders are read (a scene from elsewhere must not read
 * `../../etc/passwd`); without, any path is (tests and tools on the project's own scenes).
 */
export async function loadTextures(
  requests: readonly TextureRequest[],
  sceneFile: string,
  roots?: readonly string[],
): Promise<Map<string, TextureLoad>> {
  const loads = new Map<string, TextureLoad>();
  const folder = dirname(sceneFile);
  await Promise.all(
    requests.map(async ({ path }) => {
      const file = resolve(folder, path);
      const refused = roots ? await outsideRoots(file, roots) : null;
      if (refused) {
        loads.set(path, refused);
        return;
      }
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
