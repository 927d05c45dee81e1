/**
 * PNG encoding on a worker thread of its own, so that a batch encodes one scene's image while the
 * next scene renders instead of leaving the trace workers idle meanwhile (encoding a render costs
 * about a third of rendering it). The bytes are `encodePng`'s.
 */

import type { Worker } from 'node:worker_threads';
import { startWorker } from './node-pool.ts';
import type { RgbaImage } from './png.ts';

/** Owner → PNG worker. */
export interface PngJob {
  readonly id: number;
  readonly image: RgbaImage;
}

/** PNG worker → owner: the file's bytes, or the error's text. */
export type PngResult = { readonly id: number; readonly png: Uint8Array } | { readonly id: number; readonly error: string };

/** The worker's entry (the Node build rewrites this to the URL of its bundled chunk, as node-pool.ts's). */
const PNG_WORKER_ENTRY = new URL('./png-worker.ts', import.meta.url);

/** One PNG worker thread, started on the first image and ended by `close`. */
export class PngEncoder {
  private worker: Worker | null = null;
  private nextId = 1;
  private readonly waiting = new Map<number, { resolve: (png: Uint8Array) => void; reject: (error: Error) => void }>();

  /** Encodes `image`; its pixels are moved to the worker (when they fill their buffer), so the image must not be used afterwards. */
  encode(image: RgbaImage): Promise<Uint8Array> {
    const worker = this.start();
    const id = this.nextId++;
    // Only a buffer the image has to itself may move (a view into a larger one is copied).
    const data = image.data.byteOffset === 0 && image.data.byteLength === image.data.buffer.byteLength ? image.data : image.data.slice();
    return new Promise((resolve, reject) => {
      this.waiting.set(id, { resolve, reject });
      const job: PngJob = { id, image: { width: image.width, height: image.height, data } };
      worker.postMessage(job, [data.buffer as ArrayBuffer]);
    });
  }

  /** Ends the worker (a later `encode` starts another). */
  close(): void {
    void this.worker?.terminate();
    this.worker = null;
  }

  private start(): Worker {
    if (this.worker) return this.worker;
    const worker = startWorker(PNG_WORKER_ENTRY);
    const failAll = (reason: string) => {
      for (const { reject } of this.waiting.values()) reject(new Error(`the PNG worker failed: ${reason}`));
      this.waiting.clear();
      if (this.worker === worker) this.worker = null;
    };
    worker.on('message', (result: PngResult) => {
      const waiter = this.waiting.get(result.id);
      this.waiting.delete(result.id);
      if ('png' in result) waiter?.resolve(result.png);
      else waiter?.reject(new Error(result.error));
    });
    worker.on('error', (error) => failAll(error.message));
    worker.on('exit', (code) => {
      if (this.waiting.size > 0) failAll(`it exited with code ${code}`);
    });
    // An idle encoder must not keep the process alive.
    worker.unref();
    this.worker = worker;
    return worker;
  }
}
