/**
 * Where the 2012 program's corpus lives: `../shared/conformance` beside the repository (or
 * RT_CONFORMANCE_DIR). Tests read it in place and never copy it. In CI a missing corpus is a
 * failure; elsewhere the tests say they are skipped and why.
 */

import { existsSync, readdirSync } from 'node:fs';
import { resolve } from 'node:path';

export const REPO_ROOT = resolve(import.meta.dirname, '../..');
export const CORPUS_DIR = process.env.RT_CONFORMANCE_DIR ?? resolve(REPO_ROOT, '../shared/conformance');
export const corpusPresent = existsSync(resolve(CORPUS_DIR, 'scenes')) && existsSync(resolve(CORPUS_DIR, 'ref'));
export const inCI = process.env.CI === 'true' || process.env.CI === '1';

/** Why corpus tests are skipped here, or null when they run. Throws in CI when the corpus is missing. */
export function corpusSkipReason(): string | null {
  if (corpusPresent) return null;
  const message = `the conformance corpus is not at ${CORPUS_DIR} (set RT_CONFORMANCE_DIR, or put shared/ beside the repository)`;
  if (inCI) throw new Error(`CI=true but ${message}`);
  return message;
}

/** The names of the `.rt` files in `folder`, sorted: the scene folders the tests and digests read. */
export function sceneFileNames(folder: string): string[] {
  return readdirSync(folder)
    .filter((name) => name.endsWith('.rt'))
    .sort();
}
