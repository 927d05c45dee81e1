/**
 * The render's progress as the page shows it, and as tests read it: `#render-status` carries
 * `data-state` (idle, rendering, done, stopped, error), `data-pass` (the square size being
 * traced), `data-ms-first-pass` (from the click to the 32-pass painted on the canvas) and
 * `data-ms-total` (from the click to the last pixel painted), and where the time went:
 * `data-ms-compile` (click to compiled), `data-ms-pack` (packing and sending the scene),
 * `data-ms-trace` (per worker, in its tracer) and `data-ms-paint` (this thread, painting); once done
 * also `data-engine` (which engines the workers traced with, space-separated: `simd`, `scalar`
 * where WebAssembly lacks SIMD, `js` where WebAssembly may not be compiled) and
 * `data-scene-memory` (`shared` or `copied`). `data-trigger` says what asked for the render
 * (`edit`, `button`, `key` or `open`) and `data-revision` which revision of the text it renders,
 * once that is known. `data-picked-line` is the first line of the block of the item last picked
 * on the canvas, or `none` when the pick found the background. A path traced render also carries
 * `data-spp` (the samples every pixel on the canvas has) and, from 2 samples per pixel on,
 * `data-noise` (the noise estimate of `PathAccumulator.noise`, a fraction: 0.05 is 5%). Inside it: a bar of the share of
 * samples done, a line with elapsed time, time left, rays per second and the pass, and a line
 * saying which item is under the pointer or was picked last.
 */

import type { TraceEngine } from '../tracer/index.ts';
import { TimeLeft, passName } from './time-left.ts';

/**
 * What the status line says when the workers could not run the fastest engine: users should
 * know why a render is slower than it might be.
 */
function fallbackNotice(engines: readonly TraceEngine[]): string {
  if (engines.includes('js')) return ' (JavaScript kernel: this page may not compile WebAssembly, which is several times faster)';
  if (engines.includes('scalar')) return ' (scalar WebAssembly: this browser has no WebAssembly SIMD)';
  return '';
}

export type RenderState = 'idle' | 'rendering' | 'done' | 'stopped' | 'error';

/** What asked for a render: a live edit, the Ray Trace button, Ctrl/Cmd-Enter, or opening a scene. */
export type RenderTrigger = 'edit' | 'button' | 'key' | 'open';

export interface Progress {
  readonly samplesDone: number;
  readonly samplesTotal: number;
  readonly rays: number;
  /** The square size of the pass being traced, or `'refine'`: the adaptive refine pass. */
  readonly passSize: number | 'refine';
  /** A path traced render's samples every pixel has of the samples per pixel it will have, and its noise estimate (null: none yet). */
  readonly path?: { readonly samplesPerPixel: { readonly everyPixel: number; readonly total: number }; readonly noise: number | null };
}

/** A path traced render's progress as the status says it: `N / spp samples per pixel · noise x%`. */
function samplesText(path: NonNullable<Progress['path']>): string {
  const { everyPixel, total } = path.samplesPerPixel;
  return `${everyPixel} / ${total} samples per pixel${path.noise === null ? '' : ` · noise ${(path.noise * 100).toFixed(path.noise < 0.1 ? 2 : 1)}%`}`;
}

const seconds = (ms: number) => (ms < 10_000 ? `${(ms / 1000).toFixed(1)} s` : `${Math.round(ms / 1000)} s`);

function raysPerSecond(rays: number, ms: number): string {
  if (ms <= 0 || rays === 0) return '– rays/s';
  const rate = (rays * 1000) / ms;
  return rate >= 1e6 ? `${(rate / 1e6).toFixed(2)} M rays/s` : `${(rate / 1e3).toFixed(0)} k rays/s`;
}

export class RenderStatus {
  private readonly fill: HTMLElement;
  private readonly headline: HTMLElement;
  private readonly details: HTMLElement;
  private readonly pickLine: HTMLElement;
  /** What the last pick found, shown again when the pointer leaves the canvas. */
  private pickedText = '';
  private startedAt = 0;
  private packStarted = 0;
  private lastTileAt = 0;
  private timeLeft = new TimeLeft();

