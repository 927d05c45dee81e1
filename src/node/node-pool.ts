/** A tile pool of Node worker threads running the same tracer as the browser's workers. */

import { availableParallelism } from 'node:os';
import { Worker } from 'node:worker_threads';
import type { TraceEngine } from '../tracer/kernel/engine.ts';
import type { FromWorker } from '../workers/protocol.ts';
import { TilePool, type TileDeadlines, type TracePort } from '../workers/tile-pool.ts';

/**
 * The worker's entry: its TypeScript when this module runs from sources (tsx, vitest), and the
 * worker's plain-JS bundle beside the CLI's once built, because the Node build
 * (scripts/node-build.js) rewrites this very expression to the URL of the chunk it makes of it.
 */
const WORKER_ENTRY = new URL('./node-trace-worker.ts', import.meta.url);

/**
 * A built worker starts as it is. A TypeScript one needs tsx, and Node 20 does not hand a thread
 * the loader its parent runs under, so each thread registers tsx itself before importing the entry.
 */
export function startWorker(entry: URL, workerData?: unknown): Worker {
  if (!entry.pathname.endsWith('.ts')) return new Worker(entry, { workerData });
  const bootstrap = `
    import(${JSON.stringify(import.meta.resolve('tsx/esm/api'))})
      .then(({ register }) => { register(); return import(${JSON.stringify(entry.href)}); });
  `;
  return new Worker(bootstrap, { eval: true, workerData });
}

function nodeWorkerPort(options: NodePoolOptions): TracePort {
  const worker = startWorker(options.entry ?? WORKER_ENTRY, options.workerData);
  return {
    post: (message) => worker.postMessage(message),
    listen(onMessage, onFailure) {
      worker.on('message', (message: FromWorker) => onMessage(message));
      worker.on('error', (error) => onFailure(error.message));
      worker.on('exit', (code) => {
        if (code !== 0) onFailure(`exited with code ${code}`);
      });
    },
    terminate: () => void worker.terminate(),
  };
}

/** The default worker count: one per core. */
export const defaultWorkerCount = () => availableParallelism();

export interface NodePoolOptions {
  /** The worker's entry module (fault tests use one that misbehaves); by default node-trace-worker.ts. */
  readonly entry?: URL;
  readonly workerData?: unknown;
  /** When a worker counts as hung; by default the TilePool's. */
  readonly deadlines?: TileDeadlines;
  /** The engine the workers trace with (the CLI's `--engine`); by default the fastest they run. */
  readonly engine?: TraceEngine;
}

export function createNodePool(workers = defaultWorkerCount(), options: NodePoolOptions = {}): TilePool {
  return new TilePool(() => nodeWorkerPort(options), workers, options.deadlines, options.engine);
}
