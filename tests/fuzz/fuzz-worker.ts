/**
 * A worker thread of `npm run fuzz`: runs cases and says which one it is on through shared
 * memory, so the parent can end it when a case hangs (a loop inside the tracer cannot be
 * interrupted from the thread it runs on).
 */

import { parentPort, workerData } from 'node:worker_threads';
import { loadSeeds } from './fuzz.ts';
import { makeCase } from './mutate.ts';
import { checkCase } from './pipeline.ts';

/** What the parent hands a fuzz worker. */
export interface FuzzWorkerData {
  readonly seed: number;
  readonly from: number;
  readonly to: number;
  /** [0]: the index of the case being run (−1 before and between cases). */
  readonly progress: Int32Array;
  /** Check this one text instead of running cases (minimising a hang). */
  readonly text?: string;
}

/** Worker → parent. */
export type FuzzWorkerMessage =
  | { readonly type: 'failure'; readonly index: number; readonly text: string; readonly kind: string; readonly detail: string }
  | { readonly type: 'checked'; readonly kind: string | null; readonly detail: string }
  | { readonly type: 'done' };

if (!parentPort) throw new Error('fuzz-worker must run as a worker thread');
const port = parentPort;
const data = workerData as FuzzWorkerData;

if (data.text !== undefined) {
  // Says the case has started, so the parent's deadline leaves out the thread's start-up.
  Atomics.store(data.progress, 0, 0);
  // Threads share the process's CPU clock: each times its cases by the wall.
  const fault = checkCase(data.text, () => performance.now());
  port.postMessage({ type: 'checked', kind: fault?.kind ?? null, detail: fault?.detail ?? '' } satisfies FuzzWorkerMessage);
} else {
  const seeds = loadSeeds();
  for (let index = data.from; index < data.to; index++) {
    Atomics.store(data.progress, 0, index);
    const text = makeCase(seeds, data.seed, index);
    const fault = checkCase(text, () => performance.now());
    if (fault) port.postMessage({ type: 'failure', index, text, kind: fault.kind, detail: fault.detail } satisfies FuzzWorkerMessage);
  }
  Atomics.store(data.progress, 0, -1);
  port.postMessage({ type: 'done' } satisfies FuzzWorkerMessage);
}
