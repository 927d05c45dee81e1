/**
 * Assembles traced samples into the shown image, the same way for the CLI and the canvas.
 *
 * Each traced sample of pass s fills its s×s square of the sample buffer (clipped at the edge)
 * unless a finer pass already painted there, so tiles may arrive in any order. The adaptive
 * refine pass counts as the finest: its samples overwrite the single-pixel pass's. The shown image is
 * `width × height`: for `highdef u > 1` each pixel is the rounded mean of its u×u samples; for
 * u < 1 each sample fills its 1/u square of pixels.
 */

import { forEachSample, passSize, skipsEarlierSamples, type Tile } from '../passes.ts';
import { SAMPLE_BYTES } from '../tile-tracer.ts';

const UNPAINTED = 255;

/**
 * Where a SampleImage keeps its state, for one that lives in memory shared with trace workers
 * (`SharedFrame`): the RGB samples, the pass that painted each, and one cell for the finest pass.
 */
export interface SampleImageStorage {
  readonly samples: Uint8Array;
  readonly paintedBy: Uint8Array;
  readonly finestPass: Int32Array;
}

/** Fresh storage for a buffer of `bufferWidth × bufferHeight`, nothing painted, in the memory `allocate` gives (by default an ArrayBuffer). */
export function sampleImageStorage(bufferWidth: number, bufferHeight: number, allocate: (bytes: number) => ArrayBufferLike = (bytes) => new ArrayBuffer(bytes)): SampleImageStorage {
  const pixels = bufferWidth * bufferHeight;
  const storage = {
    samples: new Uint8Array(allocate(pixels * SAMPLE_BYTES)),
    paintedBy: new Uint8Array(allocate(pixels)),
    finestPass: new Int32Array(allocate(4)),
  };
  storage.paintedBy.fill(UNPAINTED);
  storage.finestPass[0] = -1;
  return storage;
}

/**
 * The version of painting and resolving: bumped whenever `SampleImage.paintTile` or
 * `resolvePixels` give other bytes for the same samples (a shard part's renderer digest holds it,
 * so parts painted or resolved differently do not merge). `tests/unit/renderer-digest.test.ts`
 * pins their output to this number, so a change without a bump fails there.
 */
export const RESOLVE_VERSION = 1;

export class SampleImage {
  /** RGB per buffer pixel. */
  readonly samples: Uint8Array;
  /** The pass index that last painted each buffer pixel, or UNPAINTED. */
  private readonly paintedBy: Uint8Array;
  /**
   * The finest pass painted so far (its one cell), or -1: while tiles come in pass order, no
   * pixel needs checking.
   */
  private readonly finestPass: Int32Array;

  constructor(
    readonly bufferWidth: number,
    readonly bufferHeight: number,
    storage: SampleImageStorage = sampleImageStorage(bufferWidth, bufferHeight),
  ) {
    const pixels = bufferWidth * bufferHeight;
    if (storage.samples.length !== pixels * SAMPLE_BYTES || storage.paintedBy.length !== pixels) {
      throw new Error(`a sample buffer of ${bufferWidth}×${bufferHeight} was given storage of ${storage.paintedBy.length} pixels`);
    }
    ({ samples: this.samples, paintedBy: this.paintedBy, finestPass: this.finestPass } = storage);
  }

  /** Makes the buffer as new (nothing painted), for another render of the same size. */
  clear(): void {
    this.paintedBy.fill(UNPAINTED);
    this.finestPass[0] = -1;
  }

  /**
   * Paints a tile's result bytes (as `TileTracer.traceTile` wrote them) into the buffer. Returns
   * whether it came in pass order (nothing finer was painted before it).
   */
  paintTile(tile: Tile, data: Uint8Array): boolean {
    const pass = tile.pass;
    // In pass order (the usual case) nothing finer can be under this tile: fill whole rows.
    const finest = this.finestPass[0];
    const inOrder = pass >= finest;
    if (pass > finest) this.finestPass[0] = pass;
    if (inOrder) this.paintInOrder(tile, data);
    else this.paintUnderFiner(tile, data);
    return inOrder;
  }

