/**
 * Writes the digests of `tests/support/compile-digests.ts` for the tree at TREE (default: this
 * one) as JSON to stdout: `npx tsx scripts/compile-digests.ts [TREE]`. The cases come from this
 * checkout's tests; the compiler from TREE's `src/`.
 *
 * `tests/support/compile-digests.json` was made before the compile stage's speed work of issue
 * 19's fourth pass, at a6aebb1. Regenerate it only on purpose (a change meant to alter compiled
 * scenes or their diagnostics), and say so in the commit.
 */

import { execFileSync } from 'node:child_process';
import { resolve } from 'node:path';
import { pathToFileURL } from 'node:url';
import { compileDigests, type CompileModules } from '../tests/support/compile-digests.ts';
import { caseHelpers } from '../tests/support/compile-digest-cases.ts';
import { CORPUS_DIR, corpusPresent } from '../tests/support/shared.ts';

const tree = resolve(process.argv[2] ?? '.');
const load = (path: string) => import(pathToFileURL(resolve(tree, path)).href);
const [sceneLang, textures, meshes] = await Promise.all([load('src/scene-lang/index.ts'), load('src/textures/node-textures.ts'), load('src/meshes/node-meshes.ts')]);
const modules = { ...sceneLang, ...textures, ...meshes } as CompileModules;
if (!corpusPresent) throw new Error(`the corpus is not at ${CORPUS_DIR}: its scenes are among the cases`);
const digests = await compileDigests(modules, CORPUS_DIR, caseHelpers);
const commit = execFileSync('git', ['rev-parse', '--short', 'HEAD'], { cwd: tree, encoding: 'utf8' }).trim();
const about = `SHA-256 of each case's compiled scene and diagnostics (tests/support/compile-digests.ts), compiled at ${commit}; made by scripts/compile-digests.ts`;
console.log(JSON.stringify({ about, digests }, null, 1));
