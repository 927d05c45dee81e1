/**
 * The tile pool's scheduling, with in-process fake workers: what goes out when, what comes back
 * painted, what is dropped, and what happens when a worker dies.
 */

import { describe, expect, it } from 'vitest';
import { SAMPLE_BYTES, SampleImage, planTiles, renderSamples, sampleCount, type Tile } from '../../src/tracer/index.ts';
import type { FromWorker, ToWorker } from '../../src/workers/protocol.ts';
import { MAX_TILES_IN_FLIGHT, MIN_TILES_IN_FLIGHT, QUEUED_WORK_MS, RenderCancelled, TilePool, type TracePort } from '../../src/workers/tile-pool.ts';
import { createTraceWorker } from '../../src/workers/trace-worker-core.ts';
import { buildClean } from '../support/scenes.ts';

const SCENE = 'global {\n width 100\n height 70\n}\neye {\n coords -100 0 0\n}\nlight {\n coords -50 40 40\n}\n' +
  'item {\n type sphere\n radius 20\n checkerboard 10\n}\nitem {\n type plane\n coords 0 0 -20\n}\n';

/** A worker that runs the real trace-worker core, answering on a later task, and records what it got. */
class FakeWorker implements TracePort {
  readonly received: ToWorker[] = [];
  /** Tiles handed over and not yet answered, at the moment each was handed over. */
  readonly outstandingAtPost: number[] = [];
  /** The samples of the tiles handed over and not yet answered, at the moment each was handed over. */
  readonly outstandingSamplesAtPost: number[] = [];
  private outstanding = 0;
  private outstandingSamples = 0;
  /** When set, each tile reports this many ms of tracing per sample instead of its real time. */
  msPerSample: number | null = null;
  private onMessage: (message: FromWorker) => void = () => {};
  private onFailure: (reason: string) => void = () => {};
  private readonly handle = createTraceWorker((message) => {
    if (message.type === 'tile-done' && this.msPerSample !== null) {
      message = { ...message, report: { ...message.report, msTrace: (message.samples.length / SAMPLE_BYTES) * this.msPerSample } };
    }
    const samples = message.type === 'tile-done' ? message.samples.length / SAMPLE_BYTES : 0;
    setTimeout(() => {
      this.outstanding--;
      this.outstandingSamples -= samples;
      if (!this.dead) this.onMessage(message);
    }, 0);
  });
  dead = false;
  /** When set, the worker dies instead of answering its n-th tile. */
  dieOnTile = -1;
  private tiles = 0;

  post(message: ToWorker): void {
    if (this.dead) return;
    this.received.push(message);
    if (message.type === 'tile') {
      this.outstandingAtPost.push(++this.outstanding);
      this.outstandingSamplesAtPost.push((this.outstandingSamples += sampleCount(message.tile)));
      if (++this.tiles === this.dieOnTile) {
        this.dead = true;
        setTimeout(() => this.onFailure('it was killed by the test'), 0);
        return;
      }
    }
    this.handle(message);
  }

  listen(onMessage: (message: FromWorker) => void, onFailure: (reason: string) => void): void {
    this.onMessage = onMessage;
    this.onFailure = onFailure;
  }

  terminate(): void {
    this.dead = true;
  }
}

function poolOf(count: number, setUp: (worker: FakeWorker, index: number) => void = () => {}) {
  const workers: FakeWorker[] = [];
  const pool = new TilePool(() => {
    const worker = new FakeWorker();
    setUp(worker, workers.length);
    workers.push(worker);
    return worker;
  }, count);
  return { pool, workers };
}

