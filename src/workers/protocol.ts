/**
 * Every message between a render's owner and its trace workers, in one place. Requests carry the
 * render's id so results of a stopped or restarted render can be recognised and dropped.
 */

import type { SharedFrame } from '../tracer/image/shared-frame.ts';
import type { PackedScene } from '../tracer/pack/packed-scene.ts';
import type { Tile } from '../tracer/passes.ts';
import type { TraceEngine } from '../tracer/kernel/engine.ts';
import type { RayCounts } from '../tracer/tile-tracer.ts';

/** Owner → worker. */
export type ToWorker =
  /**
   * The scene of a render; sent to each worker once, before its first tile of that render.
   * `packed` is null when it is the very scene the worker already holds (a render of the same
   * text again), which spares copying its texels. `engine` is the one to trace with (the pool's
   * choice: the CLI's `--engine`, the page's `?engine=`); absent, the fastest this worker runs.
   * `frame`, where the owner shares one (`SharedFrame`), is where the worker paints the render's
   * tiles itself; its answers then carry no samples or sums.
   */
  | { readonly type: 'scene'; readonly renderId: number; readonly packed: PackedScene | null; readonly engine?: TraceEngine; readonly frame?: SharedFrame }
  /** Trace one tile of the current scene (a path tile, one with a sample range, comes back as `path-tile-done`). */
  | { readonly type: 'tile'; readonly renderId: number; readonly jobId: number; readonly tile: Tile };

/** What a worker tells of a traced tile besides its samples. */
export interface TileReport {
  /** Rays traced for this tile, by kind. */
  readonly rays: RayCounts;
  /**
   * Which engine traced it: `simd`, or where SIMD WebAssembly cannot run `scalar`, or where no
   * WebAssembly may be compiled the generated `js` (unless the pool chose one).
   */
  readonly engine: TraceEngine;
  /** Milliseconds the worker spent tracing it. */
  readonly msTrace: number;
  /** Milliseconds the worker spent painting it into the render's shared frame (absent: it did not, the owner paints). */
  readonly msPaint?: number;
}

/** Worker → owner. */
export type FromWorker =
  /**
   * A traced tile: 3 bytes per sample, in `forEachSample` order (none when the worker painted
   * them into the render's shared frame), and per sample the drawn item its centre ray hit first
   * (−1: none), for outlining items on the image without tracing again.
   */
  | {
      readonly type: 'tile-done';
      readonly renderId: number;
      readonly jobId: number;
      readonly samples: Uint8Array;
      readonly ids: Int32Array;
      readonly report: TileReport;
    }
  /**
   * A traced path tile: per traced pixel, in `forEachSample` order, `PATH_SUM_FIELDS` sums over
   * its samples of the tile's range (`PathSumField`; none when the worker added them to the
   * render's shared frame), and, when the range starts at the first
   * sample, that sample's item id (else `ids` is empty: picking reads the first sample only).
   */
  | {
      readonly type: 'path-tile-done';
      readonly renderId: number;
      readonly jobId: number;
      readonly sums: Float64Array;
      readonly ids: Int32Array;
      readonly report: TileReport;
    }
  /** A tile failed; the message is the error's text (errors cross as data). */
  | { readonly type: 'tile-failed'; readonly renderId: number; readonly jobId: number; readonly message: string };
