/**
 * Writes the digests of `tests/support/edge-digests.ts` for the tree at TREE (default: this one)
 * to stdout as JSON: `npx tsx scripts/edge-digests.ts TREE ENGINE [ENGINE…]`, run from TREE (whose
 * node_modules and built kernel it uses). With two engines, they must agree on every case.
 *
 * `tests/support/edge-digests.json` was made from d4e19e2's checkout, where the JavaScript tracer
 * still was, with both of its engines:
 *   cd /path/to/d4e19e2 && npx tsx /path/to/this/scripts/edge-digests.ts . javascript kernel
 * Regenerate it only on purpose (a change meant to alter these images), and say so in the commit.
 */

import { execFileSync } from 'node:child_process';
import { resolve } from 'node:path';
import { pathToFileURL } from 'node:url';
import { edgeCases, edgeDigest, type TracerModules } from '../tests/support/edge-digests.ts';

const [treeArg = '.', ...engines] = process.argv.slice(2);
if (engines.length === 0) throw new Error('usage: tsx scripts/edge-digests.ts TREE ENGINE [ENGINE…]');
const tree = resolve(treeArg);
const load = (path: string) => import(pathToFileURL(resolve(tree, path)).href);
const [sceneLang, tracer, generate, meshScenes] = await Promise.all([load('src/scene-lang/index.ts'), load('src/tracer/index.ts'), load('src/meshes/generate.ts'), load('tests/support/mesh-scenes.ts')]);
const modules = { ...sceneLang, ...tracer, ...generate, ...meshScenes } as TracerModules;
const digests: Record<string, unknown> = {};
for (const [name, make] of Object.entries(edgeCases(modules))) {
  const packed = make();
  const [first, ...others] = engines.map((engine) => edgeDigest(modules, packed, engine));
  for (const [i, other] of others.entries()) {
    if (other.samples !== first.samples || other.ids !== first.ids) throw new Error(`${name}: ${engines[i + 1]} does not trace ${engines[0]}'s samples and ids`);
  }
  digests[name] = first;
}
const commit = execFileSync('git', ['rev-parse', '--short', 'HEAD'], { cwd: tree, encoding: 'utf8' }).trim();
const about = `SHA-256 of the samples and item ids of every tile of the edge scenes (tests/support/edge-digests.ts), traced at ${commit} by ${engines.join(' and ')}, which agreed; made by scripts/edge-digests.ts`;
console.log(JSON.stringify({ about, digests }, null, 1));
