/**
 * One render at a time, from a request to the last pixel: ask the language client for the packed
 * scene of the newest text (the language worker compiles and packs it), hand it to the worker
 * pool, paint tiles as they arrive, refresh the canvas and the status about 15 times a second.
 * A new request during a render restarts it (the pool drops stale tiles by render id, and each
 * render paints through its own ProgressiveCanvas); Stop freezes the canvas on what has been
 * painted. A scene with errors is not rendered and the last image stays.
 */

import type { Diagnostic } from '../scene-lang/index.ts';
import { PixelItemIds, imageSize, isSharedScene, supersampling, type PackedScene, type RenderCostFacts, type TraceEngine } from '../tracer/index.ts';
import type { BrowserPool } from '../workers/browser-pool.ts';
import { RenderCancelled, type RenderHandle } from '../workers/tile-pool.ts';
import type { RenderableScene } from './language-client.ts';
import type { PickableScene } from './canvas-picker.ts';
import { FinishedImage, type FinishedRender } from './finished-image.ts';
import { ProgressiveCanvas, claimCanvasFrame } from './progressive-canvas.ts';
import { afterNextFrame } from './after-frame.ts';
import { sharedItemIds } from '../tracer/image/shared-frame.ts';
import { ANNOUNCED_RENDER_MS, RenderEstimator } from './render-estimate.ts';
import { pageStorage } from './scene-library.ts';
import type { Progress, RenderStatus, RenderTrigger } from './render-status.ts';

/**
 * Ms between canvas and status updates while a render runs: about 15 a second, smooth enough to
 * watch (the 32-pass is shown at once anyway). A timer, not an animation frame loop: a page that
 * asks for every frame runs its frame's lifecycle (style, layout, paint, commit, and the
 * compositor's and display's work) 60 times a second, on the cores its workers trace on.
 */
const UPDATE_INTERVAL_MS = 67;
/**
 * Canvas updates per status update (its text and progress bar): about 5 a second, from the first
 * update on (and a path render's each new round of samples at the next update). A changed status
 * costs the page's frame its style, layout and paint (the canvas alone costs none of them), and
 * each frame the compositor's raster: in a Chromium trace of a 1280×1024 render, frames with
 * the status took 5.3 ms of main thread CPU, frames with only the canvas 2.0 ms.
 */
const UPDATES_PER_STATUS = 3;

/** Where a render gets its scene: the packed scene of the newest text (`LanguageClient`). */
export interface SceneSource {
  render(): Promise<RenderableScene>;
}

export interface RenderEvents {
  /** The diagnostics of the revision a render was asked for (before it starts, or instead of it). */
  onDiagnostics(revision: number, diagnostics: readonly Diagnostic[]): void;
  /** A worker threw or died; the pool replaced it and the render goes on. */
  onWorkerError(message: string): void;
  /** A render started or ended (to enable buttons). */
  onRunningChange(running: boolean): void;
  /** A render about to start is estimated to take `ms`, at least `ANNOUNCED_RENDER_MS`. */
  onLongRender(ms: number): void;
  /** The scene being rendered, as the key its estimate is kept under (the document's key). */
  sceneKey(): string;
  /** The canvas is about to show the render of `scene` (for picking items on it). */
  onSceneShown(scene: PickableScene): void;
  /** The render of the scene last shown is done: the item each of its pixels shows. */
  onItemIds(pixels: PixelItemIds): void;
  /** The canvas shows `render` again: the last finished image, put back after a render that could not finish. */
  onImageRestored(render: FinishedRender): void;
}

interface ActiveRender {
  readonly handle: RenderHandle;
  readonly painter: ProgressiveCanvas;
  rays: number;
  /** The timer of its next canvas and status update. */
  update: ReturnType<typeof setTimeout> | undefined;
  /** The tracers that traced its tiles (the kernel, unless WebAssembly could not run). */
  readonly engines: Set<TraceEngine>;
  /** Whether the workers read the one packed scene in shared memory. */
  readonly sharedScene: boolean;
  /** Whether its workers paint into a frame shared with this thread (else this thread paints their tiles). */
  readonly sharedFrame: boolean;
  /** Milliseconds in the workers' tracers (all together), on this thread painting, and in the workers painting (all together). */
  msTrace: number;
  msPaint: number;
  msPaintWorkers: number;
  /** Warnings of its scene, for the status at its end. */
  readonly warnings: number;
  /** When its tiles went out, and the scene key its time is kept under for the next estimate. */
  readonly dispatchedAt: number;
  readonly sceneKey: string;
  /** A path traced render's noise estimate, and the samples per pixel it was worked out at (-1: not yet). */
  noise: number | null;
  noiseAt: number;
}

