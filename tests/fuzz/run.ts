/**
 * `npm run fuzz -- --cases N --seed S [--from K] [--out DIR]`: the command of the seeded mutation
 * fuzzer, beside its pieces (tests/fuzz/). Cases run in a worker thread that is ended and
 * restarted past a case that hangs. Each distinct fault (kind and first line) is written to DIR
 * once as found and once minimised; DIR/summary.json records the run. Exits 1 when any case failed.
 */

import { mkdirSync, writeFileSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { Worker } from 'node:worker_threads';
import { loadSeeds, minimise } from './fuzz.ts';
import type { FuzzWorkerData, FuzzWorkerMessage } from './fuzz-worker.ts';
import { makeCase } from './mutate.ts';
import { CASE_TIME_LIMIT_MS, checkCase, type CaseFault } from './pipeline.ts';

const USAGE = 'usage: npm run fuzz -- --cases N --seed S [--from K] [--out DIR]';
/** A case still running this long after it was first seen is ended as a hang (a little over the limit: the check polls). */
const HANG_AFTER_MS = CASE_TIME_LIMIT_MS + 500;
const POLL_MS = 100;
const PROGRESS_EVERY_MS = 30_000;

function option(name: string, fallback: string): string {
  const at = process.argv.indexOf(name);
  return at >= 0 && process.argv[at + 1] !== undefined ? process.argv[at + 1] : fallback;
}

function wholeNumber(name: string, fallback: string): number {
  const value = Number(option(name, fallback));
  if (!Number.isSafeInteger(value) || value < 0) {
    console.error(`${name} expects a whole number, got ${JSON.stringify(option(name, fallback))}\n${USAGE}`);
    process.exit(2);
  }
  return value;
}

const cases = wholeNumber('--cases', '10000');
const seed = wholeNumber('--seed', '1');
const from = wholeNumber('--from', '0');
const out = resolve(option('--out', 'out/fuzz'));

const WORKER_ENTRY = new URL('./fuzz-worker.ts', import.meta.url).href;
// As in src/node/node-pool.ts: a thread does not inherit tsx, so it registers it itself.
const BOOTSTRAP = `
  import(${JSON.stringify(import.meta.resolve('tsx/esm/api'))})
    .then(({ register }) => { register(); return import(${JSON.stringify(WORKER_ENTRY)}); });
`;

function startWorker(data: FuzzWorkerData): Worker {
  return new Worker(BOOTSTRAP, { eval: true, workerData: data });
}

interface Found {
  readonly index: number;
  readonly text: string;
  readonly fault: CaseFault;
}

/** Runs cases [start, end) in workers; a hung case is recorded and the run goes on after it. */
async function runAll(start: number, end: number, onFailure: (found: Found) => void): Promise<void> {
  let next = start;
  let lastReport = performance.now();
  while (next < end) {
    const progress = new Int32Array(new SharedArrayBuffer(4));
    progress[0] = -1;
    const worker = startWorker({ seed, from: next, to: end, progress });
    next = await new Promise<number>((resolveNext) => {
      let seenIndex = -1;
      let seenAt = performance.now();
      const poll = setInterval(() => {
        const index = Atomics.load(progress, 0);
        const now = performance.now();
        if (index !== seenIndex) {
          seenIndex = index;
          seenAt = now;
        } else if (index >= 0 && now - seenAt > HANG_AFTER_MS) {
          clearInterval(poll);
          void worker.terminate();
          onFailure({ index, text: '', fault: { kind: 'hang', detail: `case ${index} did not finish in ${HANG_AFTER_MS} ms; its worker was ended` } });
          resolveNext(index + 1);
          return;
        }
        if (now - lastReport > PROGRESS_EVERY_MS && index >= 0) {
          lastReport = now;
          console.log(`… case ${index} of ${start}–${end}`);
        }
      }, POLL_MS);
      worker.on('message', (message: FuzzWorkerMessage) => {
        if (message.type === 'failure') {
          onFailure({ index: message.index, text: message.text, fault: { kind: message.kind as CaseFault['kind'], detail: message.detail } });
        } else if (message.type === 'done') {
          clearInterval(poll);
          resolveNext(end);
        }
      });
      worker.on('error', (error) => {
        clearInterval(poll);
        const index = Atomics.load(progress, 0);
        onFailure({ index, text: '', fault: { kind: 'throw', detail: `the fuzz worker died on case ${index}: ${error.message}` } });
        resolveNext(index < 0 ? end : index + 1);
      });
    });
  }
}

/** Checks one text in a fresh worker with the hang deadline: how a hang is minimised. */
function checkInWorker(text: string): Promise<CaseFault | null> {
  const progress = new Int32Array(new SharedArrayBuffer(4));
  progress[0] = -1;
  const worker = startWorker({ seed, from: 0, to: 0, progress, text });
  return new Promise((resolveCheck) => {
    // The deadline runs from when the worker starts the case: starting a thread under tsx can take seconds.
    let startedAt = -1;
    const poll = setInterval(() => {
      if (Atomics.load(progress, 0) < 0) return;
      if (startedAt < 0) startedAt = performance.now();
      else if (performance.now() - startedAt > HANG_AFTER_MS) {
        clearInterval(poll);
        void worker.terminate();
        resolveCheck({ kind: 'hang', detail: 'did not finish' });
      }
    }, POLL_MS);
    worker.on('message', (message: FuzzWorkerMessage) => {
      if (message.type !== 'checked') return;
      clearInterval(poll);
      void worker.terminate();
      resolveCheck(message.kind ? { kind: message.kind as CaseFault['kind'], detail: message.detail } : null);
    });
  });
}

/** Faults are grouped by kind and the first line of their detail (a stack's message). */
const signatureOf = (fault: CaseFault) => `${fault.kind}: ${fault.detail.split('\n')[0].replace(/\d+/g, 'N').slice(0, 160)}`;

const seeds = loadSeeds();
mkdirSync(out, { recursive: true });
const started = performance.now();
const bySignature = new Map<string, { count: number; first: Found }>();
let failed = 0;
await runAll(from, from + cases, (found) => {
  failed++;
  const signature = signatureOf(found.fault);
  const known = bySignature.get(signature);
  if (known) known.count++;
  else {
    bySignature.set(signature, { count: 1, first: found });
    console.log(`case ${found.index}: ${signature}`);
  }
});
const ms = performance.now() - started;

const faults = [];
let n = 0;
for (const [signature, { count, first }] of bySignature) {
  const text = first.text || makeCase(seeds, seed, first.index);
  const name = `fault-${++n}-${first.fault.kind}-case-${first.index}`;
  writeFileSync(join(out, `${name}.rt`), text);
  const check = first.fault.kind === 'hang' ? checkInWorker : checkCase;
  let minimal = await minimise(text, first.fault.kind, check);
  // A hang is judged by a clock on a shared machine: keep the minimised case only if it still
  // hangs when checked once more on its own.
  if (first.fault.kind === 'hang' && (await checkInWorker(minimal))?.kind !== 'hang') minimal = text;
  writeFileSync(join(out, `${name}.min.rt`), minimal);
  faults.push({ signature, count, firstCase: first.index, file: `${name}.rt`, minimised: `${name}.min.rt`, detail: first.fault.detail.slice(0, 2000) });
}
const summary = { seed, from, cases, ms: Math.round(ms), casesPerSecond: Math.round((cases / ms) * 1000), failedCases: failed, faults };
writeFileSync(join(out, 'summary.json'), `${JSON.stringify(summary, null, 2)}\n`);
console.log(
  `${cases} cases (seed ${seed}, from ${from}) in ${(ms / 1000).toFixed(1)} s: ${failed} failed, ${bySignature.size} distinct fault${bySignature.size === 1 ? '' : 's'}; see ${out}`,
);
process.exitCode = failed > 0 ? 1 : 0;
