/**
 * Entry of a browser module worker that traces tiles (the Node twin is src/node/node-trace-worker.ts).
 * Everything it does is in `createTraceWorker`; this file only binds it to the worker's global scope.
 */

import type { ToWorker } from './protocol.ts';
import { createTraceWorker } from './trace-worker-core.ts';

/** The part of a dedicated worker's global scope used here (the project compiles against the DOM lib). */
interface WorkerScope {
  postMessage(message: unknown, transfer: Transferable[]): void;
  addEventListener(type: 'message', listener: (event: MessageEvent<ToWorker>) => void): void;
}

const scope = self as unknown as WorkerScope;
const handle = createTraceWorker((message, transfer) => scope.postMessage(message, transfer));
scope.addEventListener('message', (event: MessageEvent<ToWorker>) => handle(event.data));
