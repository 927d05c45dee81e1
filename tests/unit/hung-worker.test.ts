/**
 * A worker that hangs inside a tile (it never answers, as an endless loop in the tracer would)
 * is found by the pool's per-tile deadline, ended and replaced, and its tile traced again: with
 * in-process fake workers, and with real Node worker threads that loop forever.
 */

import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { createNodePool } from '../../src/node/node-pool.ts';
import { SampleImage, renderSamples } from '../../src/tracer/index.ts';
import { MAX_TREE_RAYS } from '../../src/scene-lang/index.ts';
import type { FromWorker, ToWorker } from '../../src/workers/protocol.ts';
import { HUNG_WORKER, TilePool, type TileDeadlines, type TracePort } from '../../src/workers/tile-pool.ts';
import { createTraceWorker } from '../../src/workers/trace-worker-core.ts';
import { buildClean } from '../support/scenes.ts';

const SCENE = 'global {\n width 300\n height 200\n}\neye {\n coords -100 0 0\n}\nlight {\n coords -50 40 40\n}\n' +
  'item {\n type sphere\n radius 20\n checkerboard 10\n}\nitem {\n type plane\n coords 0 0 -20\n}\n';

/** Short deadlines, so the test does not wait long for the pool to notice; nothing here is timed. */
const QUICK: TileDeadlines = { initialMs: 300, factor: 20, minimumMs: 100, checkEveryMs: 10 };

/** Runs the real worker core; `hangOn(message)` makes it swallow a tile and never answer again. */
class FakeWorker implements TracePort {
  private onMessage: (message: FromWorker) => void = () => {};
  private readonly handle = createTraceWorker((message) => setTimeout(() => !this.terminated && !this.hung && this.onMessage(message), 0));
  hung = false;
  terminated = false;

  constructor(private readonly hangOn: (message: ToWorker & { type: 'tile' }) => boolean) {}

  post(message: ToWorker): void {
    if (this.hung || this.terminated) return;
    if (message.type === 'tile' && this.hangOn(message)) {
      this.hung = true;
      return;
    }
    this.handle(message);
  }

  listen(onMessage: (message: FromWorker) => void): void {
    this.onMessage = onMessage;
  }

  terminate(): void {
    this.terminated = true;
  }
}

describe('a worker that hangs inside a tile', () => {
  const { packed } = buildClean(SCENE);
  const expected = renderSamples(packed).image.samples;

  it.each([
    ['before any tile came back (the initial deadline)', 0, true],
    ['after the rate was measured (the scaled deadline)', 20, false],
  ])('is replaced and its tile traced again, %s; the render completes with one notice', async (_, hangJob, initial) => {
    const workers: FakeWorker[] = [];
    let hangs = 1;
    const pool = new TilePool(
      () => {
        const worker = new FakeWorker((message) => message.jobId === hangJob && hangs-- > 0);
        workers.push(worker);
        return worker;
      },
      2,
      QUICK,
    );
    const notices: string[] = [];
    const image = new SampleImage(300, 200);
    await pool.render(packed, { onTile: (tile, samples) => image.paintTile(tile, samples), onWorkerError: (m) => notices.push(m) }).done;
    pool.close();
    expect(image.samples).toEqual(expected);
    expect(notices).toHaveLength(1);
    expect(notices[0]).toMatch(new RegExp(`^${HUNG_WORKER}: it spent \\d+ ms on a tile of \\d+ samples \\(allowed \\d+ ms\\)`));
    expect(notices[0].includes(`(allowed ${QUICK.initialMs} ms)`)).toBe(initial);
    const hung = workers.filter((w) => w.hung);
    expect(hung).toHaveLength(1);
    expect(hung[0].terminated).toBe(true);
    expect(workers).toHaveLength(3); // two, and the replacement
  });

  it('fails the render with a message when the tile hangs every worker it is given', async () => {
    const pool = new TilePool(() => new FakeWorker((message) => message.jobId === 5), 2, QUICK);
    const notices: string[] = [];
    const done = pool.render(packed, { onTile: () => {}, onWorkerError: (m) => notices.push(m) }).done;
    await expect(done).rejects.toThrow(/^tile 5 failed 3 times: a worker hung/);
    pool.close();
    expect(notices).toHaveLength(3);
  });
});

describe('a Node worker thread that hangs inside a tile', () => {
  it('is terminated and replaced; the render completes with the right samples and one notice', async () => {
    const { packed } = buildClean(SCENE);
    const expected = renderSamples(packed).image.samples;
    // The first worker to get tile 7 loops forever (workers share the flag), the rest trace normally.
    const hangOnce = new Int32Array(new SharedArrayBuffer(4));
    const pool = createNodePool(2, {
      entry: new URL('../support/hanging-node-worker.ts', import.meta.url),
      workerData: { hangOnJob: 7, hangOnce },
      deadlines: { initialMs: 5_000, factor: 20, minimumMs: 1_000, checkEveryMs: 50 },
    });
    const notices: string[] = [];
    const image = new SampleImage(300, 200);
    try {
      await pool.render(packed, { onTile: (tile, samples) => image.paintTile(tile, samples), onWorkerError: (m) => notices.push(m) }).done;
    } finally {
      pool.close();
    }
    expect(Atomics.load(hangOnce, 0)).toBe(1); // it did hang
    expect(image.samples).toEqual(expected);
    expect(notices.filter((m) => m.startsWith(HUNG_WORKER))).toHaveLength(1);
  });
});

describe('a scene whose ray trees would never end', () => {
  it('renders with each camera ray\'s tree cut at MAX_TREE_RAYS (tests/fuzz/regressions/exponential-ray-tree.rt)', async () => {
    const { packed, diagnostics } = buildClean(readFileSync(new URL('../fuzz/regressions/exponential-ray-tree.rt', import.meta.url), 'utf8'));
    expect(diagnostics.map((d) => d.message)).toEqual([expect.stringContaining(`the tracer stops each pixel's tree at ${MAX_TREE_RAYS} rays`)]);
    const pool = createNodePool(2);
    try {
      const { rays } = await pool.render(packed, { onTile: () => {} }).done;
      // Up to 2^50 rays per camera ray were asked for; every tree held MAX_TREE_RAYS at most.
      expect(rays.reflected + rays.transmitted).toBeLessThanOrEqual(rays.camera * MAX_TREE_RAYS);
      expect(rays.reflected + rays.transmitted).toBeGreaterThan(rays.camera * (MAX_TREE_RAYS / 2));
    } finally {
      pool.close();
    }
  });
});
