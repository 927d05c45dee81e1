/**
 * `npm run bench -- --scaling [--rounds N]`: does the CLI's pool scale? Every corpus scene is
 * rendered warm (bench/measure.ts, a process each) on 1 worker thread and on 2, the two
 * interleaved round after round so that the machine's drift falls on both alike; prints each
 * scene's medians and the corpus's sum on 1 worker over its sum on 2 (the target is ≥ 1.85×).
 * Beside the wall times, the tracing per worker and what is left (the owner thread's painting,
 * messages, waiting), which say what limits the ratio where it falls short.
 */

import { execFile } from 'node:child_process';
import { existsSync, readdirSync } from 'node:fs';
import { cpus, loadavg } from 'node:os';
import { join, resolve } from 'node:path';
import { promisify } from 'node:util';
import { median } from './median.ts';
import { roundOrder } from './timing.ts';

const run = promisify(execFile);
const root = resolve(import.meta.dirname, '..');
const corpus = process.env.RT_CONFORMANCE_DIR ?? resolve(root, '../shared/conformance');
const args = process.argv.slice(2);
const roundsAt = args.indexOf('--rounds');
const ROUNDS = roundsAt >= 0 ? Number(args[roundsAt + 1]) : 3;
const WORKER_COUNTS = [1, 2] as const;

if (!existsSync(join(corpus, 'scenes'))) {
  console.error(`no corpus at ${corpus}: set RT_CONFORMANCE_DIR`);
  process.exit(1);
}
const scenes = readdirSync(join(corpus, 'scenes')).filter((f) => f.endsWith('.rt')).sort();

interface Run {
  readonly msTotal: number;
  readonly msTracePerWorker: number;
}

async function measure(file: string, workers: number): Promise<Run> {
  const { stdout } = await run(join(root, 'node_modules/.bin/tsx'), [join(root, 'bench/measure.ts'), file, String(workers)], { cwd: root, maxBuffer: 1 << 20 });
  const result = JSON.parse(stdout.trim().split('\n').pop()!) as Run & { error?: string };
  if (result.error) throw new Error(`${file}: ${result.error}`);
  return result;
}

const runs = new Map<string, Record<number, Run[]>>(scenes.map((f) => [f, { 1: [], 2: [] }]));
const loads: number[] = [];
for (let round = 0; round < ROUNDS; round++) {
  loads.push(loadavg()[0]);
  for (const f of scenes) {
    // Alternate which count goes first, so neither always follows the other.
    for (const workers of roundOrder(round, WORKER_COUNTS)) runs.get(f)![workers].push(await measure(join(corpus, 'scenes', f), workers));
  }
}

const pad = (text: string | number, width: number) => String(text).padStart(width);
console.log(`the CLI corpus on 1 and 2 worker threads, warm renders, median of ${ROUNDS} interleaved rounds; ${cpus().length} cores (${cpus()[0]?.model ?? '?'}), load ${loads.map((l) => l.toFixed(1)).join(', ')}`);
console.log(`${'scene'.padEnd(30)}${pad('1 w ms', 8)}${pad('2 w ms', 8)}${pad('×', 6)}${pad('trace 1', 9)}${pad('trace 2', 9)}${pad('rest 1', 8)}${pad('rest 2', 8)}`);
const sums = { 1: 0, 2: 0, trace1: 0, trace2: 0 };
const rows = [];
for (const f of scenes) {
  const r = runs.get(f)!;
  const total = (w: 1 | 2) => median(r[w].map((x) => x.msTotal));
  const trace = (w: 1 | 2) => median(r[w].map((x) => x.msTracePerWorker));
  const row = { scene: f.slice(0, -3), ms1: total(1), ms2: total(2), trace1: trace(1), trace2: trace(2) };
  rows.push(row);
  sums[1] += row.ms1;
  sums[2] += row.ms2;
  sums.trace1 += row.trace1;
  sums.trace2 += row.trace2;
  console.log(
    `${row.scene.padEnd(30)}${pad(row.ms1, 8)}${pad(row.ms2, 8)}${pad((row.ms1 / row.ms2).toFixed(2), 6)}` +
      `${pad(row.trace1, 9)}${pad(row.trace2, 9)}${pad(row.ms1 - row.trace1, 8)}${pad(row.ms2 - row.trace2, 8)}`,
  );
}
console.log(
  `corpus: ${sums[1]} ms on 1 worker, ${sums[2]} ms on 2: ${(sums[1] / sums[2]).toFixed(2)}× (target ≥ 1.85×); ` +
    `tracing per worker ${sums.trace1} against ${sums.trace2} ms (${(sums.trace1 / sums.trace2).toFixed(2)}×)`,
);
console.log(JSON.stringify({ bench: 'scaling', rounds: ROUNDS, loads, sums, scenes: rows, runs: Object.fromEntries(runs) }, null, 1));
