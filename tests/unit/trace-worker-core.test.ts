/** The trace worker's core when its tracer cannot be made: it answers each tile with the reason, and lives on. */

import { describe, expect, it } from 'vitest';
import type { PackedScene } from '../../src/tracer/index.ts';
import type { FromWorker } from '../../src/workers/protocol.ts';
import { createTraceWorker } from '../../src/workers/trace-worker-core.ts';
import { buildClean } from '../support/scenes.ts';

const SCENE = 'global {\n width 40\n height 30\n}\neye {\n coords -100 0 0\n}\nlight {\n coords -50 40 40\n}\nitem {\n type sphere\n radius 20\n}\n';

describe('trace worker core', () => {
  it('answers every tile with tile-failed and the reason when its tracer cannot be made, and traces the next scene', () => {
    const posted: FromWorker[] = [];
    const handle = createTraceWorker((message) => posted.push(message));
    // A scene whose buffers are not the layout the kernel reads: making its tracer throws.
    const broken: PackedScene = { buffer: new ArrayBuffer(8), byteOffset: 0, byteLength: 8 };
    expect(() => handle({ type: 'scene', renderId: 1, packed: broken, engine: 'js' })).not.toThrow();
    const tile = { pass: 0, x0: 0, y0: 0, x1: 32, y1: 30 };
    handle({ type: 'tile', renderId: 1, jobId: 0, tile });
    handle({ type: 'tile', renderId: 1, jobId: 1, tile });
    expect(posted).toHaveLength(2);
    for (const [jobId, message] of posted.entries()) {
      expect(message).toMatchObject({ type: 'tile-failed', renderId: 1, jobId });
      expect((message as Extract<FromWorker, { type: 'tile-failed' }>).message).toMatch(/^the js tracer could not start: ./);
    }
    // The worker lives on: the next render's scene traces.
    handle({ type: 'scene', renderId: 2, packed: buildClean(SCENE).packed, engine: 'js' });
    handle({ type: 'tile', renderId: 2, jobId: 0, tile });
    expect(posted[2]).toMatchObject({ type: 'tile-done', renderId: 2, jobId: 0 });
  });
});
