/**
 * The progress line of a render on a terminal: one line on stderr, redrawn in place (carriage
 * return, erase to the end of the line), at most `MAX_REDRAWS_PER_SECOND` times a second, and
 * erased before anything else is printed, so summaries and diagnostics never land inside it.
 */

import type { RenderProgress } from '../node/render-file.ts';

/** How often the line may be redrawn at most. */
export const MAX_REDRAWS_PER_SECOND = 10;
const REDRAW_INTERVAL_MS = 1000 / MAX_REDRAWS_PER_SECOND;
/** Carriage return and "erase to the end of the line" (ECMA-48 EL). */
const ERASE_LINE = '\r\x1b[K';

/** `seconds` as a person reads a wait: "0.4 s", "12 s", "3 min 05 s". */
export function formatDuration(seconds: number): string {
  if (seconds < 10) return `${seconds.toFixed(1)} s`;
  if (seconds < 60) return `${Math.round(seconds)} s`;
  const whole = Math.round(seconds);
  return `${Math.floor(whole / 60)} min ${String(whole % 60).padStart(2, '0')} s`;
}

/** A rate with a decimal prefix: "850", "12.3 k", "4.56 M". */
export function formatRate(perSecond: number): string {
  if (perSecond >= 1e9) return `${(perSecond / 1e9).toFixed(2)} G`;
  if (perSecond >= 1e6) return `${(perSecond / 1e6).toFixed(2)} M`;
  if (perSecond >= 1e3) return `${(perSecond / 1e3).toFixed(1)} k`;
  return perSecond.toFixed(0);
}

/** The text of the line: the scene, the pass (a path traced render: the samples every pixel has), the share done, rays per second and the time left. */
export function progressText(label: string, progress: RenderProgress, elapsedMs: number): string {
  const seconds = elapsedMs / 1000;
  const rate = seconds > 0 ? `${formatRate(progress.rays / seconds)} rays/s` : '… rays/s';
  const left = progress.done > 0 && progress.done < 1 ? `${formatDuration((seconds * (1 - progress.done)) / progress.done)} left` : progress.done >= 1 ? 'done' : '… left';
  const stage = progress.samples ? `${progress.samples.everyPixel}/${progress.samples.total} spp` : `pass ${progress.pass + 1}/${progress.passes}`;
  return `${label}  ${stage}  ${(progress.done * 100).toFixed(0).padStart(3)}%  ${rate}  ${left}`;
}

/** Where the line goes, how wide it may be, and the clock (a test's, or `performance.now`). */
export interface ProgressLineOptions {
  readonly write: (text: string) => void;
  /** The terminal's width, now (it changes when the window does); the line is cut to fit, since a wrapped line cannot be redrawn in place. */
  readonly columns?: () => number | undefined;
  readonly now?: () => number;
}

/** One redrawn line; `begin` for each render, `update` for each tile, `clear` before other output. */
export class ProgressLine {
  private label = '';
  private started = 0;
  private lastDrawn = -Infinity;
  private shown = false;
  private readonly now: () => number;

  constructor(private readonly options: ProgressLineOptions) {
    this.now = options.now ?? (() => performance.now());
  }

  /** A render starts: what the line names it by (for a batch, `[3/24] name.rt`). */
  begin(label: string): void {
    this.label = label;
    this.started = this.now();
    this.lastDrawn = -Infinity;
  }

  update(progress: RenderProgress): void {
    const now = this.now();
    if (now - this.lastDrawn < REDRAW_INTERVAL_MS) return;
    this.lastDrawn = now;
    let text = progressText(this.label, progress, now - this.started);
    const columns = this.options.columns?.() ?? 0;
    if (columns > 1 && text.length > columns - 1) text = text.slice(0, columns - 1);
    this.options.write(`${ERASE_LINE}${text}`);
    this.shown = true;
  }

  /** Erases the line if it is on the screen. */
  clear(): void {
    if (!this.shown) return;
    this.options.write(ERASE_LINE);
    this.shown = false;
  }
}
