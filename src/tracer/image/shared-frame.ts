/**
 * One render's frame in memory the page shares with its trace workers (SharedArrayBuffer, where
 * the page is cross-origin isolated): the sample buffer (`SampleImage`), a path traced render's
 * sums (`PathAccumulator`) and the shown image, RGBA. A worker paints each tile it traces
 * straight into it and resolves the tile's display rectangle (`FramePainter`): the calls the page
 * made for each tile before, so the same bytes. The page then only copies the changed rows to
 * the canvas, and no tile's message carries its samples.
 *
 * Two workers may paint overlapping tiles at once (tiles of two passes, or of two accumulation
 * rounds, are in flight together), and what a paint writes depends on what was painted before
 * (`SampleImage`'s finer-pass rule, a path pixel's running sums); so every paint and resolve
 * holds the frame's lock, and the paints of a render happen one after another, in some order,
 * as the page made them. `SampleImage` gives the same samples in any order of tiles, the sums are
 * exact in any order, and each paint resolves what it changed after changing it: the last resolve
 * of every pixel reads its final samples.
 *
 * A render claims the frame with a token of its own (`claimFrame`), which also clears it; a
 * worker paints only while its render's token owns the frame. So the tiles still in flight when
 * a render is stopped or replaced never land in the next render's frame, which reuses the memory.
 */

import { PATH_SUM_FIELDS } from '../layout.ts';
import { PixelItemIds } from './item-ids.ts';
import { PASS_SIZES, type Tile } from '../passes.ts';
import { PathAccumulator, paintTileResult } from './path-accumulator.ts';
import { SampleImage, displayRegion, resolvePixels, sampleImageStorage } from './sample-image.ts';

/** The cells of a frame's control words. */
const Control = {
  /** 1 while a thread paints or clears the frame, else 0. */
  Lock: 0,
  /** The token of the render that may paint (0: none). */
  Owner: 1,
  /** The last token given out. */
  LastToken: 2,
  Count: 3,
} as const;

/**
 * How long a thread waits for the lock before taking it anyway. A paint holds it for
 * milliseconds; only a worker ended while painting (the pool ends one it finds hung) leaves it
 * held for good, and then the render must go on.
 */
const LOCK_PATIENCE_MS = 5_000;

/** The memory of a frame, kept by the page for the next render of the same size. */
export interface FrameMemory {
  /** The shown image's size, and `highdef u` (samples per pixel along an axis, or its inverse). */
  readonly width: number;
  readonly height: number;
  readonly supersample: number;
  /** The sample buffer's size (`sampleBufferSize`). */
  readonly bufferWidth: number;
  readonly bufferHeight: number;
  readonly control: Int32Array;
  readonly samples: Uint8Array;
  readonly paintedBy: Uint8Array;
  readonly finestPass: Int32Array;
  /** The shown image, RGBA, row by row (`width × height`). */
  readonly pixels: Uint8Array;
  /** A path traced render's sums and sample counts per buffer pixel; null until a path traced render needs them. */
  sums: Float64Array | null;
  counts: Uint32Array | null;
}

/** A frame as one render owns it: what a worker is handed, in the render's scene message. */
export interface SharedFrame extends Omit<FrameMemory, 'sums' | 'counts'> {
  /** The render's token: it paints while the frame's owner is this. */
  readonly token: number;
  /** A path traced render's sums, counts and 2^exposure; null for the Whitted model. */
  readonly sums: Float64Array | null;
  readonly counts: Uint32Array | null;
  readonly exposureScale: number;
  /** The render's item id per shown pixel (`PixelItemIds.ids`, in shared memory), which the workers paint too; null: they send them. */
  readonly itemIds: Int32Array | null;
}

/** Whether frames can be shared with workers here: SharedArrayBuffer exists and (in a page) it is cross-origin isolated. */
export function sharedFramesAvailable(): boolean {
  if ((globalThis as { crossOriginIsolated?: boolean }).crossOriginIsolated === false) return false;
  return typeof SharedArrayBuffer === 'function';
}

const shared = (bytes: number) => new SharedArrayBuffer(bytes);

/** Shared memory for frames of `width × height` shown pixels over a `bufferWidth × bufferHeight` sample buffer. */
export function createFrameMemory(width: number, height: number, supersample: number, bufferWidth: number, bufferHeight: number): FrameMemory {
  return {
    width,
    height,
    supersample,
    bufferWidth,
    bufferHeight,
    control: new Int32Array(shared(Control.Count * 4)),
    ...sampleImageStorage(bufferWidth, bufferHeight, shared),
    pixels: new Uint8Array(shared(width * height * 4)),
    sums: null,
    counts: null,
  };
}

/** Whether the Atomics.wait of this thread may block (not on a page's main thread); null until tried. */
let waitAllowed: boolean | null = null;

function lock(control: Int32Array): void {
  let deadline = 0;
  while (Atomics.compareExchange(control, Control.Lock, 0, 1) !== 0) {
    const now = performance.now();
    if (deadline === 0) deadline = now + LOCK_PATIENCE_MS;
    else if (now > deadline) return; // its holder was ended while painting: the lock is this thread's now
    if (waitAllowed !== false) {
      try {
        Atomics.wait(control, Control.Lock, 1, LOCK_PATIENCE_MS);
        waitAllowed = true;
      } catch {
        waitAllowed = false; // a page's main thread may not block: it spins (a paint is short)
      }
    }
  }
}

function unlock(control: Int32Array): void {
  Atomics.store(control, Control.Lock, 0);
  Atomics.notify(control, Control.Lock, 1);
}