/** Runs `paint` and adds its time to the render's painting time. */
function timePainting(active: ActiveRender, paint: () => void): void {
  const started = performance.now();
  paint();
  active.msPaint += performance.now() - started;
}

export class RenderController {
  /** Bumped by every start and stop; a compile that finishes for an older one is dropped. */
  private generation = 0;
  private active: ActiveRender | null = null;
  private compiling = false;
  /** A render asked for by `startAfterFrame`, not started yet. */
  private startsAfterFrame = false;
  /** While `hold` lends the pool out; `waiting` is the newest render asked for meanwhile. */
  private held = false;
  private waiting: { trigger: RenderTrigger; startedAt: number } | null = null;
  private readonly context: CanvasRenderingContext2D;
  private readonly estimator = new RenderEstimator(pageStorage());
  /** Item ids of an earlier render, reused by the next render of the same size (unless the finished image holds them). */
  private itemIds: PixelItemIds | null = null;
  private spareItemIds: PixelItemIds | null = null;
  /** The last finished image, put back when a render cannot finish (never a tear of interrupted ones). */
  private readonly finished = new FinishedImage();
  private readonly canvas: HTMLCanvasElement;
  /** The scene of the render running (or last run). */
  private shown: PickableScene | null = null;

  constructor(
    private readonly source: SceneSource,
    private readonly pool: BrowserPool,
    canvas: HTMLCanvasElement,
    private readonly status: RenderStatus,
    private readonly events: RenderEvents,
    /**
     * Whether the workers paint into a frame shared with this thread (`SharedFrame`): where the
     * page is cross-origin isolated, unless the page's `?frame=messages` test hook says not.
     */
    private readonly sharedFrames = false,
  ) {
    const context = canvas.getContext('2d', { alpha: false });
    if (!context) throw new Error('the browser gave no 2D context for the canvas');
    this.context = context;
    this.canvas = canvas;
  }

  /** Puts the last finished image back if renders that did not finish painted over it. */
  private restoreFinished(): void {
    const restored = this.finished.restore(this.canvas, this.context);
    if (restored) this.events.onImageRestored(restored);
  }

  get running(): boolean {
    return this.active !== null || this.compiling || this.startsAfterFrame;
  }

  /**
   * The pool is lent to another render (an export, which a render of this controller would
   * cancel): stops the render under way, and until `release` renders asked for wait, the newest
   * kept. Whether one was running.
   */
  hold(): boolean {
    const running = this.running;
    this.stop();
    this.held = true;
    return running;
  }

  /** The pool is back: runs the newest render asked for while held, if any; whether it did. */
  release(): boolean {
    this.held = false;
    const waiting = this.waiting;
    this.waiting = null;
    if (waiting) void this.start(waiting.trigger, waiting.startedAt);
    return waiting !== null;
  }

  /**
   * Renders the newest text; `trigger` says what asked (for the status hooks) and `startedAt` is
   * the `performance.now()` of the click, key or edit that did.
   */
  async start(trigger: RenderTrigger, startedAt = performance.now()): Promise<void> {
    if (this.held) {
      this.waiting = { trigger, startedAt };
      return;
    }
    this.startsAfterFrame = false;
    const generation = ++this.generation;
    // Tiles of the old text that arrived but are not on the canvas yet stay off it: once newer
    // text is asked for, only its render paints (and a keystroke's task does no painting).
    this.cancelActive('drop-unpainted');
    this.status.begin(startedAt, trigger);
    this.compiling = true;
    this.events.onRunningChange(true);
    let compiled: RenderableScene;
    try {
      compiled = await this.source.render();
    } catch (error) {
      // A newer request replaced this one, and has its own generation.
      if (generation !== this.generation) return;
      this.compiling = false;
      this.restoreFinished();
      this.status.error('Could not prepare the scene', String((error as Error)?.message ?? error));
      this.events.onRunningChange(false);
      return;
    }
    if (generation !== this.generation) return;
    this.compiling = false;
    this.events.onDiagnostics(compiled.revision, compiled.diagnostics);
    const { packed } = compiled;
    // The worker packed the scene just before it arrived.
    this.status.prepared(performance.now() - compiled.msPack, compiled.revision);
    if (!packed) {
      this.restoreFinished();
      const errors = compiled.diagnostics.filter((d) => d.severity === 'error');
      const first = errors[0];
      this.status.refused(
        `${errors.length} error${errors.length === 1 ? '' : 's'} in the scene: not rendered`,
        `${first ? `line ${first.line}: ${first.message}. ` : ''}The last image stays until the scene is fixed.`,
      );
      this.events.onRunningChange(false);
      return;
    }
    this.shown = { revision: compiled.revision, packed, pickMap: compiled.pickMap! };
    this.events.onSceneShown(this.shown);
    this.run(packed, compiled.cost!, compiled.diagnostics.filter((d) => d.severity === 'warning').length);
  }

