/**
 * What a trace worker does with each message, independent of the host (browser Worker or Node
 * worker thread): keep one tile renderer per render, trace tiles into fresh buffers, and send
 * them back as transferables.
 */

import { SAMPLE_BYTES, TileRenderer, sampleCount } from '../tracer/index.ts';
import type { FromWorker, ToWorker } from './protocol.ts';

export type PostToOwner = (message: FromWorker, transfer: ArrayBuffer[]) => void;

export function createTraceWorker(post: PostToOwner): (message: ToWorker) => void {
  let renderId = -1;
  let renderer: TileRenderer | null = null;
  return (message) => {
    if (message.type === 'scene') {
      renderId = message.renderId;
      // A fresh renderer even for the same scene: nothing of one render carries into the next.
      const packed = message.packed ?? renderer?.packed;
      renderer = packed ? new TileRenderer(packed) : null;
      return;
    }
    if (message.renderId !== renderId || renderer === null) {
      post({ type: 'tile-failed', renderId: message.renderId, jobId: message.jobId, message: 'the worker has no scene for this render' }, []);
      return;
    }
    try {
      const samples = new Uint8Array(sampleCount(message.tile) * SAMPLE_BYTES);
      const before = { ...renderer.tracer.rays };
      renderer.traceTile(message.tile, samples);
      const after = renderer.tracer.rays;
      const rays = {
        camera: after.camera - before.camera,
        shadow: after.shadow - before.shadow,
        reflected: after.reflected - before.reflected,
        transmitted: after.transmitted - before.transmitted,
      };
      post({ type: 'tile-done', renderId, jobId: message.jobId, samples, rays }, [samples.buffer]);
    } catch (error) {
      post({ type: 'tile-failed', renderId, jobId: message.jobId, message: String((error as Error)?.stack ?? error) }, []);
    }
  };
}