/** Runs `work` holding the frame's lock. */
export function withFrameLock<T>(frame: Pick<FrameMemory, 'control'>, work: () => T): T {
  lock(frame.control);
  try {
    return work();
  } finally {
    unlock(frame.control);
  }
}

/**
 * Gives the frame to a new render: cleared (nothing painted, a path render's sums at 0) and owned
 * by a fresh token, so that no earlier render paints it from now on. `exposure` is a path traced
 * render's 2^exposure (its sums are made on first need), or null for the Whitted model.
 * `itemIds`, the ids of the render's `PixelItemIds` in shared memory (`sharedItemIds`), are
 * painted by the workers too (the caller clears them).
 */
export function claimFrame(memory: FrameMemory, exposure: number | null, itemIds: Int32Array | null = null): SharedFrame {
  if (exposure !== null && memory.sums === null) {
    const pixels = memory.bufferWidth * memory.bufferHeight;
    memory.sums = new Float64Array(shared(pixels * PATH_SUM_FIELDS * 8));
    memory.counts = new Uint32Array(shared(pixels * 4));
  }
  return withFrameLock(memory, () => {
    const token = Atomics.add(memory.control, Control.LastToken, 1) + 1;
    Atomics.store(memory.control, Control.Owner, token);
    sampleImageOf(memory).clear();
    if (exposure !== null) accumulatorOf(memory, exposure).clear();
    return {
      ...memory,
      token,
      sums: exposure === null ? null : memory.sums,
      counts: exposure === null ? null : memory.counts,
      exposureScale: exposure ?? 1,
      itemIds,
    };
  });
}

/** Takes the frame from its render (stopped, replaced or done): tiles still in flight paint nothing. */
export function releaseFrame(frame: SharedFrame): void {
  withFrameLock(frame, () => {
    if (Atomics.load(frame.control, Control.Owner) === frame.token) Atomics.store(frame.control, Control.Owner, 0);
  });
}

/** A SampleImage over the frame's sample buffer (a view: it paints the shared memory). */
export function sampleImageOf(frame: Pick<FrameMemory, 'bufferWidth' | 'bufferHeight' | 'samples' | 'paintedBy' | 'finestPass'>): SampleImage {
  return new SampleImage(frame.bufferWidth, frame.bufferHeight, frame);
}

/** A PathAccumulator over the frame's sums (a view); the frame must have them (`claimFrame` of a path render). */
export function accumulatorOf(frame: Pick<FrameMemory, 'bufferWidth' | 'bufferHeight' | 'sums' | 'counts'>, exposure: number): PathAccumulator {
  if (!frame.sums || !frame.counts) throw new Error('this frame holds no path traced sums');
  return new PathAccumulator(frame.bufferWidth, frame.bufferHeight, exposure, { sums: frame.sums, counts: frame.counts });
}

/** Item ids for `width × height` pixels in shared memory, for a frame's workers to paint (`claimFrame`). */
export function sharedItemIds(width: number, height: number, supersample: number): PixelItemIds {
  const ids = new Int32Array(shared(width * height * 4));
  const pixels = new PixelItemIds(width, height, supersample, ids);
  pixels.clear();
  return pixels;
}

/** A worker's hand on one render's frame: paints the tiles it traces into it. */
export class FramePainter {
  private readonly image: SampleImage;
  private readonly accumulator: PathAccumulator | null;
  private readonly itemIds: PixelItemIds | null;

  constructor(private readonly frame: SharedFrame) {
    this.image = sampleImageOf(frame);
    this.accumulator = frame.sums ? accumulatorOf(frame, frame.exposureScale) : null;
    this.itemIds = frame.itemIds ? new PixelItemIds(frame.width, frame.height, frame.supersample, frame.itemIds) : null;
  }

  /** Whether it paints the tiles' item ids too (else they go to the owner). */
  get paintsItemIds(): boolean {
    return this.itemIds !== null;
  }

  /**
   * Paints a tile's samples (3 bytes each, `forEachSample` order) or a path tile's sums into the
   * frame, and resolves the shown pixels it changed, as `ProgressiveCanvas` did on the page;
   * and the samples' item ids (`ids`, in the same order; empty for a path tile past sample 0),
   * where the frame holds them. Returns false, painting nothing, when the frame is no longer its
   * render's.
   */
  paint(tile: Tile, result: Uint8Array | Float64Array, ids: Int32Array): boolean {
    const frame = this.frame;
    return withFrameLock(frame, () => {
      if (Atomics.load(frame.control, Control.Owner) !== frame.token) return false;
      if (this.itemIds && ids.length > 0) this.itemIds.paintTile(tile, ids);
      const inOrder = paintTileResult(this.image, this.accumulator, tile, result);
      // A tile of the first pass painted where nothing finer is: its rows repeat in bands of the pass's squares.
      const rowBand = tile.pass === 0 && inOrder ? PASS_SIZES[0] : 1;
      const region = displayRegion(tile, frame.supersample, frame.width, frame.height);
      resolvePixels(this.image, frame.supersample, frame.width, frame.height, frame.pixels, region, rowBand);
      return true;
    });
  }
}

/**
 * A path traced render's last step, on the owner's thread once every tile is in: every pixel's
 * mean of all its samples, resolved into the shown image (a pixel whose first-sample tile came
 * after one of its accumulation tiles shows its mean only then, as the CLI writes it).
 */
export function resolvePathFrame(frame: SharedFrame): void {
  withFrameLock(frame, () => {
    const image = sampleImageOf(frame);
    accumulatorOf(frame, frame.exposureScale).writeImage(image.samples);
    resolvePixels(image, frame.supersample, frame.width, frame.height, frame.pixels);
  });
}
