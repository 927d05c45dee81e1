/**
 * A pool of trace workers and the scheduling of one render's tiles over it, the same for the
 * browser and for Node: tiles are handed out pass by pass from a queue as workers free up, the
 * scene goes to each worker once per render, and a worker that dies is replaced and its tile
 * handed out again. Workers are created once and kept for later renders.
 */

import { REFINE_PASS, isPathTraced, planPathTiles, planTiles, refineSampleWeight, refinesEdges, sampleBufferSize, sampleCount, samplesPerPixel, samplesPerTilePixel, type PackedScene, type PathTile, type RayCounts, type Tile } from '../tracer/index.ts';
import type { TraceEngine } from '../tracer/kernel/engine.ts';
import type { SharedFrame } from '../tracer/image/shared-frame.ts';
import type { FromWorker, TileReport, ToWorker } from './protocol.ts';

/** One worker as the pool sees it, whatever the host. */
export interface TracePort {
  post(message: ToWorker): void;
  /** Registers the handlers; called once per port. */
  listen(onMessage: (message: FromWorker) => void, onFailure: (reason: string) => void): void;
  terminate(): void;
}

export interface RenderCallbacks {
  /**
   * A tile's samples, as soon as they arrive (3 bytes per sample, `forEachSample` order), its
   * worker's report (the rays it took, the tracer that traced it and how long that took), and the
   * item id of each sample (see `tile-done`).
   */
  onTile(tile: Tile, samples: Uint8Array, report: TileReport, ids: Int32Array): void;
  /**
   * A path tile's sums (`PATH_SUM_FIELDS` per traced pixel, `forEachSample` order) and, for a
   * range from the first sample, its item ids (else empty; see `path-tile-done`). A render of a
   * path traced scene needs it.
   */
  onPathTile?(tile: PathTile, sums: Float64Array, report: TileReport, ids: Int32Array): void;
  /** A worker failed (it is replaced, its tile retried); for showing, not for control. */
  onWorkerError?(message: string): void;
}

export interface RenderStats {
  readonly tiles: number;
  readonly rays: RayCounts;
  /** Milliseconds the workers spent tracing, all of them together. */
  readonly msTrace: number;
}

export interface RenderHandle {
  /** Settles when every tile is painted (resolves) or the render is cancelled or fails (rejects). */
  readonly done: Promise<RenderStats>;
  /** Stops handing out tiles; results still in flight are dropped. */
  cancel(): void;
}

/** How often one tile may fail before the render gives up (a deterministic bug would loop). */
const MAX_TILE_ATTEMPTS = 3;
/**
 * Tiles handed to one worker before it has answered: at least two, so a worker starts its next
 * tile while the owner (a busy page's main thread) is still handling the last one's result.
 */
export const MIN_TILES_IN_FLIGHT = 2;
/**
 * More tiles, while the worker's queue holds less than `QUEUED_WORK_MS` of tracing at the
 * render's measured rate, up to this many. A page's thread answers late: a tile's result waits
 * while it draws a frame (style, layout, paint and the canvas's commit take several ms), so a
 * worker with two small tiles ran dry for most of a small render (docs/browser-app.md, "A
 * render's critical path").
 */
export const MAX_TILES_IN_FLIGHT = 8;
/**
 * The tracing, in ms, that a worker's tiles in flight may add up to with a third tile or more:
 * about a frame of the owner's, and the most that a cancelled render's queued tiles (traced and
 * dropped) then hold up the next render's, beyond two tiles.
 */
export const QUEUED_WORK_MS = 12;

/**
 * When a worker counts as hung (a loop inside the tracer never answers, and a thread cannot be
 * interrupted): its oldest tile has taken longer than its samples at the render's measured rate
 * allow. The worker is then ended and replaced and its tiles handed out again.
 */
export interface TileDeadlines {
  /** Before any tile of the render has come back, the allowance of a tile. */
  readonly initialMs: number;
  /** A tile may take this many times its samples at the render's mean time per sample so far… */
  readonly factor: number;
  /** …but never less than this (timers and a busy machine jitter by tens of ms). */
  readonly minimumMs: number;
  /** How often the pool looks for a hung worker while a render runs. */
  readonly checkEveryMs: number;
}

