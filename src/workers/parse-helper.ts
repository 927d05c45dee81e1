/**
 * The language worker's side of its parse helper (`parse-helper-worker.ts`): started with the
 * language worker, so that it is ready when a big scene is opened; asked for the part of a text
 * from a cut. A helper that cannot start or fails answers null from then on, and the language
 * worker reads the whole text itself.
 */

import type { ParsedPart } from '../scene-lang/parse-parts.ts';

export interface ParseHelperRequest {
  readonly id: number;
  readonly text: string;
  readonly from: number;
}

export interface ParseHelperReply {
  readonly id: number;
  readonly part: ParsedPart;
}

/** Reads `text` from `from` on another thread; null when that thread is not there. */
export type ParseHelper = (text: string, from: number) => Promise<ParsedPart | null>;

export function startParseHelper(start = () => new Worker(new URL('./parse-helper-worker.ts', import.meta.url), { type: 'module', name: 'parse helper' })): ParseHelper {
  const waiting = new Map<number, (part: ParsedPart | null) => void>();
  let nextId = 1;
  let worker: Worker | null = null;
  const fail = () => {
    worker?.terminate();
    worker = null;
    for (const answer of waiting.values()) answer(null);
    waiting.clear();
  };
  try {
    worker = start();
    worker.addEventListener('message', ({ data }: MessageEvent<ParseHelperReply>) => {
      waiting.get(data.id)?.(data.part);
      waiting.delete(data.id);
    });
    worker.addEventListener('error', (event) => {
      event.preventDefault();
      fail();
    });
    worker.addEventListener('messageerror', fail);
  } catch {
    // Workers cannot start here (nested workers missing or forbidden): the parse stays on one thread.
    worker = null;
  }
  return (text, from) => {
    if (!worker) return Promise.resolve(null);
    const id = nextId++;
    return new Promise((resolve) => {
      waiting.set(id, resolve);
      worker!.postMessage({ id, text, from } satisfies ParseHelperRequest);
    });
  };
}
