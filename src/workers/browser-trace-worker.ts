/**
 * Entry of a browser module worker that traces tiles (the Node twin is src/node/node-trace-worker.ts).
 * Everything it does is in `createTraceWorker`; this file only binds it to the worker's global scope.
 */

import { defaultEngine, sharedScenesAvailable } from '../tracer/index.ts';
import { isWasmEngine, kernelModule } from '../tracer/kernel/engine.ts';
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
// Pre-warmed: the kernel build this worker will trace with is chosen and compiled now, while the
// page is still starting, not when the first render's scene arrives (on that render's critical
// path). A worker is started long before its first scene; messages that come meanwhile wait for
// this one task.
setTimeout(() => {
  const engine = defaultEngine();
  if (isWasmEngine(engine)) kernelModule(engine, sharedScenesAvailable());
}, 0);
