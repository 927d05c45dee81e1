/**
 * Paints one render's tiles onto the canvas, pixel for pixel as the CLI assembles its PNG: each
 * tile goes into a SampleImage (`paintTile`) the moment it arrives, and the display rectangles it
 * affects are resolved (`resolvePixels`, the CLI's averaging) into one ImageData and put on the
 * canvas at each flush (every few animation frames while rendering, at once when the 32-pass
 * completes, and after the last tile).
 *
 * Where the page is cross-origin isolated the workers do the painting and resolving themselves,
 * into a frame shared with this thread (`SharedFrame`, claimed for the render by
 * `claimCanvasFrame`), and this thread only copies the rectangle the tiles reported since the
 * last flush from it to the canvas. The tiles are then painted as they are traced, in no held
 * order (`SampleImage` gives the same bytes in any order); the 32-pass still shows alone, since
 * the pool hands out no later tile before the 32-pass is all back.
 *
 * Otherwise tiles are painted in pass order: a tile of a finer pass that arrives while a coarser pass is
 * still missing tiles is held back until that pass is complete. So the canvas always shows whole
 * passes plus part of the next one. When the 32-pass completes the canvas is updated at once and
 * shows exactly that pass, as uniform 32×32 squares; the held tiles of the 16-pass are let in a
 * task later, not in the same one, so the 32-pass is what the page shows and reports before the
 * next one is painted over it, even when all of the next pass's tiles were already waiting.
 */

import {
  ACCUMULATE_PASS,
  CompletedSamples,
  PASS_SIZES,
  PathAccumulator,
  REFINE_PASS,
  SampleImage,
  displayRegion,
  exposureScale,
  imageSize,
  isPathTraced,
  refinesEdges,
  paintTileResult,
  resolvePixels,
  sampleBufferSize,
  sampleCount,
  samplesPerTilePixel,
  supersampling,
  type PackedScene,
  type Tile,
} from '../tracer/index.ts';
import {
  accumulatorOf,
  claimFrame,
  createFrameMemory,
  releaseFrame,
  resolvePathFrame,
  sampleImageOf,
  type FrameMemory,
  type SharedFrame,
} from '../tracer/image/shared-frame.ts';
import { planScene } from '../workers/tile-pool.ts';

/** The buffers of the last render on each canvas, reused by the next render of the same size. */
interface Buffers {
  readonly image: SampleImage;
  readonly pixels: ImageData;
  /** A path traced render's sums (made by the first such render of this size). */
  accumulator: PathAccumulator | null;
  /** The shared frame the image (and the sums) are views of, or null where the page paints them itself. */
  readonly frame: FrameMemory | null;
}

/** What a tile brings: its samples' bytes, or a path tile's sums (`PATH_SUM_FIELDS` per pixel). */
type TileResult = Uint8Array | Float64Array;
const buffersOf = new WeakMap<CanvasRenderingContext2D, Buffers>();

/**
 * A cleared SampleImage and an ImageData for a render, reusing the last render's when the sizes
 * match: a 1280×1024 render needs 10 MB of them, and allocating (and later collecting) that on
 * every click cost the page's main thread milliseconds before the first tile. Only one render
 * paints a canvas at a time (the previous one is disposed first), so sharing them is safe.
 */
function buffersFor(context: CanvasRenderingContext2D, packed: PackedScene, shared: boolean): Buffers {
  const { width: bufferWidth, height: bufferHeight } = sampleBufferSize(packed);
  const { width, height } = imageSize(packed);
  const supersample = supersampling(packed);
  const last = buffersOf.get(context);
  if (
    last &&
    last.image.bufferWidth === bufferWidth &&
    last.image.bufferHeight === bufferHeight &&
    last.pixels.width === width &&
    last.pixels.height === height &&
    (last.frame === null ? !shared : shared && last.frame.supersample === supersample)
  ) {
    // The stale samples need no clearing: a pixel is resolved only once a tile has painted it.
    // (A shared frame is cleared when claimed.)
    if (!shared) last.image.clear();
    return last;
  }
  const frame = shared ? createFrameMemory(width, height, supersample, bufferWidth, bufferHeight) : null;
  const image = frame ? sampleImageOf(frame) : new SampleImage(bufferWidth, bufferHeight);
  const buffers = { image, pixels: context.createImageData(width, height), accumulator: null, frame };
  buffersOf.set(context, buffers);
  return buffers;
}

