/**
 * `npm run bench -- --mesh-build-against DIR [--rounds N]`: the terrain's hierarchy build
 * (`buildMeshHierarchy`, 999 698 triangles, one thread) of this tree against an older checkout's
 * at DIR, alternating in one process (each round one then the other, the order flipped every
 * round), so that a shared machine's load falls on both alike. Each build is timed by the clock
 * and by this process's CPU time; the first build of each is a warm-up, not counted. The two
 * must write the same bytes (nodes, leaf-ordered triangles, bounds), or the bench says so and
 * fails. Prints each tree's medians, then one JSON document.
 */

import { createHash } from 'node:crypto';
import { loadavg } from 'node:os';
import type { TriangleMesh } from '../src/scene-lang/index.ts';
import { buildMeshHierarchy, type MeshHierarchy } from '../src/tracer/pack/mesh-bvh.ts';
import { median } from './median.ts';
import { roundOrder, timed } from './timing.ts';
import { terrainMesh } from './terrain.ts';
import { argumentTaker } from './bench-args.ts';
import { baseCheckout } from './base-checkout.ts';

const args = process.argv.slice(2);
const { option } = argumentTaker(args);
const checkout = await baseCheckout('--mesh-build-against', option('--mesh-build-against'), ['src/tracer/pack/mesh-bvh.ts']);
const baseDir = checkout.dir;
const rounds = Number(option('--rounds') ?? 9);
const baseBuild = (checkout.modules[0] as { buildMeshHierarchy(mesh: TriangleMesh): MeshHierarchy }).buildMeshHierarchy;
const builds = { this: buildMeshHierarchy, base: baseBuild };
type Tree = keyof typeof builds;

/** The SHA-256 of what a build writes. */
function digest(hierarchy: MeshHierarchy): string {
  const { nodes, triangles, bounds } = hierarchy;
  return createHash('sha256')
    .update(new Uint8Array(nodes))
    .update(new Uint8Array(triangles.buffer, triangles.byteOffset, triangles.byteLength))
    .update(new Uint8Array(bounds.buffer, bounds.byteOffset, bounds.byteLength))
    .digest('hex');
}

const mesh = terrainMesh();
const digests = { this: digest(builds.this(mesh)), base: digest(builds.base(mesh)) };
if (digests.this !== digests.base) {
  console.error(`the two builds write different bytes (this tree ${digests.this.slice(0, 16)}, ${baseDir} ${digests.base.slice(0, 16)})`);
  process.exit(1);
}
const times: Record<Tree, { wall: number[]; cpu: number[] }> = { this: { wall: [], cpu: [] }, base: { wall: [], cpu: [] } };
const loadBefore = loadavg()[0];
for (let round = 0; round < rounds; round++) {
  for (const tree of roundOrder<Tree>(round, ['base', 'this'])) {
    const build = timed(() => builds[tree](mesh));
    times[tree].wall.push(build.wallMs);
    times[tree].cpu.push(build.cpuMs);
  }
}
const summary = (tree: Tree) => ({ wallMs: median(times[tree].wall), cpuMs: median(times[tree].cpu), bestMs: Math.min(...times[tree].wall) });
const result = { triangles: mesh.triangles.length / 3, rounds, load: [loadBefore, loadavg()[0]], this: summary('this'), base: summary('base') };
console.log(`terrain hierarchy build, ${result.triangles} triangles, ${rounds} alternating rounds, load ${loadBefore.toFixed(1)} → ${loadavg()[0].toFixed(1)}; the same bytes`);
for (const tree of ['this', 'base'] as const) {
  const { wallMs, cpuMs, bestMs } = result[tree];
  console.log(`${tree === 'this' ? 'this tree' : baseDir}: ${wallMs.toFixed(0)} ms (best ${bestMs.toFixed(0)}; CPU ${cpuMs.toFixed(0)} ms)`);
}
console.log(`this ÷ base: wall ${(result.this.wallMs / result.base.wallMs).toFixed(2)}, CPU ${(result.this.cpuMs / result.base.cpuMs).toFixed(2)}`);
console.log(JSON.stringify(result));
