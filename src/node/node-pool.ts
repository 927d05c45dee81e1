/** A tile pool of Node worker threads running the same tracer as the browser's workers. */

import { availableParallelism } from 'node:os';
import { Worker } from 'node:worker_threads';
import type { FromWorker } from '../workers/protocol.ts';
import { TilePool, type TileDeadlines, type TracePort } from '../workers/tile-pool.ts';

const WORKER_ENTRY = new URL('./node-trace-worker.ts', import.meta.url);
/**
 * The worker's source is TypeScript. Node 20 does not hand a thread the loader its parent runs
 * under, so each thread registers tsx itself before importing the entry.
 */
const workerBootstrap = (entry: URL) => `
  import(${JSON.stringify(import.meta.resolve('tsx/esm/api'))})
    .then(({ register }) => { register(); return import(${JSON.stringify(entry.href)}); });
`;

function nodeWorkerPort(options: NodePoolOptions): TracePort {
  const worker = new Worker(workerBootstrap(options.entry ?? WORKER_ENTRY), { eval: true, workerData: options.workerData });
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
}

export function createNodePool(workers = defaultWorkerCount(), options: NodePoolOptions = {}): TilePool {
  return new TilePool(() => nodeWorkerPort(options), workers, options.deadlines);
}