/**
 * Generous, since a false alarm costs a tile traced twice while a missed hang costs the render:
 * tiles of one pass differ in cost by more than tenfold (sky against a mirror).
 */
export const DEFAULT_TILE_DEADLINES: TileDeadlines = { initialMs: 30_000, factor: 50, minimumMs: 3_000, checkEveryMs: 250 };

/** The start of the notice a hung worker gives (one per hung worker, through `onWorkerError`). */
export const HUNG_WORKER = 'a worker hung';

/**
 * A tile's samples as deadlines, progress and the measured rate count them: a sample of the
 * adaptive refine pass may cost many of the earlier passes' (`refineSampleWeight`). Returns the
 * weighing of `packed`'s tiles, its refine weight worked out once.
 */
export function tileWeigher(packed: PackedScene): (tile: Tile) => number {
  const refineWeight = refineSampleWeight(packed);
  return (tile) => sampleCount(tile) * samplesPerTilePixel(tile) * (tile.pass === REFINE_PASS ? refineWeight : 1);
}

/** Every tile of a scene's frame, in the order the pool hands them out: a path traced scene's accumulate `spp` samples. */
export function planScene(packed: PackedScene): Tile[] {
  const { width, height } = sampleBufferSize(packed);
  if (isPathTraced(packed)) return planPathTiles(width, height, samplesPerPixel(packed));
  return planTiles(width, height, refinesEdges(packed));
}

/** The samples a worker has been handed and not yet answered (a stale render's among them: they hold it up as much). */
function queuedSamples(slot: Slot): number {
  let samples = 0;
  for (const entry of slot.inFlight) samples += entry.samples;
  return samples;
}

export class RenderCancelled extends Error {
  constructor() {
    super('render cancelled');
    this.name = 'RenderCancelled';
  }
}

interface Slot {
  port: TracePort;
  /** The render whose scene this worker holds, and that scene. */
  sceneOf: number;
  scene: PackedScene | null;
  /** The tiles it has been handed and not yet answered, by render. */
  readonly inFlight: { renderId: number; job: number; samples: number }[];
  /** When its oldest tile in flight became the one it works on (performance.now()). */
  headSince: number;
}

interface ActiveRender {
  readonly id: number;
  readonly packed: PackedScene;
  readonly tiles: readonly Tile[];
  /** Each tile's work, in samples (`tileWeigher`). */
  readonly weights: readonly number[];
  readonly callbacks: RenderCallbacks;
  /** The frame its workers paint into themselves, if the owner shares one. */
  readonly frame: SharedFrame | undefined;
  /** Job ids still to hand out, in order (retries go to the front). */
  readonly queue: number[];
  readonly attempts: number[];
  remaining: number;
  /** Tiles of the first pass not yet answered; later tiles wait for them (see `dispatch`). */
  firstPassRemaining: number;
  readonly rays: RayCounts;
  /** Milliseconds the workers report having traced (the render's statistics). */
  msTrace: number;
  /** Time workers spent on the tiles that came back, as this side saw it, and their samples: the measured rate. */
  tracedMs: number;
  tracedSamples: number;
  /** The samples of the tiles whose reported tracing time `msTrace` sums: the workers' own rate, which sizes their queues. */
  reportedSamples: number;
  resolve(stats: RenderStats): void;
  reject(error: Error): void;
}

export class TilePool {
  private readonly slots: Slot[] = [];
  private nextRenderId = 1;
  private active: ActiveRender | null = null;
  private watchdog: ReturnType<typeof setInterval> | null = null;

  constructor(
    private readonly createPort: () => TracePort,
    readonly size: number,
    private readonly deadlines: TileDeadlines = DEFAULT_TILE_DEADLINES,
    /** The engine every worker traces with; by default each worker's fastest. */
    private readonly engine?: TraceEngine,
  ) {
    if (!(size >= 1)) throw new Error(`a pool needs at least one worker, got ${size}`);
    for (let i = 0; i < size; i++) this.slots.push(this.openSlot());
  }

  private openSlot(): Slot {
    const slot: Slot = { port: this.createPort(), sceneOf: -1, scene: null, inFlight: [], headSince: 0 };
    slot.port.listen(
      (message) => this.onMessage(slot, message),
      (reason) => this.onFailure(slot, reason),
    );
    return slot;
  }

