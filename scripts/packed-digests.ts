/**
 * Writes the digests of `tests/support/packed-digests.ts` for this tree to stdout as JSON:
 * `npx tsx scripts/packed-digests.ts > tests/support/packed-digests.json`.
 *
 * The file was made at a6aebb1, before the packer was made faster (branch pack-speed), so that the
 * faster packer is held to the bytes of the one it replaced; made again when the mesh hierarchy's
 * nodes became up to four blocks (mesh-collapse.ts), which changed the four mesh scenes' digests
 * and no other. Regenerate it only on purpose (a
 * change meant to alter the layout or what it holds), and say so in the commit.
 */

import { execFileSync } from 'node:child_process';
import { packScene } from '../src/tracer/index.ts';
import { REPO_ROOT } from '../tests/support/shared.ts';
import { packedCases, packedDigest } from '../tests/support/packed-digests.ts';

const digests: Record<string, unknown> = {};
for (const [name, scene] of await packedCases()) digests[name] = packedDigest(packScene, await scene());
const commit = execFileSync('git', ['rev-parse', '--short', 'HEAD'], { cwd: REPO_ROOT, encoding: 'utf8' }).trim();
const about = `SHA-256 of the packed buffers of the cases of tests/support/packed-digests.ts, packed at ${commit}; made by scripts/packed-digests.ts`;
console.log(JSON.stringify({ about, digests }, null, 1));