describe('the tile pool', () => {
  const { packed } = buildClean(SCENE);
  const expected = renderSamples(packed).image.samples;

  it('paints every tile once and ends on the same samples as one thread', async () => {
    const { pool, workers } = poolOf(3);
    const image = new SampleImage(100, 70);
    const seen: Tile[] = [];
    const stats = await pool.render(packed, {
      onTile(tile, samples) {
        seen.push(tile);
        image.paintTile(tile, samples);
      },
    }).done;
    expect(seen).toHaveLength(planTiles(100, 70).length);
    expect(stats.tiles).toBe(seen.length);
    expect(stats.rays.camera).toBe(100 * 70);
    expect(image.samples).toEqual(expected);
    // Each worker got the scene once, and never more tiles at a time than the most a queue holds.
    for (const worker of workers) {
      expect(worker.received.filter((m) => m.type === 'scene')).toHaveLength(1);
      expect(Math.max(...worker.outstandingAtPost)).toBeLessThanOrEqual(MAX_TILES_IN_FLIGHT);
    }
    pool.close();
  });

  it('queues more than two tiles with a worker only while they hold less than a frame of tracing at the measured rate', async () => {
    // Cheap tiles (a 64-tile of the 1-pass, 3 072 samples, "takes" 0.9 ms): a queue holds several.
    const msPerSample = 0.0003;
    const { pool, workers } = poolOf(2, (worker) => (worker.msPerSample = msPerSample));
    await pool.render(packed, { onTile() {} }).done;
    for (const worker of workers) {
      worker.outstandingAtPost.forEach((outstanding, i) => {
        if (outstanding > MIN_TILES_IN_FLIGHT) expect(worker.outstandingSamplesAtPost[i] * msPerSample).toBeLessThanOrEqual(QUEUED_WORK_MS);
        expect(outstanding).toBeLessThanOrEqual(MAX_TILES_IN_FLIGHT);
      });
    }
    expect(Math.max(...workers.flatMap((worker) => worker.outstandingAtPost))).toBeGreaterThan(MIN_TILES_IN_FLIGHT);
    pool.close();
  });

  it('keeps two tiles with a worker when its tiles are slow, and before any has come back', async () => {
    // Dear tiles (1 ms a sample): two tiles already hold more than a queue may.
    const { pool, workers } = poolOf(2, (worker) => (worker.msPerSample = 1));
    await pool.render(packed, { onTile() {} }).done;
    for (const worker of workers) expect(Math.max(...worker.outstandingAtPost)).toBe(MIN_TILES_IN_FLIGHT);
    pool.close();
  });

  it('hands out no later tile until the first pass has come back', async () => {
    const { pool, workers } = poolOf(2);
    let firstPassBack = 0;
    const firstPassTiles = planTiles(100, 70).filter((t) => t.pass === 0).length;
    const laterTilesPostedEarly: number[] = [];
    const originalPost = workers.map((w) => w.post.bind(w));
    workers.forEach((worker, i) => {
      worker.post = (message) => {
        if (message.type === 'tile' && message.tile.pass > 0 && firstPassBack < firstPassTiles) laterTilesPostedEarly.push(message.jobId);
        originalPost[i](message);
      };
    });
    await pool.render(packed, {
      onTile(tile) {
        if (tile.pass === 0) firstPassBack++;
      },
    }).done;
    expect(laterTilesPostedEarly).toEqual([]);
    pool.close();
  });

  it('sends only a new render id when the scene is the one a worker holds', async () => {
    const { pool, workers } = poolOf(1);
    await pool.render(packed, { onTile() {} }).done;
    await pool.render(packed, { onTile() {} }).done;
    const scenes = workers[0].received.filter((m) => m.type === 'scene');
    expect(scenes.map((m) => m.type === 'scene' && m.packed !== null)).toEqual([true, false]);
    pool.close();
  });

  it('drops the results of a render replaced by another', async () => {
    const { pool } = poolOf(2);
    const stale: Tile[] = [];
    const first = pool.render(packed, { onTile: (tile) => stale.push(tile) });
    const image = new SampleImage(100, 70);
    const second = pool.render(packed, { onTile: (tile, samples) => image.paintTile(tile, samples) });
    await expect(first.done).rejects.toBeInstanceOf(RenderCancelled);
    await second.done;
    expect(stale).toEqual([]);
    expect(image.samples).toEqual(expected);
    pool.close();
  });

  it('replaces a worker that dies and hands its tiles out again', async () => {
    const errors: string[] = [];
    const { pool, workers } = poolOf(2, (worker, index) => {
      if (index === 0) worker.dieOnTile = 3;
    });
    const image = new SampleImage(100, 70);
    await pool.render(packed, {
      onTile: (tile, samples) => image.paintTile(tile, samples),
      onWorkerError: (message) => errors.push(message),
    }).done;
    expect(workers).toHaveLength(3);
    expect(errors[0]).toBe('a worker died: it was killed by the test');
    expect(image.samples).toEqual(expected);
    pool.close();
  });

  it('gives up on a tile that fails three times, rather than loop', async () => {
    const { pool } = poolOf(1, (worker) => {
      worker.dieOnTile = 1;
    });
    await expect(pool.render(packed, { onTile() {} }).done).rejects.toThrow(/failed 3 times: a worker died/);
    pool.close();
  });
});
