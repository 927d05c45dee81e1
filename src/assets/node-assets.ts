/**
 * Reads the files a scene names from disk for Node hosts (the CLI, tests), every kind by one rule:
 * a path resolves against the scene file's folder; with `roots`, only files inside one of those
 * folders are read (a scene from elsewhere must not read `../../etc/passwd`), symbolic links
 * resolved; a file past its kind's size limit is refused before it is read. Failures come back as
 * data for the compiler.
 */

import { lstat, readFile, realpath, stat } from 'node:fs/promises';
import { dirname, isAbsolute, relative, resolve, sep } from 'node:path';
import { fileTooLarge, type AssetFailure, type AssetKind } from '../assets/asset-kind.ts';

/** `file` with its symbolic links resolved, or as given when it does not exist. */
async function realFile(file: string): Promise<string> {
  try {
    return await realpath(file);
  } catch {
    return file;
  }
}

const isInside = (folder: string, path: string) => {
  const within = relative(folder, path);
  return within !== '' && !within.startsWith('..') && !isAbsolute(within);
};

/**
 * The symbolic link on the way to `file` (below one of `roots`, as written) whose target is
 * outside every real root, and that target; null when no link leads out.
 */
async function linkLeadingOut(file: string, roots: readonly string[], realRoots: readonly string[]): Promise<{ link: string; target: string } | null> {
  const parts = file.split(sep);
  for (let end = 2; end <= parts.length; end++) {
    const prefix = parts.slice(0, end).join(sep);
    if (!roots.some((root) => isInside(resolve(root), prefix))) continue;
    const isLink = await lstat(prefix).then((s) => s.isSymbolicLink(), () => false);
    if (!isLink) continue;
    const target = await realFile(prefix);
    if (!realRoots.some((root) => isInside(root, target) || root === target)) return { link: prefix, target };
  }
  return null;
}

/**
 * Why `file` may not be read when files must come from `roots`, or null. A link out of the roots
 * is named with its target, and the message says which folder to allow, since asset folders
 * shared through links are common.
 */
async function outsideRoots(file: string, roots: readonly string[], noun: string, sceneFolder: string): Promise<AssetFailure | null> {
  const real = await realFile(file);
  const realRoots = await Promise.all(roots.map((root) => realFile(resolve(root))));
  if (realRoots.some((root) => isInside(root, real))) return null;
  const from = `outside the folders ${noun} are read from (${roots.join(', ')})`;
  const link = await linkLeadingOut(file, roots, realRoots);
  if (link) {
    const name = isInside(sceneFolder, link.link) ? relative(sceneFolder, link.link) : link.link;
    const allow = (await stat(link.target).then((s) => s.isDirectory(), () => false)) ? link.target : dirname(link.target);
    return { error: `${name} is a link to ${link.target}, ${from}; allow it with --textures ${allow}` };
  }
  return { error: `it resolves to ${real}, ${from}; allow its folder with --textures` };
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
      const refused = roots ? await outsideRoots(file, roots, kind.noun, folder) : null;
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
