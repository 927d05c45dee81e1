/**
 * Writes the digests of `tests/support/parse-digests.ts` for the parser of the tree at TREE
 * (default: this one) to stdout as JSON: `npx tsx scripts/parse-digests.ts TREE`.
 *
 * `tests/support/parse-digests.json` was made at a6aebb1, before the parser was rewritten for
 * speed (issue 19), with the corpus present:
 *   npx tsx scripts/parse-digests.ts /path/to/a6aebb1 > tests/support/parse-digests.json
 * Regenerate it only on purpose (a change meant to alter what the parser reads), and say so in the commit.
 */

import { execFileSync } from 'node:child_process';
import { resolve } from 'node:path';
import { pathToFileURL } from 'node:url';
import { parseCases, parseDigest } from '../tests/support/parse-digests.ts';

const tree = resolve(process.argv[2] ?? '.');
const { parse } = await import(pathToFileURL(resolve(tree, 'src/scene-lang/index.ts')).href);
const digests: Record<string, string> = {};
for (const [name, texts] of Object.entries(parseCases())) digests[name] = parseDigest(parse, texts);
const commit = execFileSync('git', ['rev-parse', '--short', 'HEAD'], { cwd: tree, encoding: 'utf8' }).trim();
const about = `SHA-256 of the JSON of the parse of each case of tests/support/parse-digests.ts, parsed at ${commit}; made by scripts/parse-digests.ts`;
console.log(JSON.stringify({ about, digests }, null, 1));
