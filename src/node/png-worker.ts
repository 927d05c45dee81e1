/** Entry of a Node worker thread that encodes PNGs (`PngEncoder`): an image in, its file's bytes out. */

import { parentPort } from 'node:worker_threads';
import { encodePng } from './png.ts';
import type { PngJob, PngResult } from './png-encoder.ts';

if (!parentPort) throw new Error('png-worker must run as a worker thread');
const port = parentPort;
port.on('message', (job: PngJob) => {
  let result: PngResult;
  try {
    const png = encodePng(job.image);
    result = { id: job.id, png: new Uint8Array(png.buffer, png.byteOffset, png.byteLength) };
  } catch (error) {
    result = { id: job.id, error: String((error as Error)?.message ?? error) };
  }
  port.postMessage(result, 'png' in result ? [result.png.buffer as ArrayBuffer] : []);
});