  /**
   * `start`, from a task after the next frame (`afterNextFrame`): a Live edit's render, whose start
   * (the status, the language worker's build, the tiles) would hold up the frame that shows the
   * edit. The render under way is cancelled now, so its tiles neither reach the canvas nor keep
   * the workers busy meanwhile; a `start`, `stop` or `hold` before the frame replaces this one.
   */
  startAfterFrame(trigger: RenderTrigger, startedAt = performance.now()): void {
    if (this.held) {
      this.waiting = { trigger, startedAt };
      return;
    }
    const generation = ++this.generation;
    this.cancelActive('drop-unpainted');
    this.startsAfterFrame = true;
    afterNextFrame(() => {
      if (generation === this.generation) void this.start(trigger, startedAt);
    });
  }

  /** Stops the render, leaving on the canvas what has been painted. */
  stop(): void {
    if (!this.running) return;
    this.generation++;
    this.compiling = false;
    this.startsAfterFrame = false;
    const active = this.active;
    const progress = active ? this.progressOf(active) : null;
    this.cancelActive('paint-received');
    // Stop keeps what is painted: the user's choice, not to be replaced by an older image.
    this.finished.accept();
    this.status.stopped(progress);
    this.events.onRunningChange(false);
  }

  private run(packed: PackedScene, cost: RenderCostFacts, warnings: number): void {
    const sceneKey = this.events.sceneKey();
    const estimate = this.estimator.estimateMs(sceneKey, cost);
    this.status.estimated(estimate);
    if (estimate >= ANNOUNCED_RENDER_MS) this.events.onLongRender(estimate);
    // The frame the workers paint (and the item ids) are cleared and claimed before any tile goes out.
    const itemIds = this.itemIdsFor(packed);
    const sharedFrame = this.sharedFrames ? claimCanvasFrame(this.context, packed, itemIds.ids) : null;
    // With a shared frame, the workers paint the ids too, and send none.
    const paintIds = sharedFrame === null;
    // The tiles go out first, so the workers trace while this thread sets up the painting; no
    // tile can come back before this task ends.
    const handle = this.pool.render(packed, {
      onTile: (tile, samples, { rays, engine, msTrace, msPaint }, ids) => {
        if (this.active !== active) return;
        this.status.tileArrived(performance.now());
        if (paintIds) itemIds.paintTile(tile, ids);
        active.rays += rays.camera + rays.shadow + rays.reflected + rays.transmitted;
        active.engines.add(engine);
        active.msTrace += msTrace;
        active.msPaintWorkers += msPaint ?? 0;
        timePainting(active, () => painter.accept(tile, samples));
      },
      onPathTile: (tile, sums, { rays, engine, msTrace, msPaint }, ids) => {
        if (this.active !== active) return;
        this.status.tileArrived(performance.now());
        // Picking reads the first sample: later ranges bring no ids.
        if (paintIds && tile.firstSample === 0) itemIds.paintTile(tile, ids);
        active.rays += rays.camera + rays.shadow + rays.reflected + rays.transmitted;
        active.engines.add(engine);
        active.msTrace += msTrace;
        active.msPaintWorkers += msPaint ?? 0;
        timePainting(active, () => painter.accept(tile, sums));
      },
      onWorkerError: (message) => this.events.onWorkerError(message),
    }, sharedFrame ?? undefined);
    this.status.dispatched(performance.now());
    this.finished.renderStarts(sceneKey);
    const pickable = this.shown!;
    const painter = new ProgressiveCanvas(this.context, packed, (pass) => {
      const now = performance.now();
      if (pass === 0) this.status.firstPassPainted(now);
      this.status.pass(painter.passSize);
    }, sharedFrame);
    const active: ActiveRender = {
      handle,
      painter,
      rays: 0,
      update: undefined,
      engines: new Set(),
      sharedScene: isSharedScene(packed),
      sharedFrame: sharedFrame !== null,
      msTrace: 0,
      msPaint: 0,
      msPaintWorkers: 0,
      warnings,
      dispatchedAt: performance.now(),
      sceneKey,
      noise: null,
      noiseAt: -1,
    };
    this.active = active;
    let updates = 0;
    // The path round (samples every pixel has) the status last showed: a path render's status
    // shows each new round at the next update, since the count is what a user watches there.
    let shownRound = -1;
    const update = () => {
      if (this.active !== active) return;
      timePainting(active, () => painter.flush());
      const round = painter.samplesPerPixel?.everyPixel ?? -1;
      if (updates++ % UPDATES_PER_STATUS === 0 || round !== shownRound) {
        shownRound = round;
        this.status.progress(this.progressOf(active), performance.now());
      }
      active.update = setTimeout(update, UPDATE_INTERVAL_MS);
    };
    active.update = setTimeout(update, UPDATE_INTERVAL_MS);
    handle.done.then(
      () => {
        if (this.active !== active) return;
        timePainting(active, () => painter.finish());
        this.finishActive();
        const now = performance.now();
        this.estimator.record(active.sceneKey, cost.samples, active.rays, now - active.dispatchedAt);
        this.status.done(this.progressOf(active), now, this.pool.size, {
          engines: [...active.engines],
          sharedScene: active.sharedScene,
          sharedFrame: active.sharedFrame,
          msTracePerWorker: active.msTrace / this.pool.size,
          msPaint: active.msPaint,
          msPaintPerWorker: active.msPaintWorkers / this.pool.size,
          warnings: active.warnings,
        });
        this.events.onRunningChange(false);
        this.finished.keep(this.canvas, sceneKey, { scene: pickable, itemIds });
        this.events.onItemIds(itemIds);
      },
      (error: Error) => {
        if (error instanceof RenderCancelled || this.active !== active) return;
        painter.flush();
        this.finishActive();
        this.restoreFinished();
        this.status.error('The render failed', error.message);
        this.events.onRunningChange(false);
      },
    );
  }

