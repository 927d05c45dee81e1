/**
 * A tile pool of browser module workers running the same tracer as the CLI's worker threads.
 * The workers are created once and kept across renders; the TilePool does the scheduling, the
 * per-render scene hand-off, the retries and the replacement of a worker that fails.
 */

import type { PathTile, Tile } from '../tracer/index.ts';
import type { TraceEngine } from '../tracer/kernel/engine.ts';
import type { SharedFrame } from '../tracer/image/shared-frame.ts';
import type { PackedScene } from '../tracer/pack/packed-scene.ts';
import type { FromWorker, TileReport } from './protocol.ts';
import { TilePool, planScene, type RenderHandle, type TracePort } from './tile-pool.ts';
import { createTraceWorker } from './trace-worker-core.ts';

/** Callbacks of one browser render: as the TilePool's, plus the rays each accepted tile cost. */
export interface BrowserRenderCallbacks {
  /** A tile of the current render, as soon as it arrives, with its worker's report and its samples' item ids. */
  onTile(tile: Tile, samples: Uint8Array, report: TileReport, ids: Int32Array): void;
  /** A path tile of the current render: its sums, its worker's report, and its first sample's item ids (empty for later ranges). */
  onPathTile(tile: PathTile, sums: Float64Array, report: TileReport, ids: Int32Array): void;
  /** A worker threw or died; it has been replaced and its tile handed out again. For showing only. */
  onWorkerError?(message: string): void;
}

export interface BrowserPoolOptions {
  /** How many workers; by default one per logical core. */
  readonly workers?: number;
  /** Hears of every worker that throws or dies (between renders too), as it is replaced. */
  readonly onWorkerFailure?: (reason: string) => void;
  /** The engine the workers trace with (the page's `?engine=`, for tests); by default the fastest each runs. */
  readonly engine?: TraceEngine;
}

/**
 * Failures with no worker ever answering after which the page stops trying workers: two, so a
 * tile of the first render is traced in the page before the pool gives it up (three attempts).
 */
const WORKERLESS_AFTER_FAILURES = 2;

/** The longest wait before replacing a worker that keeps failing. */
const MAX_REPLACE_DELAY_MS = 10_000;

/** One worker per logical core, at least one. */
export function defaultWorkerCount(): number {
  return Math.max(1, navigator.hardwareConcurrency || 1);
}

export class BrowserPool {
  private readonly pool: TilePool;
  /** Failures since a worker last sent anything; replacements slow down as it grows. */
  private failuresInARow = 0;

  readonly size: number;
  private readonly onWorkerFailure: (reason: string) => void;

  /**
   * True when tiles are traced on the page's own thread: no worker could be created, or none
   * ever answered (its script fails to load) before `WORKERLESS_AFTER_FAILURES` failures.
   */
  inPage: boolean;
  /** Whether any worker has sent anything yet. */
  private anyAnswered = false;

  constructor(options: BrowserPoolOptions = {}) {
    this.onWorkerFailure = options.onWorkerFailure ?? (() => {});
    // `new Worker` throws where workers are disabled (a policy, a sandboxed frame): the page then
    // traces on its own thread with one in-page port, slower but working.
    let first: Worker | null = null;
    try {
      first = this.startWorker();
    } catch (error) {
      this.onWorkerFailure(`no trace worker can start here (${(error as Error)?.message ?? error}); rendering on the page itself, which is slower`);
    }
    this.inPage = first === null;
    this.size = this.inPage ? 1 : (options.workers ?? defaultWorkerCount());
    this.pool = new TilePool(() => {
      if (this.inPage) return inPagePort();
      let worker = first;
      first = null;
      try {
        worker ??= this.startWorker();
      } catch (error) {
        this.goInPage(`a trace worker could not be replaced (${(error as Error)?.message ?? error})`);
        return inPagePort();
      }
      return this.portOf(worker);
    }, this.size, undefined, options.engine);
  }

  /**
   * Starts rendering `packed`, cancelling the render still running, if any; with `frame`, the
   * workers paint the tiles into it (`SharedFrame`) and the callbacks get no samples or sums.
   */
  render(packed: PackedScene, callbacks: BrowserRenderCallbacks, frame?: SharedFrame): RenderHandle {
    return this.pool.render(packed, callbacks, planScene(packed), frame);
  }

  /** Ends every worker; the pool cannot be used afterwards. */
  close(): void {
    this.pool.close();
  }

  /** Switches replacements to in-page ports, saying why once. */
  private goInPage(reason: string): void {
    if (this.inPage) return;
    this.inPage = true;
    this.onWorkerFailure(`${reason}; rendering on the page itself from now on, which is slower`);
  }

  private startWorker(): Worker {
    return new Worker(new URL('./browser-trace-worker.ts', import.meta.url), { type: 'module', name: 'trace' });
  }

  private portOf(worker: Worker): TracePort {
    return {
      post: (message) => worker.postMessage(message),
      listen: (onMessage, onFailure) => {
        let failed = false;
        const fail = (reason: string) => {
          if (failed) return;
          failed = true;
          this.onWorkerFailure(reason);
          if (!this.anyAnswered && this.failuresInARow + 1 >= WORKERLESS_AFTER_FAILURES) {
            this.goInPage('no trace worker has started (is its script missing?)');
          }
          // A worker that cannot even start (a missing script) would be replaced in a tight
          // loop: after a few failures in a row, wait longer before each replacement.
          const delay = this.failuresInARow < 3 ? 0 : Math.min(MAX_REPLACE_DELAY_MS, 100 * 2 ** (this.failuresInARow - 3));
          this.failuresInARow++;
          if (delay === 0) onFailure(reason);
          else setTimeout(() => onFailure(reason), delay);
        };
        worker.addEventListener('message', (event: MessageEvent<FromWorker>) => {
          this.failuresInARow = 0;
          this.anyAnswered = true;
          onMessage(event.data);
        });
        worker.addEventListener('error', (event) => {
          // Handled here: the pool replaces the worker, and the page shows the message.
          event.preventDefault();
          fail(event.message || 'the worker failed to start or threw');
        });
        worker.addEventListener('messageerror', () => fail('a message from the worker could not be read'));
      },
      terminate: () => worker.terminate(),
    };
  }
}

/** The trace worker's core on the page's own thread, answering each message a task later. */
function inPagePort(): TracePort {
  let onMessage: (message: FromWorker) => void = () => {};
  let ended = false;
  const handle = createTraceWorker((message) => setTimeout(() => !ended && onMessage(message), 0));
  return {
    post: (message) => setTimeout(() => !ended && handle(message), 0),
    listen: (receive) => {
      onMessage = receive;
    },
    terminate: () => {
      ended = true;
    },
  };
}