  /**
   * Paints a tile where nothing finer is painted yet. Each row of samples is written once into
   * the first buffer row of its squares and then copied down whole, which is what makes a large
   * tile of a coarse pass cheap. The squares a row skips (traced by the pass before) hold that
   * pass's sample down the whole square already, so copying them down with the row changes
   * nothing. The walk is `forEachSample`'s, written out.
   */
  private paintInOrder(tile: Tile, data: Uint8Array): void {
    const pass = tile.pass;
    const size = passSize(pass);
    const skips = skipsEarlierSamples(pass);
    const width = this.bufferWidth;
    const height = this.bufferHeight;
    const samples = this.samples;
    const paintedBy = this.paintedBy;
    const startX = Math.ceil(tile.x0 / size) * size;
    const startY = Math.ceil(tile.y0 / size) * size;
    const previous = size * 2;
    let offset = 0;
    for (let y = startY; y < tile.y1; y += size) {
      const rowWasTraced = skips && y % previous === 0;
      const first = y * width;
      let spanEnd = startX;
      for (let x = startX; x < tile.x1; x += size) {
        const xEnd = Math.min(x + size, width);
        spanEnd = xEnd;
        if (rowWasTraced && x % previous === 0) continue;
        const r = data[offset], g = data[offset + 1], b = data[offset + 2];
        offset += SAMPLE_BYTES;
        for (let j = first + x, i = j * 3, end = first + xEnd; j < end; j++, i += 3) {
          samples[i] = r;
          samples[i + 1] = g;
          samples[i + 2] = b;
          paintedBy[j] = pass;
        }
      }
      const yEnd = Math.min(y + size, height);
      for (let row = y + 1; row < yEnd; row++) {
        samples.copyWithin((row * width + startX) * 3, (first + startX) * 3, (first + spanEnd) * 3);
        paintedBy.copyWithin(row * width + startX, first + startX, first + spanEnd);
      }
    }
  }

  /** Paints a tile that arrived after a finer pass: only the pixels nothing finer has painted. */
  private paintUnderFiner(tile: Tile, data: Uint8Array): void {
    const pass = tile.pass;
    const size = passSize(pass);
    const width = this.bufferWidth;
    const samples = this.samples;
    const paintedBy = this.paintedBy;
    let offset = 0;
    forEachSample(tile, (x, y) => {
      const r = data[offset], g = data[offset + 1], b = data[offset + 2];
      offset += SAMPLE_BYTES;
      const xEnd = Math.min(x + size, width);
      const yEnd = Math.min(y + size, this.bufferHeight);
      for (let py = y; py < yEnd; py++) {
        for (let px = x, i = py * width + x; px < xEnd; px++, i++) {
          const painted = paintedBy[i];
          if (painted !== UNPAINTED && painted > pass) continue;
          paintedBy[i] = pass;
          samples[i * 3] = r;
          samples[i * 3 + 1] = g;
          samples[i * 3 + 2] = b;
        }
      }
    });
  }
}

/** The display rectangle (in shown pixels) that a buffer rectangle affects. */
export function displayRegion(
  tile: Pick<Tile, 'x0' | 'y0' | 'x1' | 'y1'>,
  supersample: number,
  width: number,
  height: number,
): { x0: number; y0: number; x1: number; y1: number } {
  if (supersample >= 1) {
    const k = Math.round(supersample);
    return {
      x0: Math.floor(tile.x0 / k),
      y0: Math.floor(tile.y0 / k),
      x1: Math.min(width, Math.ceil(tile.x1 / k)),
      y1: Math.min(height, Math.ceil(tile.y1 / k)),
    };
  }
  const k = Math.round(1 / supersample);
  return { x0: tile.x0 * k, y0: tile.y0 * k, x1: Math.min(width, tile.x1 * k), y1: Math.min(height, tile.y1 * k) };
}

/** Whether this machine stores a Uint32 with its lowest byte first (RGBA then packs as ABGR). */
const LITTLE_ENDIAN = new Uint8Array(new Uint32Array([1]).buffer)[0] === 1;

/**
 * Writes shown pixels of the rectangle [x0, x1) × [y0, y1) into `out`, an RGBA image of
 * `width × height` (alpha 255). `rowBand` may promise that every buffer row repeats the one above
 * it except at multiples of `rowBand` (as after the 32-pass, with 32): rows that read only such
 * repeats are then copied from the row above instead of resolved again.
 */
export function resolvePixels(
  image: SampleImage,
  supersample: number,
  width: number,
  height: number,
  out: Uint8Array | Uint8ClampedArray,
  region = { x0: 0, y0: 0, x1: width, y1: height },
  rowBand = 1,
): void {
  if (region.x1 <= region.x0 || region.y1 <= region.y0) return;
  // The page resolves a whole 1280×1024 image for a pass in a few frames' time: writing each
  // pixel as one 32-bit word is about three times faster than four byte stores.
  if (LITTLE_ENDIAN && out.byteOffset % 4 === 0) {
    resolveWords(image, supersample, width, new Uint32Array(out.buffer, out.byteOffset, width * height), region, rowBand);
  } else {
    resolveBytes(image, supersample, width, out, region);
  }
}

type Region = { readonly x0: number; readonly y0: number; readonly x1: number; readonly y1: number };