/**
 * The canvas's shared frame, cleared and claimed for a render of `packed` (see `SharedFrame`):
 * handed to the pool with the render's tiles, so it is claimed before they go out, and then to
 * the render's `ProgressiveCanvas`. `itemIds` (shared, cleared) are the render's ids for the
 * workers to paint too.
 */
export function claimCanvasFrame(context: CanvasRenderingContext2D, packed: PackedScene, itemIds: Int32Array | null = null): SharedFrame {
  const buffers = buffersFor(context, packed, true);
  return claimFrame(buffers.frame!, isPathTraced(packed) ? exposureScale(packed) : null, itemIds);
}

interface Region {
  readonly x0: number;
  readonly y0: number;
  readonly x1: number;
  readonly y1: number;
}

const area = (r: Region) => (r.x1 - r.x0) * (r.y1 - r.y0);
const contains = (outer: Region, inner: Region) =>
  outer.x0 <= inner.x0 && outer.y0 <= inner.y0 && outer.x1 >= inner.x1 && outer.y1 >= inner.y1;

export class ProgressiveCanvas {
  readonly width: number;
  readonly height: number;
  /** Samples in the traced buffer (`width·u × height·u`, or one per pixel: `sampleBufferSize`). */
  readonly bufferSamples: number;
  /** Samples the render's tiles hold: the buffer's, and the buffer's again when the refine pass runs. */
  readonly sampleTotal: number;
  /** Passes in the render's plan: the six of `PASS_SIZES`, and the refine pass for adaptive sampling. */
  private readonly passCount: number;
  /** Samples painted so far (a path tile's: its pixels × its range). */
  samplesPainted = 0;
  /** A path traced render's sums, and the samples every painted pixel has; null for the Whitted model. */
  private readonly accumulator: PathAccumulator | null;
  private readonly completed: CompletedSamples | null;
  /** A path traced render's samples per pixel, when all are in. */
  private readonly samplesPerPixelTotal: number;
  private readonly supersample: number;
  private readonly image: SampleImage;
  private readonly pixels: ImageData;
  /** The render's shared frame, which its workers paint, or null where this thread paints. */
  private readonly frame: SharedFrame | null;
  /** The frame's shown image, as the canvas's kind of bytes (a copy into `pixels` is then a plain copy). */
  private readonly framePixels: Uint8ClampedArray | null;
  private readonly tilesInPass: number[];
  private readonly paintedInPass: number[];
  private readonly held: { tile: Tile; result: TileResult }[][];
  private dirty: Region[] = [];
  /** Index of the first pass not yet complete (`passCount` when all are). */
  private passIndex = 0;
  /** A task that lets held tiles in is queued. */
  private releaseQueued = false;
  /** The render was stopped or replaced: nothing more is painted. */
  private disposed = false;
  private readonly releaseChannel = new MessageChannel();

  /**
   * Sizes the canvas for `packed` (which clears it only when the size changes, so the previous
   * image stays under the new one until it is painted over). `onPassComplete(pass)` is called
   * when every tile of pass `pass` is painted; for the 32-pass, right after the canvas shows it.
   * `frame`, from `claimCanvasFrame` of this canvas and `packed`, is where the workers paint.
   */
  constructor(
    private readonly context: CanvasRenderingContext2D,
    packed: PackedScene,
    private readonly onPassComplete: (pass: number) => void,
    frame: SharedFrame | null = null,
  ) {
    ({ width: this.width, height: this.height } = imageSize(packed));
    this.supersample = supersampling(packed);
    const { width: bufferWidth, height: bufferHeight } = sampleBufferSize(packed);
    this.bufferSamples = bufferWidth * bufferHeight;
    const tiles = planScene(packed);
    const pathTraced = isPathTraced(packed);
    this.passCount = pathTraced ? ACCUMULATE_PASS + 1 : refinesEdges(packed) ? REFINE_PASS + 1 : PASS_SIZES.length;
    this.sampleTotal = tiles.reduce((total, tile) => total + sampleCount(tile) * samplesPerTilePixel(tile), 0);
    this.samplesPerPixelTotal = pathTraced ? tiles.reduce((most, tile) => Math.max(most, tile.endSample ?? 0), 0) : 0;
    this.completed = pathTraced ? new CompletedSamples(tiles) : null;
    const canvas = context.canvas;
    if (canvas.width !== this.width || canvas.height !== this.height) {
      canvas.width = this.width;
      canvas.height = this.height;
    }
    this.frame = frame;
    const buffers = frame ? buffersOf.get(context) : buffersFor(context, packed, false);
    if (frame && buffers?.frame?.pixels !== frame.pixels) throw new Error("a render's shared frame is not its canvas's (claimCanvasFrame)");
    ({ image: this.image, pixels: this.pixels } = buffers!);
    this.framePixels = frame ? new Uint8ClampedArray(frame.pixels.buffer, frame.pixels.byteOffset, frame.pixels.length) : null;
    if (frame) {
      // Claimed and cleared with the frame (its workers may be painting already).
      this.accumulator = frame.sums ? accumulatorOf(frame, frame.exposureScale) : null;
    } else {
      if (pathTraced) {
        // Tens of MB at 1280×1024: kept with the canvas's other buffers for the next path render.
        if (buffers!.accumulator) buffers!.accumulator.clear(exposureScale(packed));
        else buffers!.accumulator = new PathAccumulator(bufferWidth, bufferHeight, exposureScale(packed));
      }
      this.accumulator = pathTraced ? buffers!.accumulator : null;
    }
    this.tilesInPass = Array.from({ length: this.passCount }, () => 0);
    this.paintedInPass = Array.from({ length: this.passCount }, () => 0);
    this.held = Array.from({ length: this.passCount }, () => []);
    for (const tile of tiles) this.tilesInPass[tile.pass]++;
    this.skipEmptyPasses();
    this.releaseChannel.port1.onmessage = () => {
      this.releaseQueued = false;
      if (this.disposed) return;
      this.paintHeld();
      this.completePass();
    };
  }

