/**
 * `npm run bench -- --engines [--rounds N] [--workers N] [--only a,b]`: the trace engines over the
 * 2012 corpus in the CLI's pool (worker threads, warm: each engine has its pool, open throughout),
 * paired: scene by scene, each round renders it once with every engine, the order turning round
 * each time, so that the load of a shared machine falls on all alike. Prints, per engine, the sum
 * over the corpus of each scene's median, and the ratios of `scalar` and `js` against `simd`. (The
 * hand-written JavaScript tracer that `js` replaced is measured against it in the README, from
 * before it was removed.)
 */

import { readdirSync } from 'node:fs';
import { availableParallelism, cpus, loadavg } from 'node:os';
import { join, resolve } from 'node:path';
import { loadSceneFile } from '../src/node/load-scene.ts';
import { createNodePool } from '../src/node/node-pool.ts';
import { renderOnPool } from '../src/node/render-file.ts';
import type { TraceEngine } from '../src/tracer/index.ts';
import { median } from './median.ts';
import { roundOrder } from './timing.ts';
import { argumentTaker } from './bench-args.ts';

const args = process.argv.slice(2);
const { option } = argumentTaker(args);
const rounds = Number(option('--rounds') ?? 3);
const workers = Number(option('--workers') ?? availableParallelism());
const engines = (option('--only')?.split(',') ?? ['js', 'scalar', 'simd']) as TraceEngine[];
const corpus = resolve(process.env.RT_CONFORMANCE_DIR ?? resolve(import.meta.dirname, '../../shared/conformance'), 'scenes');
const files = readdirSync(corpus).filter((f) => f.endsWith('.rt')).sort();

const pools = new Map(engines.map((engine) => [engine, createNodePool(workers, { engine })]));
const times = new Map(engines.map((engine) => [engine, new Map<string, number[]>()]));

console.log(`engines ${engines.join(', ')} on ${files.length} corpus scenes, ${rounds} paired rounds, ${workers} workers, ${cpus()[0]?.model}, load ${loadavg()[0].toFixed(2)}`);
try {
  for (const file of files) {
    const { packed } = await loadSceneFile(join(corpus, file));
    if (!packed) throw new Error(`${file} does not compile`);
    // A warm-up render per engine: its workers compile the kernel and optimise their hot code.
    for (const engine of engines) await renderOnPool(pools.get(engine)!, packed);
    for (let round = 0; round < rounds; round++) {
      for (const engine of roundOrder(round, engines)) {
        const { msTotal } = await renderOnPool(pools.get(engine)!, packed);
        const perScene = times.get(engine)!;
        perScene.set(file, [...(perScene.get(file) ?? []), msTotal]);
      }
    }
    console.log(`${file.padEnd(36)}${engines.map((e) => `${e} ${median(times.get(e)!.get(file)!).toFixed(0).padStart(6)} ms`).join('  ')}`);
  }
} finally {
  for (const pool of pools.values()) pool.close();
}
const totals = Object.fromEntries(engines.map((e) => [e, files.reduce((sum, f) => sum + median(times.get(e)!.get(f)!), 0)]));
console.log(`corpus, sum of medians: ${engines.map((e) => `${e} ${(totals[e] / 1000).toFixed(2)} s`).join(', ')}`);
const ratio = (a: string, b: string) => (a in totals && b in totals ? `${a}/${b} ${(totals[a] / totals[b]).toFixed(2)}` : null);
console.log([ratio('scalar', 'simd'), ratio('js', 'simd')].filter(Boolean).join(', '));
console.log(`load at end ${loadavg()[0].toFixed(2)}`);
console.log(JSON.stringify({ bench: 'engines', rounds, workers, totals, scenes: Object.fromEntries(engines.map((e) => [e, Object.fromEntries(times.get(e)!)])) }));
