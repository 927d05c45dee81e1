/**
 * Reads the files a scene names from disk for Node hosts (the CLI, tests), every kind by one rule:
 * a path resolves against the scene file's folder; with `roots`, only files inside one of those
 * folders are read (a scene from elsewhere must not read `../../etc/passwd`), symbolic links
 * resolved; a file past its kind's size limit is refused before it is read. Failures come back as
 * data for the compiler.
 */

import { readFile, realpath, stat } from 'node:fs/promises';
import { dirname, isAbsolute, relative, resolve } from 'node:path';
import { fileTooLarge, type AssetFailure, type AssetKind } from '../assets/asset-kind.ts';

/** `file` with its symbolic links resolved, or as given when it does not exist. */
async function realFile(file: string): Promise<string> {
  try {
    return await realpath(file);
  } catch {
    return file;
  }
}

/** Why `file` may not be read when files must come from `roots`, or null. */
async function outsideRoots(file: string, roots: readonly string[], noun: string): Promise<AssetFailure | null> {
  const real = await realFile(file);
  for (const root of roots) {
    const within = relative(await realFile(resolve(root)), real);
    if (within !== '' && !within.startsWith('..') && !isAbsolute(within)) return null;
  }
  return { error: `it resolves to ${file}, outside the folders ${noun} are read from (${roots.join(', ')}); allow its folder with --textures` };
}

/**
 * Loads every requested file of one kind, resolving paths against the scene file's folder, keyed
 * by the path as written. Without `roots` any path is read (tests and tools on the project's own scenes).
 */
export async function loadNodeAssets<Load>(
  kind: AssetKind<Load>,
  requests: readonly { readonly path: string }[],
  sceneFile: string,
  roots?: readonly string[],
): Promise<Map<string, Load | AssetFailure>> {
  const loads = new Map<string, Load | AssetFailure>();
  const folder = dirname(sceneFile);
  await Promise.all(
    requests.map(async ({ path }) => {
      const file = resolve(folder, path);
      const refused = roots ? await outsideRoots(file, roots, kind.noun) : null;
      if (refused) {
        loads.set(path, refused);
        return;
      }
      try {
        const tooLarge = fileTooLarge((await stat(file)).size, kind.maxBytes);
        loads.set(path, tooLarge ?? kind.decode(await readFile(file)));
      } catch (error) {
        const code = (error as NodeJS.ErrnoException).code;
        loads.set(path, { error: code === 'ENOENT' ? `no file at ${file}` : `it could not be read (${(error as Error).message})` });
      }
    }),
  );
  return loads;
}
