/**
 * The fuzzer's engine, shared by `npm run fuzz` and the fixed-seed round in `npm test`: the seed
 * scenes, a run of cases, and minimising a failing case.
 */

import { existsSync, readFileSync, readdirSync } from 'node:fs';
import { join } from 'node:path';
import { CORPUS_DIR, REPO_ROOT } from '../support/shared.ts';
import { makeCase } from './mutate.ts';
import { checkCase, type CaseFault } from './pipeline.ts';

/** Where minimised failing cases are kept as regression scenes; they are seeds too. */
export const REGRESSIONS_DIR = join(REPO_ROOT, 'tests/fuzz/regressions');

function scenesIn(folder: string): string[] {
  if (!existsSync(folder)) return [];
  return readdirSync(folder)
    .filter((name) => name.endsWith('.rt'))
    .sort()
    .map((name) => readFileSync(join(folder, name), 'utf8'));
}

/** The seeds: the 2012 corpus (when present), the project's scenes, and the regression scenes. */
export function loadSeeds(): string[] {
  return [...scenesIn(join(CORPUS_DIR, 'scenes')), ...scenesIn(join(REPO_ROOT, 'scenes')), ...scenesIn(REGRESSIONS_DIR)];
}

export interface FuzzFailure {
  readonly index: number;
  readonly text: string;
  readonly fault: CaseFault;
}

/** Runs cases [from, from + count) of the run seeded `seed`, in this thread; reports each failing case. */
export function runCases(seeds: readonly string[], seed: number, from: number, count: number, onFailure: (failure: FuzzFailure) => void): void {
  for (let index = from; index < from + count; index++) {
    const text = makeCase(seeds, seed, index);
    const fault = checkCase(text);
    if (fault) onFailure({ index, text, fault });
  }
}

/**
 * Deletes lines (blocks of lines first, then single ones) while the case still fails the same
 * way, so a regression scene shows only what matters.
 */
export async function minimise(text: string, kind: CaseFault['kind'], check: (text: string) => Promise<CaseFault | null> | CaseFault | null): Promise<string> {
  let current = text.split('\n');
  for (let chunk = Math.max(1, current.length >> 1); chunk >= 1; chunk >>= 1) {
    let changed = true;
    while (changed) {
      changed = false;
      for (let at = 0; at < current.length; at += chunk) {
        const candidate = [...current.slice(0, at), ...current.slice(at + chunk)];
        if (candidate.length === current.length) continue;
        const fault = await check(candidate.join('\n'));
        if (fault && fault.kind === kind) {
          current = candidate;
          changed = true;
          at -= chunk;
        }
      }
    }
  }
  return current.join('\n');
}
