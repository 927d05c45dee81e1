/**
 * The scenes a command line names: files as given (of any extension), folders as every `.rt`
 * file in them (not their subfolders), and glob patterns (`*`, `?`, `[…]` within a name, `**`
 * for any depth) for shells and CI steps that pass them quoted, as the `.rt` files they match
 * (and those of the folders they match). Sorted within each argument, so a run's order and
 * its report's are the same every time.
 */

import { readdir, stat } from 'node:fs/promises';
import { join, sep } from 'node:path';

/** The extension of scene files. */
export const SCENE_EXTENSION = '.rt';

const GLOB_CHARACTERS = /[*?[]/;

/** A regular expression for one path segment of a glob (`*` and `?` stop at a separator). */
function segmentPattern(segment: string): RegExp {
  let source = '';
  for (let i = 0; i < segment.length; i++) {
    const c = segment[i];
    if (c === '*') source += '[^/]*';
    else if (c === '?') source += '[^/]';
    else if (c === '[') {
      const close = segment.indexOf(']', i + 2);
      if (close < 0) source += '\\[';
      else {
        const body = segment.slice(i + 1, close).replace(/\\/g, '\\\\');
        source += `[${body.startsWith('!') ? `^${body.slice(1)}` : body}]`;
        i = close;
      }
    } else source += c.replace(/[.+^${}()|\\]/g, '\\$&');
  }
  return new RegExp(`^${source}$`);
}

async function isDirectory(path: string): Promise<boolean> {
  try {
    return (await stat(path)).isDirectory();
  } catch {
    return false;
  }
}

async function entries(folder: string): Promise<{ name: string; folder: boolean }[]> {
  try {
    const found = await readdir(folder, { withFileTypes: true });
    return Promise.all(found.map(async (entry) => ({ name: entry.name, folder: entry.isDirectory() || (entry.isSymbolicLink() && (await isDirectory(join(folder, entry.name)))) })));
  } catch {
    return [];
  }
}

/** Every path under `base` that matches the glob's segments (dot files only when named so). */
async function matchGlob(base: string, segments: readonly string[]): Promise<string[]> {
  if (segments.length === 0) return [base];
  const [segment, ...rest] = segments;
  if (!GLOB_CHARACTERS.test(segment)) {
    const next = base === '' ? segment : join(base, segment);
    if (rest.length === 0) {
      try {
        await stat(next);
        return [next];
      } catch {
        return [];
      }
    }
    return matchGlob(next, rest);
  }
  const here = await entries(base === '' ? '.' : base);
  const matches: string[] = [];
  if (segment === '**') {
    matches.push(...(await matchGlob(base, rest)));
    for (const entry of here) if (entry.folder && !entry.name.startsWith('.')) matches.push(...(await matchGlob(join(base, entry.name), segments)));
    return matches;
  }
  const pattern = segmentPattern(segment);
  for (const entry of here) {
    if (entry.name.startsWith('.') && !segment.startsWith('.')) continue;
    if (!pattern.test(entry.name)) continue;
    if (rest.length === 0 || entry.folder) matches.push(...(await matchGlob(join(base, entry.name), rest)));
  }
  return matches;
}

/** The `.rt` files directly in `folder`, sorted. */
async function scenesIn(folder: string): Promise<string[]> {
  return (await entries(folder)).filter((entry) => !entry.folder && entry.name.endsWith(SCENE_EXTENSION)).map((entry) => join(folder, entry.name)).sort();
}

/**
 * The scene files the arguments name, in order and without repeats; or why an argument names
 * none (a glob that matches no `.rt` file, a folder with no scene in it). A file that does not exist
 * is kept: reading it fails with its own message, like any other scene that cannot be read.
 */
export async function expandScenePaths(args: readonly string[]): Promise<string[] | { readonly error: string }> {
  const scenes: string[] = [];
  const seen = new Set<string>();
  const add = (path: string) => {
    if (!seen.has(path)) scenes.push(path);
    seen.add(path);
  };
  for (const arg of args) {
    if (GLOB_CHARACTERS.test(arg)) {
      const absolute = arg.startsWith(sep);
      const found = (await matchGlob(absolute ? sep : '', arg.split(/[\\/]+/).filter((s) => s !== ''))).sort();
      const files = [];
      for (const path of found) {
        // A glob picks scenes as a folder does: `scenes/*` skips the notes and images beside them.
        if (await isDirectory(path)) files.push(...(await scenesIn(path)));
        else if (path.endsWith(SCENE_EXTENSION)) files.push(path);
      }
      if (files.length === 0) return { error: `no scene matches ${arg}` };
      files.forEach(add);
    } else if (await isDirectory(arg)) {
      const found = await scenesIn(arg);
      if (found.length === 0) return { error: `${arg} is a folder with no ${SCENE_EXTENSION} file in it` };
      found.forEach(add);
    } else add(arg);
  }
  return scenes;
}
