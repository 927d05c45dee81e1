/**
 * Entry of the language worker's helper, a worker of its own: for a big scene's first parse it
 * reads the text from a cut to its end (`readPart`) while the language worker reads up to the
 * cut, so the parse runs on both cores (`parse-parts.ts`). Its arrays go back transferred.
 */

import { partBuffers, readPart } from '../scene-lang/parse-parts.ts';
import type { ParseHelperReply, ParseHelperRequest } from './parse-helper.ts';

/** The part of a dedicated worker's global scope used here (the project compiles against the DOM lib). */
interface WorkerScope {
  postMessage(message: ParseHelperReply, transfer: Transferable[]): void;
  addEventListener(type: 'message', listener: (event: MessageEvent<ParseHelperRequest>) => void): void;
}

const scope = self as unknown as WorkerScope;
scope.addEventListener('message', ({ data: { id, text, from } }) => {
  const part = readPart(text, from);
  scope.postMessage({ id, part }, partBuffers(part));
});
