/**
 * What a trace worker does with each message, independent of the host (browser Worker or Node
 * worker thread): keep one tile tracer per render, trace tiles (colours and item ids) into fresh
 * buffers, and send them back as transferables; or, where the render shares a frame, paint the
 * colours into it (`FramePainter`) and send back only the ids.
 */

import { SAMPLE_BYTES, createTileTracer, defaultEngine, isPathTile, sampleCount, type PackedScene, type TileTracer, type TraceEngine } from '../tracer/index.ts';
import { FramePainter } from '../tracer/image/shared-frame.ts';
import { PATH_SUM_FIELDS } from '../tracer/layout.ts';
import type { FromWorker, TileReport, ToWorker } from './protocol.ts';

export type PostToOwner = (message: FromWorker, transfer: ArrayBuffer[]) => void;

/** The buffers of an answer to transfer: the tile's own (the shared empty ones stay). */
const handedOver = (...buffers: (Uint8Array | Float64Array | Int32Array)[]): ArrayBuffer[] =>
  buffers.filter((array) => array.length > 0).map((array) => array.buffer as ArrayBuffer);

export function createTraceWorker(post: PostToOwner): (message: ToWorker) => void {
  let renderId = -1;
  let packed: PackedScene | null = null;
  let tracer: TileTracer | null = null;
  let engine: TraceEngine = 'js';
  /** Why this render's tracer could not be made (a build that cannot run here, a layout mismatch, memory that cannot grow), or null. */
  let tracerFailure: string | null = null;
  /** The render's shared frame, or null when the owner paints. */
  let painter: FramePainter | null = null;
  /** A painting worker's tile buffers, reused: they are not handed over. */
  let samplesScratch = new Uint8Array(0);
  let sumsScratch = new Float64Array(0);
  const noSamples = new Uint8Array(0);
  const noSums = new Float64Array(0);
  const noIds = new Int32Array(0);
  return (message) => {
    if (message.type === 'scene') {
      renderId = message.renderId;
      painter = message.frame ? new FramePainter(message.frame) : null;
      // The same scene again (packed null) restarts its tracer: nothing of one render carries
      // into the next, and a kernel keeps its memory.
      // (A pool's engine is the same for every render, so a restarted tracer is still its.)
      if (message.packed) {
        packed = message.packed;
        engine = message.engine ?? defaultEngine();
        // A tracer that cannot be made must not end the worker (the pool would replace it, fail
        // again, and end the render "a worker died"): each tile of the render says why instead.
        try {
          tracer = createTileTracer(packed, engine);
          tracerFailure = null;
        } catch (error) {
          tracer = null;
          tracerFailure = `the ${engine} tracer could not start: ${error instanceof Error ? error.message : String(error)}`;
        }
      } else {
        tracer?.restart();
      }
      return;
    }
    if (message.renderId === renderId && tracerFailure !== null) {
      post({ type: 'tile-failed', renderId, jobId: message.jobId, message: tracerFailure }, []);
      return;
    }
    if (message.renderId !== renderId || tracer === null) {
      post({ type: 'tile-failed', renderId: message.renderId, jobId: message.jobId, message: 'the worker has no scene for this render' }, []);
      return;
    }
    try {
      const tile = message.tile;
      const count = sampleCount(tile);
      const before = tracer.rayCounts();
      const started = performance.now();
      // Fresh buffers per tile, handed over (transferred) with the answer; a painting worker's
      // colours stay here, in buffers it reuses.
      let answer: (report: TileReport) => void;
      let result: Uint8Array | Float64Array;
      let resultIds: Int32Array;
      if (isPathTile(tile)) {
        const length = count * PATH_SUM_FIELDS;
        if (painter && sumsScratch.length < length) sumsScratch = new Float64Array(length);
        const sums = painter ? sumsScratch.subarray(0, length).fill(0) : new Float64Array(length);
        // Picking reads the first sample's ids; later ranges spare them.
        const ids = new Int32Array(tile.firstSample === 0 ? count : 0);
        tracer.tracePathTile(tile, tile.firstSample, tile.endSample, sums, tile.firstSample === 0 ? ids : undefined);
        result = sums;
        resultIds = ids;
        const sent = painter ? noSums : sums;
        const sentIds = painter?.paintsItemIds ? noIds : ids;
        answer = (report) => post({ type: 'path-tile-done', renderId, jobId: message.jobId, sums: sent, ids: sentIds, report }, handedOver(sent, sentIds));
      } else {
        const bytes = count * SAMPLE_BYTES;
        if (painter && samplesScratch.length < bytes) samplesScratch = new Uint8Array(bytes);
        const samples = painter ? samplesScratch.subarray(0, bytes) : new Uint8Array(bytes);
        const ids = new Int32Array(count);
        tracer.traceTile(tile, samples, ids);
        result = samples;
        resultIds = ids;
        const sent = painter ? noSamples : samples;
        const sentIds = painter?.paintsItemIds ? noIds : ids;
        answer = (report) => post({ type: 'tile-done', renderId, jobId: message.jobId, samples: sent, ids: sentIds, report }, handedOver(sent, sentIds));
      }
      const traced = performance.now();
      const msTrace = traced - started;
      // A frame taken from this render (stopped or replaced) is left alone: the answer is dropped anyway.
      const msPaint = painter ? (painter.paint(tile, result, resultIds), performance.now() - traced) : undefined;
      const after = tracer.rayCounts();
      const rays = {
        camera: after.camera - before.camera,
        shadow: after.shadow - before.shadow,
        reflected: after.reflected - before.reflected,
        transmitted: after.transmitted - before.transmitted,
      };
      answer(msPaint === undefined ? { rays, engine, msTrace } : { rays, engine, msTrace, msPaint });
    } catch (error) {
      post({ type: 'tile-failed', renderId, jobId: message.jobId, message: String((error as Error)?.stack ?? error) }, []);
    }
  };
}