/** `resolvePixels` into little-endian RGBA words, row by row. */
function resolveWords(image: SampleImage, supersample: number, width: number, out: Uint32Array, region: Region, rowBand: number): void {
  const samples = image.samples;
  const bufferWidth = image.bufferWidth;
  const bufferHeight = image.bufferHeight;
  const { x0, y0, x1, y1 } = region;
  const averaged = supersample >= 1 && Math.round(supersample) > 1;
  const k = supersample >= 1 ? Math.round(supersample) : Math.round(1 / supersample);
  // The band of buffer rows a shown row reads, or -1 when it reads rows of two bands.
  const bandOf = (y: number): number => {
    const first = supersample < 1 ? Math.min(Math.floor(y / k), bufferHeight - 1) : y * (averaged ? k : 1);
    const last = averaged ? first + k - 1 : first;
    const band = Math.floor(first / rowBand);
    return band === Math.floor(last / rowBand) ? band : -1;
  };
  let previousBand = -1;
  for (let y = y0; y < y1; y++) {
    const row = y * width;
    const band = bandOf(y);
    if (band >= 0 && band === previousBand) {
      out.copyWithin(row + x0, row - width + x0, row - width + x1);
      continue;
    }
    previousBand = band;
    if (supersample < 1) {
      // Each sample fills k pixels of the row (the last sample also any remainder).
      const sy = Math.min(Math.floor(y / k), bufferHeight - 1);
      for (let x = x0; x < x1; ) {
        const sx = Math.min(Math.floor(x / k), bufferWidth - 1);
        const i = (sy * bufferWidth + sx) * 3;
        const end = sx === bufferWidth - 1 ? x1 : Math.min(x1, (sx + 1) * k);
        const word = samples[i] | (samples[i + 1] << 8) | (samples[i + 2] << 16) | 0xff000000;
        // A loop, not `fill`: a call per sample of a few pixels each cost more than the writes.
        for (let o = row + x, last = row + end; o < last; o++) out[o] = word;
        x = end;
      }
    } else if (!averaged) {
      for (let o = row + x0, end = row + x1, i = (y * bufferWidth + x0) * 3; o < end; o++, i += 3) {
        out[o] = samples[i] | (samples[i + 1] << 8) | (samples[i + 2] << 16) | 0xff000000;
      }
    } else {
      const count = k * k;
      for (let x = x0; x < x1; x++) {
        let r = 0, g = 0, b = 0;
        for (let sy = y * k; sy < y * k + k; sy++) {
          for (let sx = x * k, i = (sy * bufferWidth + sx) * 3; sx < x * k + k; sx++, i += 3) {
            r += samples[i];
            g += samples[i + 1];
            b += samples[i + 2];
          }
        }
        // Round half up: floor(mean + 1/2), in integers (all positive, so truncation floors).
        out[row + x] =
          ((2 * r + count) / (2 * count)) | (((2 * g + count) / (2 * count)) << 8) | (((2 * b + count) / (2 * count)) << 16) | 0xff000000;
      }
    }
  }
}

/** `resolvePixels` byte by byte, for an output that is not word-aligned (or a big-endian machine). */
function resolveBytes(
  image: SampleImage,
  supersample: number,
  width: number,
  out: Uint8Array | Uint8ClampedArray,
  region: Region,
): void {
  const samples = image.samples;
  const bufferWidth = image.bufferWidth;
  const bufferHeight = image.bufferHeight;
  if (Math.round(supersample) === 1 && supersample >= 1) {
    // One sample per pixel: a straight copy, RGB to RGBA.
    for (let y = region.y0; y < region.y1; y++) {
      for (let x = region.x0, i = (y * bufferWidth + x) * 3, o = (y * width + x) * 4; x < region.x1; x++, i += 3, o += 4) {
        out[o] = samples[i];
        out[o + 1] = samples[i + 1];
        out[o + 2] = samples[i + 2];
        out[o + 3] = 255;
      }
    }
    return;
  }
  if (supersample >= 1) {
    const k = Math.round(supersample);
    const count = k * k;
    for (let y = region.y0; y < region.y1; y++) {
      for (let x = region.x0; x < region.x1; x++) {
        let r = 0, g = 0, b = 0;
        for (let sy = y * k; sy < y * k + k; sy++) {
          for (let sx = x * k, i = (sy * bufferWidth + sx) * 3; sx < x * k + k; sx++, i += 3) {
            r += samples[i];
            g += samples[i + 1];
            b += samples[i + 2];
          }
        }
        const o = (y * width + x) * 4;
        // Round half up: floor(mean + 1/2), in integers.
        out[o] = Math.floor((2 * r + count) / (2 * count));
        out[o + 1] = Math.floor((2 * g + count) / (2 * count));
        out[o + 2] = Math.floor((2 * b + count) / (2 * count));
        out[o + 3] = 255;
      }
    }
    return;
  }
  const k = Math.round(1 / supersample);
  for (let y = region.y0; y < region.y1; y++) {
    const sy = Math.min(Math.floor(y / k), bufferHeight - 1);
    for (let x = region.x0; x < region.x1; x++) {
      const sx = Math.min(Math.floor(x / k), bufferWidth - 1);
      const i = (sy * bufferWidth + sx) * 3;
      const o = (y * width + x) * 4;
      out[o] = samples[i];
      out[o + 1] = samples[i + 1];
      out[o + 2] = samples[i + 2];
      out[o + 3] = 255;
    }
  }
}