  constructor(readonly root: HTMLElement) {
    root.replaceChildren();
    const bar = root.appendChild(document.createElement('div'));
    bar.className = 'progress';
    bar.setAttribute('role', 'progressbar');
    bar.setAttribute('aria-label', 'Samples traced');
    bar.setAttribute('aria-valuemin', '0');
    bar.setAttribute('aria-valuemax', '100');
    this.fill = bar.appendChild(document.createElement('div'));
    this.fill.className = 'progress-fill';
    const line = root.appendChild(document.createElement('div'));
    line.className = 'status-line';
    this.headline = line.appendChild(document.createElement('span'));
    this.headline.className = 'status-headline';
    this.details = line.appendChild(document.createElement('span'));
    this.details.className = 'status-details';
    this.pickLine = root.appendChild(document.createElement('div'));
    this.pickLine.className = 'pick-line';
    this.set('idle', 'Ready', 'Ctrl/Cmd-Enter or Ray Trace renders the scene.');
  }

  get state(): RenderState {
    return this.root.dataset.state as RenderState;
  }

  /** A render was asked for by `trigger` at `startedAt` (a `performance.now()` time). */
  begin(startedAt: number, trigger: RenderTrigger): void {
    this.startedAt = startedAt;
    this.lastTileAt = 0;
    this.timeLeft = new TimeLeft();
    for (const hook of ['msFirstPass', 'msFirstTile', 'msLastTile', 'msTotal', 'msCompile', 'msPack', 'msTrace', 'msPaint', 'msPaintWorkers', 'msEstimate', 'engine', 'sceneMemory', 'frameMemory', 'revision', 'refused', 'spp', 'noise']) delete this.root.dataset[hook];
    this.root.dataset.trigger = trigger;
    this.root.dataset.pass = '32';
    this.setShare(0);
    this.set('rendering', 'Preparing…', 'reading the scene and its textures');
  }

  /** Revision `revision` of the text was compiled and then packed from `packStarted`: the time before was preparing it. */
  prepared(packStarted: number, revision: number): void {
    this.root.dataset.revision = String(revision);
    this.root.dataset.msCompile = String(Math.round(packStarted - this.startedAt));
    this.packStarted = packStarted;
  }

  /** The render is estimated to take `ms` (`data-ms-estimate`). */
  estimated(ms: number): void {
    this.root.dataset.msEstimate = String(Math.round(ms));
  }

  /**
   * The text compiles again after a render was refused for its errors: the status stops saying
   * "not rendered" (the image is the last one rendered until the next render).
   */
  sceneFixed(): void {
    if (this.state === 'error' && this.root.dataset.refused === 'errors') {
      this.set('idle', 'Ready', 'The scene has no errors now: Ray Trace or Ctrl/Cmd-Enter renders it.');
    }
  }

  /** The render was refused because the scene has errors. */
  refused(headline: string, details: string): void {
    this.set('error', headline, details);
    this.root.dataset.refused = 'errors';
  }

  /** The square size now being traced, or `'refine'` (`data-pass="refine"`). */
  pass(size: number | 'refine'): void {
    this.root.dataset.pass = String(size);
  }

  /** The first tile is out to the workers: packing and sending the scene are over. */
  dispatched(now: number): void {
    if (this.root.dataset.msCompile !== undefined && this.root.dataset.msPack === undefined) {
      this.root.dataset.msPack = String(Math.round(now - this.packStarted));
    }
  }

  /**
   * A tile came back from a worker at `now`: the first sets `data-ms-first-tile`, each sets
   * `data-ms-last-tile` (from the request, as every hook), the ends of the render's critical path.
   */
  tileArrived(now: number): void {
    const ms = String(Math.round(now - this.startedAt));
    this.root.dataset.msFirstTile ??= ms;
    this.lastTileAt = now;
  }

  /** The 32-pass is on the canvas. */
  firstPassPainted(now: number): void {
    this.root.dataset.msFirstPass = String(Math.round(now - this.startedAt));
  }

  progress(progress: Progress, now: number): void {
    const elapsed = now - this.startedAt;
    const share = progress.samplesTotal ? progress.samplesDone / progress.samplesTotal : 0;
    const left = this.timeLeft.estimate(progress.samplesDone, progress.samplesTotal, now);
    this.setShare(share);
    this.showPath(progress);
    this.set(
      'rendering',
      progress.path && progress.path.samplesPerPixel.everyPixel > 0
        ? samplesText(progress.path)
        : `${passName(progress.passSize)} · ${(share * 100).toFixed(share < 0.1 ? 1 : 0)}%`,
      `${seconds(elapsed)} elapsed${left === null ? '' : ` · ${seconds(left)} left`} · ${raysPerSecond(progress.rays, elapsed)}`,
    );
  }

