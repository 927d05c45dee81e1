/**
 * Entry of the browser's language worker: parses, compiles and packs the edited scene off the
 * page's main thread. Everything it does is in `createLanguageWorker`; this file only binds it to
 * the worker's global scope and gives it the browser's texture loader and a parse helper, a
 * worker of its own that reads the second half of a big scene's first parse.
 */

import { loadBrowserMeshes } from '../meshes/browser-meshes.ts';
import { loadBrowserTextures } from '../textures/browser-textures.ts';
import type { ToLanguageWorker } from './language-protocol.ts';
import { createLanguageWorker } from './language-worker-core.ts';
import { startParseHelper } from './parse-helper.ts';

/** The part of a dedicated worker's global scope used here (the project compiles against the DOM lib). */
interface WorkerScope {
  postMessage(message: unknown, transfer: Transferable[]): void;
  addEventListener(type: 'message', listener: (event: MessageEvent<ToLanguageWorker>) => void): void;
}

const scope = self as unknown as WorkerScope;
const handle = createLanguageWorker((message, transfer) => scope.postMessage(message, transfer), {
  loaders: { textures: loadBrowserTextures, meshes: loadBrowserMeshes },
  parseHelper: startParseHelper(),
});
scope.addEventListener('message', (event: MessageEvent<ToLanguageWorker>) => handle(event.data));