  /**
   * The square size of the pass being traced (the last pass's once all are done), or `'refine'` for
   * the adaptive refine pass; 1 for a path traced render's accumulation, which fills single pixels.
   */
  get passSize(): number | 'refine' {
    const pass = Math.min(this.passIndex, this.passCount - 1);
    return pass === REFINE_PASS ? 'refine' : pass === ACCUMULATE_PASS ? 1 : PASS_SIZES[pass];
  }

  /** A path traced render's samples every painted pixel has and the samples per pixel it will have; null for the Whitted model. */
  get samplesPerPixel(): { readonly everyPixel: number; readonly total: number } | null {
    return this.completed ? { everyPixel: this.completed.samplesEveryPixelHas, total: this.samplesPerPixelTotal } : null;
  }

  /** A path traced render's noise estimate over what is painted (`PathAccumulator.noise`); null when it has none. */
  noise(): number | null {
    return this.accumulator?.noise() ?? null;
  }

  /**
   * Takes a tile's samples (3 bytes each, `forEachSample` order) or a path tile's sums; the canvas
   * shows it at the next flush. With a shared frame the worker painted it: `result` is empty.
   */
  accept(tile: Tile, result: TileResult): void {
    if (this.disposed) return;
    if (this.frame) {
      this.account(tile);
      this.completePass();
      return;
    }
    if (tile.pass > this.passIndex || this.releaseQueued) {
      this.held[tile.pass].push({ tile, result });
      return;
    }
    this.paint(tile, result);
    this.completePass();
  }

  /**
   * Stops all painting of this render (it was stopped, replaced or failed); flush first to show
   * what it has painted. Its buffers go to the next render on this canvas.
   */
  dispose(): void {
    if (this.disposed) return;
    this.disposed = true;
    this.dirty = [];
    this.releaseChannel.port1.close();
    // Its tiles still in flight paint nothing more: the next render of this size reuses the frame.
    if (this.frame) releaseFrame(this.frame);
  }

  /**
   * When the current pass has all its tiles: reports it and lets the next pass's held tiles in.
   * The 32-pass is also put on the canvas at once, and its successors are let in only a task
   * later, so the page shows and reports exactly that pass. A later pass waits for the next
   * flush like any tile: only what is on the canvas at a frame is ever seen, and on a small
   * scene, where every pass covers the whole image and all six complete within a few frames,
   * resolving and putting the whole image once per pass was most of the page's work.
   */
  private completePass(): void {
    while (this.passIndex < this.passCount && this.paintedInPass[this.passIndex] === this.tilesInPass[this.passIndex]) {
      const completed = this.passIndex++;
      this.skipEmptyPasses();
      if (completed === 0) {
        // Only the 32-pass is painted: its rows repeat in bands of 32, and are copied, not resolved.
        this.flush(PASS_SIZES[0]);
        this.onPassComplete(completed);
        if (this.passIndex < this.passCount && !this.releaseQueued && !this.frame) {
          this.releaseQueued = true;
          this.releaseChannel.port2.postMessage(null);
        }
        return;
      }
      this.onPassComplete(completed);
      this.paintHeld();
    }
  }

