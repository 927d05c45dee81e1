/**
 * `npm run bench -- --batch [--quick] [--workers N]`: the CLI as a CI tool, over the 2012 corpus.
 * Times the whole built command `rt-render CORPUS --out-dir DIR -q` and then
 * `rt-render check CORPUS --golden DIR -q` (process start to exit, wall and CPU), against the sum
 * of the same scenes' warm renders on one warm pool (each scene rendered twice, the second timed:
 * what `npm run bench` calls a scene's total). Rounds alternate the three, so a busy machine slows
 * them alike; the ratios are each round's, their median printed. Issue 21's targets: the batch
 * within 10% of the sum of warm renders, and under 4 s; the check under 4.5 s.
 */

import { spawn } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, readdirSync, rmSync } from 'node:fs';
import { availableParallelism, cpus, loadavg, tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { loadSceneFile } from '../src/node/load-scene.ts';
import { createNodePool } from '../src/node/node-pool.ts';
import { renderOnPool } from '../src/node/render-file.ts';
import { median } from './median.ts';

const root = resolve(import.meta.dirname, '..');
const corpus = join(process.env.RT_CONFORMANCE_DIR ?? resolve(root, '../shared/conformance'), 'scenes');
const args = process.argv.slice(2);
const rounds = args.includes('--quick') ? 3 : 5;
const workersArg = args.indexOf('--workers');
const workers = workersArg >= 0 ? Number(args[workersArg + 1]) : availableParallelism();

if (!existsSync(corpus)) {
  console.error(`no corpus at ${corpus}: the batch bench needs its scenes (set RT_CONFORMANCE_DIR)`);
  process.exit(1);
}
// The built bin is what is timed: build it first if a source changed since.
const { buildIfStale, builtCli } = (await import(join(root, 'scripts/node-build.js'))) as { buildIfStale: () => Promise<void>; builtCli: () => string };
await buildIfStale();
const cli = builtCli();
const scenes = readdirSync(corpus).filter((f) => f.endsWith('.rt')).sort();

/** CPU seconds (user + system) of this process's waited-for children so far, from /proc; null elsewhere. */
function childrenCpuSeconds(): number | null {
  try {
    // Fields after the command's name (which is in parentheses): cutime and cstime are the 14th and 15th.
    const fields = readFileSync('/proc/self/stat', 'utf8').split(') ')[1].split(' ');
    return (Number(fields[13]) + Number(fields[14])) / 100; // clock ticks, 100 a second on Linux
  } catch {
    return null;
  }
}

/** Runs the built CLI with `cliArgs`; wall seconds and CPU seconds of the whole process. */
function timeCli(cliArgs: string[]): Promise<{ wall: number; cpu: number | null }> {
  return new Promise((done, fail) => {
    const cpuBefore = childrenCpuSeconds();
    const started = performance.now();
    const child = spawn(process.execPath, [cli, ...cliArgs, '--workers', String(workers)], { stdio: ['ignore', 'ignore', 'pipe'] });
    let stderr = '';
    child.stderr.on('data', (chunk) => (stderr += chunk));
    child.on('error', fail);
    child.on('exit', (code) => {
      const wall = (performance.now() - started) / 1000;
      const cpuAfter = childrenCpuSeconds();
      if (code !== 0) fail(new Error(`rt-render ${cliArgs.join(' ')} exited with ${code}:\n${stderr}`));
      else done({ wall, cpu: cpuBefore === null || cpuAfter === null ? null : cpuAfter - cpuBefore });
    });
  });
}

/** The sum, in seconds, of each corpus scene's second render on one warm pool. */
async function warmSum(): Promise<number> {
  const pool = createNodePool(workers);
  try {
    let total = 0;
    for (const scene of scenes) {
      const loaded = await loadSceneFile(join(corpus, scene));
      if (!loaded.packed) throw new Error(`${scene} does not compile`);
      await renderOnPool(pool, loaded.packed);
      total += (await renderOnPool(pool, loaded.packed)).msTotal;
    }
    return total / 1000;
  } finally {
    pool.close();
  }
}

const out = mkdtempSync(join(tmpdir(), 'rt-bench-batch-'));
const rows: { warm: number; batch: number; batchCpu: number | null; check: number; checkCpu: number | null; load: number }[] = [];
const seconds = (value: number | null) => (value === null ? '–' : `${value.toFixed(2)} s`);
console.log(`rt-render over the corpus's ${scenes.length} scenes, ${workers} worker thread${workers === 1 ? '' : 's'}, ${cpus()[0]?.model ?? 'unknown CPU'}, ${cpus().length} cores, Node ${process.version}`);
console.log('round  warm sum   batch (cpu)          ratio   check (cpu)          load');
try {
  for (let round = 1; round <= rounds; round++) {
    const load = loadavg()[0];
    const warm = await warmSum();
    const batch = await timeCli([corpus, '--out-dir', out, '-q']);
    const check = await timeCli(['check', corpus, '--golden', out, '-q']);
    rows.push({ warm, batch: batch.wall, batchCpu: batch.cpu, check: check.wall, checkCpu: check.cpu, load });
    console.log(
      `${String(round).padStart(5)}  ${seconds(warm).padStart(8)}   ${seconds(batch.wall)} (${seconds(batch.cpu)})`.padEnd(42) +
        `${(batch.wall / warm).toFixed(3).padStart(6)}   ${`${seconds(check.wall)} (${seconds(check.cpu)})`.padEnd(20)} ${load.toFixed(2)}`,
    );
  }
} finally {
  rmSync(out, { recursive: true, force: true });
}
const ratio = median(rows.map((r) => r.batch / r.warm));
const summary = {
  workers,
  rounds,
  warmSumMedian: median(rows.map((r) => r.warm)),
  batchMedian: median(rows.map((r) => r.batch)),
  checkMedian: median(rows.map((r) => r.check)),
  batchOverWarmMedian: ratio,
  loadAverages: rows.map((r) => r.load),
};
console.log(
  `median: warm sum ${seconds(summary.warmSumMedian)}, batch ${seconds(summary.batchMedian)} (${((ratio - 1) * 100).toFixed(1)}% over the warm sum; target 10%, and 4 s), ` +
    `check ${seconds(summary.checkMedian)} (target 4.5 s)`,
);
console.log(JSON.stringify({ ...summary, cpu: cpus()[0]?.model, node: process.version, rows }, null, 1));
