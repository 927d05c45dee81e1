/**
 * The tile pool's scheduling, with in-process fake workers: what goes out when, what comes back
 * painted, what is dropped, and what happens when a worker dies.
 */

import { describe, expect, it } from 'vitest';
import { SampleImage, planTiles, renderSamples, type Tile } from '../../src/tracer/index.ts';
import type { FromWorker, ToWorker } from '../../src/workers/protocol.ts';
import { RenderCancelled, TilePool, type TracePort } from '../../src/workers/tile-pool.ts';
import { createTraceWorker } from '../../src/workers/trace-worker-core.ts';
import { buildClean } from '../support/scenes.ts';

const SCENE = 'global {\n width 100\n height 70\n}\neye {\n coords -100 0 0\n}\nlight {\n coords -50 40 40\n}\n' +
  'item {\n type sphere\n radius 20\n checkerboard 10\n}\nitem {\n type plane\n coords 0 0 -20\n}\n';

/** A worker that runs the real trace-worker core, answering on a later task, and records what it got. */
class FakeWorker implements TracePort {
  readonly received: ToWorker[] = [];
  /** Tiles handed over and not yet answered, at the moment each was handed over. */
  readonly outstandingAtPost: number[] = [];
  private outstanding = 0;
  private onMessage: (message: FromWorker) => void = () => {};
  private onFailure: (reason: string) => void = () => {};
  private readonly handle = createTraceWorker((message) => {
    setTimeout(() => {
      this.outstanding--;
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
    // Each worker got the scene once, and at most two tiles at a time.
    for (const worker of workers) {
      expect(worker.received.filter((m) => m.type === 'scene')).toHaveLength(1);
      expect(Math.max(...worker.outstandingAtPost)).toBeLessThanOrEqual(2);
    }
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
