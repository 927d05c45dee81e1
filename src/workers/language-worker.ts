/**
 * Entry of the browser's language worker: parses, compiles and packs the edited scene off the
 * page's main thread. Everything it does is in `createLanguageWorker`; this file only binds it to
 * the worker's global scope and gives it the browser's texture and mesh loaders.
 *
 * It starts no parse helper (`parse-helper.ts`): measured paired, a big scene's first parse read
 * on a second thread opened it no sooner on the 2 cores it was measured on, where the page
 * builds its editor's document and the trace workers start at the same time (see the README's
 * "Big scenes" section); a helper would be given here as `parseHelper: startParseHelper()`.
 *
 * It warms up when idle (`warm-up.ts`), so that the first big scene opened is read by fast code.
 */

import { loadBrowserMeshes } from '../meshes/browser-meshes.ts';
import { loadBrowserTextures } from '../textures/browser-textures.ts';
import type { ToLanguageWorker } from './language-protocol.ts';
import { createLanguageWorker } from './language-worker-core.ts';
import { warmUpWhenIdle } from './warm-up.ts';

/** The part of a dedicated worker's global scope used here (the project compiles against the DOM lib). */
interface WorkerScope {
  postMessage(message: unknown, transfer: Transferable[]): void;
  addEventListener(type: 'message', listener: (event: MessageEvent<ToLanguageWorker>) => void): void;
}

const scope = self as unknown as WorkerScope;
const handle = createLanguageWorker((message, transfer) => scope.postMessage(message, transfer), {
  loaders: { textures: loadBrowserTextures, meshes: loadBrowserMeshes },
});
const notIdle = warmUpWhenIdle();
scope.addEventListener('message', (event: MessageEvent<ToLanguageWorker>) => {
  notIdle();
  handle(event.data);
});
