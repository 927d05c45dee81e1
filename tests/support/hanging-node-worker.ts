/**
 * A Node trace worker for fault tests: as src/node/node-trace-worker.ts, except that the first
 * worker (of all sharing `hangOnce`) handed job `hangOnJob` loops forever, as a tracer bug would.
 */

import { parentPort, workerData } from 'node:worker_threads';
import type { ToWorker } from '../../src/workers/protocol.ts';
import { createTraceWorker } from '../../src/workers/trace-worker-core.ts';

const { hangOnJob, hangOnce } = workerData as { hangOnJob: number; hangOnce: Int32Array };
const port = parentPort!;
const handle = createTraceWorker((message, transfer) => port.postMessage(message, transfer));
port.on('message', (message: ToWorker) => {
  if (message.type === 'tile' && message.jobId === hangOnJob && Atomics.compareExchange(hangOnce, 0, 0, 1) === 0) {
    for (;;) {
      // Never returns: only terminating the thread ends this.
    }
  }
  handle(message);
});
