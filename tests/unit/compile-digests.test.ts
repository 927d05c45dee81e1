/**
 * The compiled scenes pinned to exact values: every column, every scalar and every diagnostic of
 * each case of `tests/support/compile-digests.ts` (project, corpus and fuzz scenes, bad inputs,
 * generated scenes edited and compiled again with a cache) must give the SHA-256 frozen in
 * `tests/support/compile-digests.json`, taken at a6aebb1 before the compile stage's speed work.
 * How to make them again on purpose: the header of `scripts/compile-digests.ts`.
 */

import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import * as sceneLang from '../../src/scene-lang/index.ts';
import { loadMeshes } from '../../src/meshes/node-meshes.ts';
import { loadTextures } from '../../src/textures/node-textures.ts';
import { COMPILE_DIGESTS_FILE, compileDigests, type CompileModules } from '../support/compile-digests.ts';
import { caseHelpers } from '../support/compile-digest-cases.ts';
import { CORPUS_DIR, corpusSkipReason } from '../support/shared.ts';

const frozen = (JSON.parse(readFileSync(COMPILE_DIGESTS_FILE, 'utf8')) as { digests: Record<string, string> }).digests;
const withCorpus = corpusSkipReason() === null;
const modules = { ...sceneLang, loadTextures, loadMeshes } as unknown as CompileModules;

describe('the compiled scenes', () => {
  it('give every column, value and diagnostic of a6aebb1, case by case', { timeout: 60_000 }, async () => {
    const digests = await compileDigests(modules, withCorpus ? CORPUS_DIR : null, caseHelpers);
    const expected = withCorpus ? frozen : Object.fromEntries(Object.entries(frozen).filter(([name]) => !name.startsWith('corpus/')));
    // More than the project's scenes: the corpus (when present), the fuzz, edited and generated cases.
    expect(Object.keys(digests).length).toBeGreaterThan(35);
    expect(digests).toEqual(expected);
  });
});
