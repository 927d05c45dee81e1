/** Entry of a Node worker thread that traces tiles (the browser's twin is src/workers/browser-trace-worker.ts). */

import { parentPort } from 'node:worker_threads';
import type { ToWorker } from '../workers/protocol.ts';
import { createTraceWorker } from '../workers/trace-worker-core.ts';

if (!parentPort) throw new Error('node-trace-worker must run as a worker thread');
const port = parentPort;
const handle = createTraceWorker((message, transfer) => port.postMessage(message, transfer));
port.on('message', (message: ToWorker) => handle(message));