  /**
   * Starts rendering `packed`, cancelling any render still running. `tiles` (by default the whole
   * plan, `planTiles`) may be a part of the plan: a shard's share of the frame. With `frame` the
   * workers paint the tiles into it and the callbacks get no samples or sums (see `tile-done`).
   */
  render(packed: PackedScene, callbacks: RenderCallbacks, tiles: readonly Tile[] = planScene(packed), frame?: SharedFrame): RenderHandle {
    this.cancelActive();
    let resolve!: (stats: RenderStats) => void;
    let reject!: (error: Error) => void;
    const done = new Promise<RenderStats>((res, rej) => {
      resolve = res;
      reject = rej;
    });
    const weigh = tileWeigher(packed);
    const render: ActiveRender = {
      id: this.nextRenderId++,
      packed,
      tiles,
      weights: tiles.map(weigh),
      callbacks,
      frame,
      queue: tiles.map((_, i) => i),
      attempts: tiles.map(() => 0),
      remaining: tiles.length,
      firstPassRemaining: tiles.filter((tile) => tile.pass === 0).length,
      rays: { camera: 0, shadow: 0, reflected: 0, transmitted: 0 },
      msTrace: 0,
      tracedMs: 0,
      tracedSamples: 0,
      reportedSamples: 0,
      resolve,
      reject,
    };
    this.active = render;
    if (tiles.length === 0) resolve({ tiles: 0, rays: render.rays, msTrace: 0 });
    else {
      this.watchForHungWorkers();
      this.dispatch();
    }
    return {
      done,
      cancel: () => {
        if (this.active === render) this.cancelActive();
      },
    };
  }

  /** Ends every worker; the pool cannot be used afterwards. */
  close(): void {
    this.cancelActive();
    if (this.watchdog !== null) clearInterval(this.watchdog);
    this.watchdog = null;
    for (const slot of this.slots) slot.port.terminate();
    this.slots.length = 0;
  }

  private cancelActive(): void {
    const render = this.active;
    if (!render) return;
    this.active = null;
    // Busy workers finish their tile; its result is dropped by its render id.
    render.reject(new RenderCancelled());
  }

  private dispatch(): void {
    const render = this.active;
    if (!render) return;
    // Before any tile has come back the rate is unknown, and each worker gets the two tiles.
    const msPerSample = render.reportedSamples > 0 ? render.msTrace / render.reportedSamples : Infinity;
    // Round by round, so that free workers share the first tiles (the 32-pass) evenly.
    for (let depth = 1; depth <= MAX_TILES_IN_FLIGHT; depth++) {
      for (const slot of this.slots) {
        if (slot.inFlight.length >= depth) continue;
        const next = render.queue[0];
        if (next === undefined) return;
        // The first pass is a barrier: while its results are on their way, workers busy with
        // later tiles would take the cores the owner needs to receive and paint it.
        if (render.tiles[next].pass > 0 && render.firstPassRemaining > 0) return;
        if (depth > MIN_TILES_IN_FLIGHT && (queuedSamples(slot) + render.weights[next]) * msPerSample > QUEUED_WORK_MS) continue;
        const job = render.queue.shift()!;
        if (slot.sceneOf !== render.id) {
          const same = slot.scene === render.packed;
          slot.port.post({ type: 'scene', renderId: render.id, packed: same ? null : render.packed, engine: this.engine, frame: render.frame });
          slot.sceneOf = render.id;
          slot.scene = render.packed;
        }
        if (slot.inFlight.length === 0) slot.headSince = performance.now();
        slot.inFlight.push({ renderId: render.id, job, samples: render.weights[job] });
        render.attempts[job]++;
        slot.port.post({ type: 'tile', renderId: render.id, jobId: job, tile: render.tiles[job] });
      }
    }
  }

