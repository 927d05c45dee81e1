/**
 * `npm run bench -- --against-base DIR [--rounds N] [--scenes a,b] [--engine E] [--base-engine E]`: this
 * tree's `js` engine (wasm2js's JavaScript of the kernel) against the hand-written JavaScript tracer
 * of an older checkout at DIR (one from before the tracer was deleted, with its `node_modules`
 * installed and its kernel built; its `createTileTracer(packed, 'javascript')`), on one thread, over
 * the corpus scenes. `--engine` and `--base-engine` name other engines of the two trees (say `simd`
 * and `simd`, for a kernel change against the kernel before it).
 *
 * Each tree loads and packs the scene with its own loader (the packed layouts may differ), and
 * renders it whole on this thread (`renderSamples`); the two alternate within each round, first
 * one then the other, so that a shared machine's load falls on both alike. The two images must be
 * the same bytes. Each render is timed by the clock and by this process's CPU time (which a
 * loaded machine's other work disturbs less). Prints each scene's median times and their ratios,
 * then the sums of the medians and their ratios, then one JSON document.
 */

import { readdirSync } from 'node:fs';
import { cpus, loadavg } from 'node:os';
import { join, resolve } from 'node:path';
import { loadSceneFile } from '../src/node/load-scene.ts';
import { renderSamples, type TraceEngine } from '../src/tracer/index.ts';
import { median } from './median.ts';
import { roundOrder, timed } from './timing.ts';
import { argumentTaker } from './bench-args.ts';
import { baseCheckout } from './base-checkout.ts';

const args = process.argv.slice(2);
const { option } = argumentTaker(args);
const againstBase = option('--against-base');
const rounds = Number(option('--rounds') ?? 3);
const only = option('--scenes')?.split(',');
const ourEngine = (option('--engine') ?? 'js') as TraceEngine;
const baseEngine = option('--base-engine') ?? 'javascript';
const corpus = resolve(process.env.RT_CONFORMANCE_DIR ?? resolve(import.meta.dirname, '../../shared/conformance'), 'scenes');

/** What this bench needs of the older tree. */
interface BaseTree {
  loadSceneFile(file: string): Promise<{ packed?: unknown }>;
  renderSamples(packed: unknown, engine: string): { image: { samples: Uint8Array } };
}

const checkout = await baseCheckout(
  '--against-base',
  againstBase,
  ['src/node/load-scene.ts', 'src/tracer/index.ts'],
  'one from before the hand-written JavaScript tracer was deleted, with its node_modules and its kernel built',
);
const baseDir = checkout.dir;
const [baseLoader, baseTracer] = checkout.modules as [Pick<BaseTree, 'loadSceneFile'>, Pick<BaseTree, 'renderSamples'>];
const base: BaseTree = { ...baseLoader, ...baseTracer };

const files = readdirSync(corpus)
  .filter((f) => f.endsWith('.rt') && (!only || only.includes(f.slice(0, -3))))
  .sort();
const pad = (text: string | number, width: number) => String(text).padStart(width);
console.log(
  `${ourEngine} (this tree) against ${baseEngine} (${baseDir}), ${files.length} corpus scenes, one thread, ${rounds} alternating rounds, ` +
    `${cpus()[0]?.model}, Node ${process.version}, load ${loadavg()[0].toFixed(2)}`,
);
console.log(`${'scene'.padEnd(36)}${pad('this ms', 9)}${pad('base ms', 9)}${pad('this/base', 10)}${pad('this cpu', 9)}${pad('base cpu', 9)}${pad('this/base', 10)}`);
type Times = { js: number[]; base: number[] };
const scenes: Record<string, { wall: Times; cpu: Times }> = {};
for (const file of files) {
  const path = join(corpus, file);
  const ours = await loadSceneFile(path);
  const theirs = await base.loadSceneFile(path);
  if (!ours.packed || !theirs.packed) throw new Error(`${file} does not compile in one of the trees`);
  const wall: Times = { js: [], base: [] };
  const cpu: Times = { js: [], base: [] };
  const renderOurs = () => renderSamples(ours.packed!, ourEngine).image.samples;
  const renderBase = () => base.renderSamples(theirs.packed, baseEngine).image.samples;
  // A warm-up render each, which also holds the two to the same bytes.
  const a = renderOurs();
  const b = renderBase();
  if (a.length !== b.length || a.some((byte, i) => byte !== b[i])) throw new Error(`${file}: the two trees render different bytes`);
  for (let round = 0; round < rounds; round++) {
    for (const engine of roundOrder(round, ['js', 'base'] as const)) {
      const render = timed(engine === 'js' ? renderOurs : renderBase);
      wall[engine].push(render.wallMs);
      cpu[engine].push(render.cpuMs);
    }
  }
  scenes[file.slice(0, -3)] = { wall, cpu };
  const columns = [wall, cpu].map((times) => {
    const js = median(times.js), old = median(times.base);
    return `${pad(js.toFixed(0), 9)}${pad(old.toFixed(0), 9)}${pad((js / old).toFixed(2), 10)}`;
  });
  console.log(`${file.slice(0, -3).padEnd(36)}${columns.join('')}`);
}
for (const clock of ['wall', 'cpu'] as const) {
  const total = (engine: 'js' | 'base') => Object.values(scenes).reduce((sum, times) => sum + median(times[clock][engine]), 0);
  const ratios = Object.values(scenes).map((times) => median(times[clock].js) / median(times[clock].base));
  console.log(
    `corpus, sum of medians (${clock === 'wall' ? 'clock' : 'CPU time'}): this tree ${(total('js') / 1000).toFixed(2)} s, base ${(total('base') / 1000).toFixed(2)} s, ` +
      `this/base ${(total('js') / total('base')).toFixed(2)}; per-scene ratios from ${Math.min(...ratios).toFixed(2)} to ${Math.max(...ratios).toFixed(2)}, median ${median(ratios).toFixed(2)}`,
  );
}
console.log(`load at end ${loadavg()[0].toFixed(2)}`);
console.log(JSON.stringify({ bench: 'against-base', base: baseDir, rounds, scenes }));