  /**
   * The last pixel is on the canvas; `how` says which tracers did it, whether the workers shared
   * the scene, and where the time went.
   */
  done(
    progress: Progress,
    now: number,
    workers: number,
    how: {
      engines: readonly TraceEngine[];
      sharedScene: boolean;
      sharedFrame: boolean;
      msTracePerWorker: number;
      msPaint: number;
      msPaintPerWorker: number;
      warnings: number;
    },
  ): void {
    const elapsed = now - this.startedAt;
    if (this.lastTileAt > 0) this.root.dataset.msLastTile = String(Math.round(this.lastTileAt - this.startedAt));
    this.root.dataset.msTrace = String(Math.round(how.msTracePerWorker));
    this.root.dataset.msPaint = String(Math.round(how.msPaint));
    this.root.dataset.msPaintWorkers = String(Math.round(how.msPaintPerWorker));
    this.root.dataset.msTotal = String(Math.round(elapsed));
    this.root.dataset.engine = how.engines.join(' ');
    this.root.dataset.sceneMemory = how.sharedScene ? 'shared' : 'copied';
    this.root.dataset.frameMemory = how.sharedFrame ? 'shared' : 'messages';
    this.root.dataset.pass = '1';
    this.setShare(1);
    this.showPath(progress);
    this.set(
      'done',
      `Done in ${seconds(elapsed)}${how.warnings > 0 ? ` · ${how.warnings} warning${how.warnings === 1 ? '' : 's'}` : ''}`,
      `${progress.path ? `${samplesText(progress.path)} · ` : ''}${progress.samplesTotal.toLocaleString('en')} samples · ${progress.rays.toLocaleString('en')} rays · ` +
        `${raysPerSecond(progress.rays, elapsed)} on ${workers} worker${workers === 1 ? '' : 's'}` +
        fallbackNotice(how.engines),
    );
  }

  stopped(progress: Progress | null): void {
    const share = progress && progress.samplesTotal ? progress.samplesDone / progress.samplesTotal : 0;
    if (progress) this.showPath(progress);
    const path = progress?.path && progress.path.samplesPerPixel.everyPixel > 0 ? progress.path : null;
    this.set(
      'stopped',
      'Stopped',
      path ? `at ${samplesText(path)}; the image stays` : progress ? `while tracing ${passName(progress.passSize)}, ${(share * 100).toFixed(0)}% of samples traced` : 'before tracing began',
    );
  }

  /** `data-spp` and `data-noise` of a path traced render's progress. */
  private showPath(progress: Progress): void {
    if (!progress.path) return;
    this.root.dataset.spp = String(progress.path.samplesPerPixel.everyPixel);
    if (progress.path.noise === null) delete this.root.dataset.noise;
    else this.root.dataset.noise = progress.path.noise.toPrecision(4);
  }

  error(headline: string, details: string): void {
    this.set('error', headline, details);
  }

  /**
   * A click on the canvas picked the item whose block starts on `line` (null: the background),
   * described by `text`; `undefined` forgets the last pick (another scene is shown).
   */
  picked(line: number | null | undefined, text: string): void {
    if (line === undefined) delete this.root.dataset.pickedLine;
    else this.root.dataset.pickedLine = line === null ? 'none' : String(line);
    this.pickedText = text;
    this.pickLine.textContent = text;
  }

  /** The pointer is over what `text` describes; null when it left the canvas. */
  hovered(text: string | null): void {
    this.pickLine.textContent = text ?? this.pickedText;
  }

  private setShare(share: number): void {
    this.fill.style.width = `${(share * 100).toFixed(2)}%`;
    this.fill.parentElement?.setAttribute('aria-valuenow', (share * 100).toFixed(0));
  }

  private set(state: RenderState, headline: string, details: string): void {
    this.root.dataset.state = state;
    this.headline.textContent = headline;
    this.details.textContent = details;
    this.details.title = details;
  }
}
