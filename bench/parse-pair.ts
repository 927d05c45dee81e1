/**
 * `npm run bench -- --parse-against DIR [--rounds N] [--count N]`: the parse of the sphere series'
 * scene (100 000 spheres unless `--count` says) by this tree's parser and by an older checkout's
 * at DIR, paired: one process, the two alternating within each round (ABBA), each parse of a fresh
 * copy of the text, so a shared machine's load falls on both alike. Prints the medians of each
 * tree's time by the clock and by CPU time, their ratio and the load average, then one JSON document.
 */

import { loadavg } from 'node:os';
import { resolve } from 'node:path';
import { parse } from '../src/scene-lang/index.ts';
import { median } from './median.ts';
import { sphereSeriesScene } from './sphere-series.ts';
import { roundOrder } from './timing.ts';
import { argumentTaker } from './bench-args.ts';
import { baseCheckout } from './base-checkout.ts';

const args = process.argv.slice(2);
const { option } = argumentTaker(args);
const checkout = await baseCheckout('--parse-against', option('--parse-against'), ['src/scene-lang/index.ts']);
const baseDir = checkout.dir;
const rounds = Number(option('--rounds') ?? 9);
const count = Number(option('--count') ?? 100_000);
const baseParse = (checkout.modules[0] as { parse: typeof parse }).parse;

const text = sphereSeriesScene(count);
const sides = [
  { tree: resolve(import.meta.dirname, '..'), parse, clockMs: [] as number[], cpuMs: [] as number[] },
  { tree: baseDir, parse: baseParse, clockMs: [] as number[], cpuMs: [] as number[] },
];
const load = loadavg()[0];
for (let round = 0; round < rounds; round++) {
  for (const side of roundOrder(round, sides)) {
    // A copy of the text per parse, so no parse reads a string an earlier one flattened or cached.
    const source = (' ' + text).slice(1);
    const cpu = process.cpuUsage();
    const started = performance.now();
    side.parse(source);
    side.clockMs.push(performance.now() - started);
    const used = process.cpuUsage(cpu);
    side.cpuMs.push((used.user + used.system) / 1000);
  }
}
const figures = sides.map((side) => ({ tree: side.tree, clockMs: median(side.clockMs), cpuMs: median(side.cpuMs), megabytesPerSecond: text.length / 1e3 / median(side.clockMs) }));
const [mine, base] = figures;
console.log(`parse of ${count} spheres (${(text.length / 1e6).toFixed(1)} MB), one thread, median of ${rounds} rounds, load ${load.toFixed(1)} → ${loadavg()[0].toFixed(1)}`);
for (const side of figures) console.log(`  ${side.tree}: ${side.clockMs.toFixed(1)} ms (${side.megabytesPerSecond.toFixed(0)} MB/s), CPU ${side.cpuMs.toFixed(1)} ms`);
console.log(`  this tree is ${(base.clockMs / mine.clockMs).toFixed(2)}× as fast by the clock, ${(base.cpuMs / mine.cpuMs).toFixed(2)}× by CPU time`);
console.log(JSON.stringify({ count, rounds, load, figures }));