  /** Paints the held tiles of the current pass. */
  private paintHeld(): void {
    if (this.passIndex >= this.passCount) return;
    const waiting = this.held[this.passIndex];
    this.held[this.passIndex] = [];
    for (const held of waiting) this.paint(held.tile, held.result);
  }

  /**
   * Puts every display rectangle painted since the last flush on the canvas. `rowBand` is
   * `resolvePixels`' promise about the samples (1 promises nothing).
   */
  flush(rowBand = 1): void {
    if (this.disposed || this.dirty.length === 0) return;
    if (this.framePixels) {
      this.upload(this.framePixels);
      return;
    }
    // Largest first, and none inside one already put: on a small scene the tiles of several
    // passes each cover the whole image, and resolving it once per tile was most of a flush.
    const regions = this.dirty.filter((r) => r.x1 > r.x0 && r.y1 > r.y0).sort((a, b) => area(b) - area(a));
    const put: Region[] = [];
    for (const region of regions) {
      if (put.some((outer) => contains(outer, region))) continue;
      put.push(region);
      resolvePixels(this.image, this.supersample, this.width, this.height, this.pixels.data, region, rowBand);
      this.context.putImageData(this.pixels, 0, 0, region.x0, region.y0, region.x1 - region.x0, region.y1 - region.y0);
    }
    this.dirty = [];
  }

  /**
   * Copies the rectangle around every region painted since the last flush from the shared frame
   * into `pixels` and puts it on the canvas: one copy and one put per flush (an ImageData cannot
   * be made on shared memory).
   */
  private upload(framePixels: Uint8ClampedArray): void {
    let x0 = this.width, y0 = this.height, x1 = 0, y1 = 0;
    for (const r of this.dirty) {
      if (r.x1 <= r.x0 || r.y1 <= r.y0) continue;
      x0 = Math.min(x0, r.x0);
      y0 = Math.min(y0, r.y0);
      x1 = Math.max(x1, r.x1);
      y1 = Math.max(y1, r.y1);
    }
    this.dirty = [];
    if (x1 <= x0 || y1 <= y0) return;
    const data = this.pixels.data;
    const rowBytes = this.width * 4;
    if (x0 === 0 && x1 === this.width) data.set(framePixels.subarray(y0 * rowBytes, y1 * rowBytes), y0 * rowBytes);
    else for (let y = y0; y < y1; y++) data.set(framePixels.subarray(y * rowBytes + x0 * 4, y * rowBytes + x1 * 4), y * rowBytes + x0 * 4);
    this.context.putImageData(this.pixels, 0, 0, x0, y0, x1 - x0, y1 - y0);
  }

  /**
   * Paints whatever is still held and puts it on the canvas, which then shows the CLI's PNG:
   * every pixel was resolved, and resolved again after each tile that changed its samples.
   */
  finish(): void {
    if (this.disposed) return;
    for (let pass = 0; pass < this.passCount; pass++) {
      for (const held of this.held[pass]) this.paint(held.tile, held.result);
      this.held[pass] = [];
    }
    this.passIndex = this.passCount;
    if (this.frame?.sums) {
      resolvePathFrame(this.frame);
      this.dirty.push({ x0: 0, y0: 0, x1: this.width, y1: this.height });
    } else if (this.accumulator) {
      // Every pixel's mean of all its samples, as the CLI writes it (whatever order tiles came in).
      this.accumulator.writeImage(this.image.samples);
      this.dirty.push({ x0: 0, y0: 0, x1: this.width, y1: this.height });
    }
    this.flush();
    this.dispose();
  }

  private paint(tile: Tile, result: TileResult): void {
    paintTileResult(this.image, this.accumulator, tile, result);
    this.account(tile);
  }

  /** Counts a painted tile (its samples, its pass, a path range's progress) and marks its display rectangle for the next flush. */
  private account(tile: Tile): void {
    this.completed?.add(tile);
    this.samplesPainted += sampleCount(tile) * samplesPerTilePixel(tile);
    this.paintedInPass[tile.pass]++;
    this.dirty.push(displayRegion(tile, this.supersample, this.width, this.height));
  }

  /** A tiny buffer may have passes with no tiles at all; they count as complete. */
  private skipEmptyPasses(): void {
    while (this.passIndex < this.passCount && this.tilesInPass[this.passIndex] === 0) this.passIndex++;
  }
}
