/** A tile pool of Node worker threads running the same tracer as the browser's workers. */

import { availableParallelism } from 'node:os';
import { Worker } from 'node:worker_threads';
import type { FromWorker } from '../workers/protocol.ts';
import { TilePool, type TracePort } from '../workers/tile-pool.ts';

const WORKER_ENTRY = new URL('./node-trace-worker.ts', import.meta.url).href;
/**
 * The worker's source is TypeScript. Node 20 does not hand a thread the loader its parent runs
 * under, so each thread registers tsx itself before importing the entry.
 */
const WORKER_BOOTSTRAP = `
  import(${JSON.stringify(import.meta.resolve('tsx/esm/api'))})
    .then(({ register }) => { register(); return import(${JSON.stringify(WORKER_ENTRY)}); });
`;

function nodeWorkerPort(): TracePort {
  const worker = new Worker(WORKER_BOOTSTRAP, { eval: true });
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

export function createNodePool(workers = defaultWorkerCount()): TilePool {
  return new TilePool(nodeWorkerPort, workers);
}
