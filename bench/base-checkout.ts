/**
 * The older checkout a pairing bench compares this tree with (`--parse-against DIR` and the
 * like): DIR resolved and the modules the bench needs from it imported, or, where DIR is not given
 * or lacks one of them, a message naming what it needs and exit code 1.
 */

import { existsSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { pathToFileURL } from 'node:url';

/**
 * The checkout named by `flag`'s value `dir` and its `files` (paths within it) imported, in order;
 * `note` says more of the checkout the bench needs, in the message when it has none.
 */
export async function baseCheckout(flag: string, dir: string | undefined, files: readonly string[], note = ''): Promise<{ readonly dir: string; readonly modules: unknown[] }> {
  const root = resolve(dir ?? '');
  const paths = files.map((file) => join(root, file));
  if (!dir || paths.some((path) => !existsSync(path))) {
    console.error(`${flag} DIR: no checkout at ${dir ? root : '(none given)'} with ${files.join(' and ')}${note ? ` (${note})` : ''}: nothing to compare with`);
    process.exit(1);
  }
  return { dir: root, modules: await Promise.all(paths.map((path) => import(pathToFileURL(path).href))) };
}