  private onMessage(slot: Slot, message: FromWorker): void {
    const answered = slot.inFlight.findIndex((entry) => entry.renderId === message.renderId && entry.job === message.jobId);
    const render = this.active;
    if (answered === 0) {
      // The worker's oldest tile: the time since it became the head is what the tile took.
      const now = performance.now();
      if (render && message.renderId === render.id && message.type !== 'tile-failed') {
        render.tracedMs += now - slot.headSince;
        render.tracedSamples += slot.inFlight[0].samples;
      }
      slot.headSince = now;
    }
    if (answered >= 0) slot.inFlight.splice(answered, 1);
    if (!render || message.renderId !== render.id) {
      this.dispatch();
      return;
    }
    if (message.type === 'tile-failed') {
      this.retry(render, message.jobId, message.message);
    } else {
      const { rays, msTrace } = message.report;
      render.rays.camera += rays.camera;
      render.rays.shadow += rays.shadow;
      render.rays.reflected += rays.reflected;
      render.rays.transmitted += rays.transmitted;
      render.msTrace += msTrace;
      render.reportedSamples += render.weights[message.jobId];
      render.remaining--;
      const tile = render.tiles[message.jobId];
      if (tile.pass === 0) render.firstPassRemaining--;
      if (message.type === 'tile-done') render.callbacks.onTile(tile, message.samples, message.report, message.ids);
      else if (render.callbacks.onPathTile) render.callbacks.onPathTile(tile as PathTile, message.sums, message.report, message.ids);
      else {
        this.active = null;
        render.reject(new Error('a path traced tile came back to a render that cannot take its sums'));
        return;
      }
      if (render.remaining === 0 && this.active === render) {
        this.active = null;
        render.resolve({ tiles: render.tiles.length, rays: render.rays, msTrace: render.msTrace });
        return;
      }
    }
    this.dispatch();
  }

  private retry(render: ActiveRender, job: number, reason: string, report = true): void {
    if (report) render.callbacks.onWorkerError?.(reason);
    if (render.attempts[job] >= MAX_TILE_ATTEMPTS) {
      this.active = null;
      render.reject(new Error(`tile ${job} failed ${MAX_TILE_ATTEMPTS} times: ${reason}`));
      return;
    }
    render.queue.unshift(job);
  }

  private onFailure(slot: Slot, reason: string): void {
    this.replace(slot, `a worker died: ${reason}`, false);
  }

  /**
   * Ends a worker, opens another in its place and hands its tiles out again. A death is reported
   * per tile; a hang once (`reportOnce`), as the user needs one notice, not one per tile.
   */
  private replace(slot: Slot, reason: string, reportOnce: boolean): void {
    const index = this.slots.indexOf(slot);
    if (index < 0) return; // already replaced or closed
    slot.port.terminate();
    this.slots[index] = this.openSlot();
    const render = this.active;
    if (render) {
      if (reportOnce) render.callbacks.onWorkerError?.(reason);
      for (const entry of slot.inFlight) {
        if (entry.renderId === render.id) this.retry(render, entry.job, reason, !reportOnce);
        if (this.active !== render) break; // the render gave up on a tile
      }
    }
    this.dispatch();
  }

  /** Checks the workers' oldest tiles against their deadlines while a render runs. */
  private watchForHungWorkers(): void {
    if (this.watchdog !== null) return;
    this.watchdog = setInterval(() => {
      if (!this.active) {
        clearInterval(this.watchdog!);
        this.watchdog = null;
        return;
      }
      this.replaceHungWorkers(this.active);
    }, this.deadlines.checkEveryMs);
  }

  private replaceHungWorkers(render: ActiveRender): void {
    const now = performance.now();
    const msPerSample = render.tracedSamples > 0 ? render.tracedMs / render.tracedSamples : null;
    for (const slot of [...this.slots]) {
      const head = slot.inFlight[0];
      if (!head || head.renderId !== render.id) continue;
      const allowed =
        msPerSample === null ? this.deadlines.initialMs : Math.max(this.deadlines.minimumMs, this.deadlines.factor * head.samples * msPerSample);
      const spent = now - slot.headSince;
      if (spent <= allowed) continue;
      this.replace(
        slot,
        `${HUNG_WORKER}: it spent ${Math.round(spent)} ms on a tile of ${head.samples} samples (allowed ${Math.round(allowed)} ms), so it was ended and replaced, and the tile is traced again`,
        true,
      );
      if (this.active !== render) return;
    }
  }
}
