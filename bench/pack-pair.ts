/**
 * `npm run bench -- --pack-against DIR [--count N] [--rounds N]`: packing the sphere series (N
 * spheres, default 100 000) with this tree's packer against an older checkout's at DIR,
 * alternating in one process (the order flipped every round), so that a shared machine's load
 * falls on both alike: a cold `packScene`, then `repackScene` after the two one-character edits
 * of `bench/language.ts` (a colour digit, a digit typed into a radius). The scene is parsed and
 * compiled once, by this tree; each side packs it, with a collection before each timed step (when
 * Node runs with `--expose-gc`) so that neither pays for the other's garbage. Both must write the
 * same bytes, or the bench says so and fails. Prints each side's medians, then one JSON document.
 * `NODE_OPTIONS=--expose-gc npm run bench -- --pack-against DIR` for the collections.
 */

import { createHash } from 'node:crypto';
import { loadavg } from 'node:os';
import { CompileCache, compile, SceneDocument, type Scene, type TextChange } from '../src/scene-lang/index.ts';
import * as thisPack from '../src/tracer/pack/pack.ts';
import * as thisRepack from '../src/tracer/pack/repack.ts';
import type { PackedScene } from '../src/tracer/pack/packed-scene.ts';
import { median } from './median.ts';
import { sphereSeriesScene } from './sphere-series.ts';
import { roundOrder, timed } from './timing.ts';
import { argumentTaker } from './bench-args.ts';
import { baseCheckout } from './base-checkout.ts';

const args = process.argv.slice(2);
const { option } = argumentTaker(args);
const checkout = await baseCheckout('--pack-against', option('--pack-against'), ['src/tracer/pack/pack.ts', 'src/tracer/pack/repack.ts']);
const baseDir = checkout.dir;
const count = Number(option('--count') ?? 100_000);
const rounds = Number(option('--rounds') ?? 9);
const [basePack, baseRepack] = checkout.modules as [typeof thisPack, typeof thisRepack];
const packers = { this: { ...thisPack, ...thisRepack }, base: { ...basePack, ...baseRepack } };
type Side = keyof typeof packers;
const steps = ['pack', 'colour', 'radius'] as const;

// The scene and its two edited revisions, compiled as the language worker compiles them.
const document = new SceneDocument(sphereSeriesScene(count), 'spheres.rt');
const cache = new CompileCache();
const revisions: Scene[] = [compile(document.parse().ast, document.text, { cache }).scene!];
// The edits, as `bench/language.ts` makes them, of the first sphere's block.
const firstSphere = (text: string) => text.indexOf('type sphere');
const edits: ((text: string) => TextChange)[] = [
  (text) => {
    const at = text.indexOf('  color ', firstSphere(text)) + '  color '.length;
    return { from: at, to: at + 1, insert: text[at] === 'b' ? 'a' : 'b' };
  },
  (text) => {
    const at = text.indexOf('\n', text.indexOf('  radius ', firstSphere(text)));
    return { from: at, to: at, insert: '1' };
  },
];
for (const edit of edits) {
  document.edit([edit(document.text)]);
  revisions.push(compile(document.parse().ast, document.text, { cache }).scene!);
}

const digest = (packed: PackedScene) => createHash('sha256').update(new Uint8Array(packed.buffer, packed.byteOffset, packed.byteLength)).digest('hex');
const collect = (globalThis as { gc?: () => void }).gc ?? (() => {});

/** Packs the first revision afresh and the next two from it, as an editing host would; the wall and CPU ms of each step. */
function packRevisions(side: Side): { digests: string[]; wall: number[]; cpu: number[] } {
  const packer = packers[side];
  const packed: PackedScene[] = [];
  const wall: number[] = [], cpu: number[] = [];
  for (let r = 0; r < revisions.length; r++) {
    collect();
    const step = timed(() => (r === 0 ? packer.packScene(revisions[0]) : packer.repackScene({ scene: revisions[r - 1], packed: packed[r - 1] }, revisions[r])));
    packed.push(step.value);
    wall.push(step.wallMs);
    cpu.push(step.cpuMs);
  }
  return { digests: packed.map(digest), wall, cpu };
}

const times = { this: { wall: [[], [], []], cpu: [[], [], []] }, base: { wall: [[], [], []], cpu: [[], [], []] } } as Record<Side, { wall: number[][]; cpu: number[][] }>;
const loadBefore = loadavg()[0];
let checked = false;
for (let round = 0; round < rounds; round++) {
  const digests: Partial<Record<Side, string[]>> = {};
  for (const side of roundOrder<Side>(round, ['base', 'this'])) {
    const run = packRevisions(side);
    digests[side] = run.digests;
    run.wall.forEach((ms, s) => times[side].wall[s].push(ms));
    run.cpu.forEach((ms, s) => times[side].cpu[s].push(ms));
  }
  if (!checked && digests.this!.join() !== digests.base!.join()) {
    console.error(`the two packers write different bytes (this tree ${digests.this!.map((d) => d.slice(0, 12))}, ${baseDir} ${digests.base!.map((d) => d.slice(0, 12))})`);
    process.exit(1);
  }
  checked = true;
}
const summary = (side: Side) => Object.fromEntries(steps.map((step, s) => [step, { wallMs: median(times[side].wall[s]), cpuMs: median(times[side].cpu[s]) }]));
const result = { count, rounds, load: [loadBefore, loadavg()[0]], this: summary('this'), base: summary('base') };
console.log(`the sphere series' packing, ${count} spheres, ${rounds} alternating rounds, load ${loadBefore.toFixed(1)} → ${loadavg()[0].toFixed(1)}; the same bytes`);
for (const side of ['this', 'base'] as const) {
  console.log(`${side === 'this' ? 'this tree' : baseDir}: ${steps.map((step) => `${step} ${result[side][step].wallMs.toFixed(1)} ms (CPU ${result[side][step].cpuMs.toFixed(1)})`).join(', ')}`);
}
console.log(`this ÷ base, wall: ${steps.map((step) => `${step} ${(result.this[step].wallMs / result.base[step].wallMs).toFixed(2)}`).join(', ')}`);
console.log(JSON.stringify(result));