  /** Item ids for a render of `packed`, all unknown: the last render's buffer when the sizes match. */
  private itemIdsFor(packed: PackedScene): PixelItemIds {
    const { width, height } = imageSize(packed);
    const u = supersampling(packed);
    let buffer = this.itemIds;
    // The finished image's ids stay as they are: the render uses the other buffer.
    if (buffer !== null && buffer === this.finished.itemIds) [buffer, this.spareItemIds] = [this.spareItemIds, buffer];
    if (buffer && buffer.width === width && buffer.height === height && buffer.supersample === u) buffer.clear();
    else buffer = this.sharedFrames ? sharedItemIds(width, height, u) : new PixelItemIds(width, height, u);
    this.itemIds = buffer;
    return buffer;
  }

  private progressOf(active: ActiveRender): Progress {
    const painter = active.painter;
    const samplesPerPixel = painter.samplesPerPixel;
    if (samplesPerPixel && samplesPerPixel.everyPixel !== active.noiseAt) {
      // The noise is worked out over the whole frame, so once per round the frame completes.
      active.noiseAt = samplesPerPixel.everyPixel;
      active.noise = painter.noise();
    }
    const path = samplesPerPixel ? { samplesPerPixel, noise: active.noise } : undefined;
    return { samplesDone: painter.samplesPainted, samplesTotal: painter.sampleTotal, rays: active.rays, passSize: painter.passSize, path };
  }

  /**
   * Cancels the running render; the canvas keeps everything painted so far and, when stopped
   * (`paint-received`), also the tiles that arrived since the last canvas update.
   */
  private cancelActive(received: 'paint-received' | 'drop-unpainted'): void {
    const active = this.active;
    if (!active) return;
    active.handle.cancel();
    if (received === 'paint-received') active.painter.flush();
    this.finishActive();
  }

  /** Forgets the active render; its painter paints nothing more (its buffers go to the next one). */
  private finishActive(): void {
    if (this.active) {
      clearTimeout(this.active.update);
      this.active.painter.dispose();
    }
    this.active = null;
  }
}
