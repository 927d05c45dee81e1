/**
 * Assembles traced samples into the shown image, the same way for the CLI and the canvas.
 *
 * Each traced sample of pass s fills its s×s square of the sample buffer (clipped at the edge)
 * unless a finer pass already painted there, so tiles may arrive in any order. The shown image is
 * `width × height`: for `highdef u > 1` each pixel is the rounded mean of its u×u samples; for
 * u < 1 each sample fills its 1/u square of pixels.
 */

import { PASS_SIZES, forEachSample, type Tile } from './passes.ts';
import { SAMPLE_BYTES } from './render-tile.ts';

const UNPAINTED = 255;

export class SampleImage {
  /** RGB per buffer pixel. */
  readonly samples: Uint8Array;
  /** The pass index that last painted each buffer pixel, or UNPAINTED. */
  private readonly paintedBy: Uint8Array;
  /** The finest pass painted so far, or -1: while tiles come in pass order, no pixel needs checking. */
  private finestPass = -1;

  constructor(
    readonly bufferWidth: number,
    readonly bufferHeight: number,
  ) {
    this.samples = new Uint8Array(bufferWidth * bufferHeight * SAMPLE_BYTES);
    this.paintedBy = new Uint8Array(bufferWidth * bufferHeight).fill(UNPAINTED);
  }

  /** Paints a tile's result bytes (as `TileRenderer.traceTile` wrote them) into the buffer. */
  paintTile(tile: Tile, data: Uint8Array): void {
    const size = PASS_SIZES[tile.pass];
    const pass = tile.pass;
    const width = this.bufferWidth;
    const samples = this.samples;
    const paintedBy = this.paintedBy;
    // In pass order (the usual case) nothing finer can be under this tile: fill whole rows.
    const inOrder = pass >= this.finestPass;
    if (pass > this.finestPass) this.finestPass = pass;
    let offset = 0;
    forEachSample(tile, (x, y) => {
      const r = data[offset], g = data[offset + 1], b = data[offset + 2];
      offset += SAMPLE_BYTES;
      const xEnd = Math.min(x + size, width);
      const yEnd = Math.min(y + size, this.bufferHeight);
      if (inOrder) {
        const first = y * width;
        for (let i = (first + x) * 3, end = (first + xEnd) * 3; i < end; i += 3) {
          samples[i] = r;
          samples[i + 1] = g;
          samples[i + 2] = b;
        }
        paintedBy.fill(pass, first + x, first + xEnd);
        for (let row = y + 1; row < yEnd; row++) {
          samples.copyWithin((row * width + x) * 3, (first + x) * 3, (first + xEnd) * 3);
          paintedBy.fill(pass, row * width + x, row * width + xEnd);
        }
        return;
      }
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

/**
 * Writes shown pixels of the rectangle [x0, x1) × [y0, y1) into `out`, an RGBA image of
 * `width × height` (alpha 255).
 */
export function resolvePixels(
  image: SampleImage,
  supersample: number,
  width: number,
  height: number,
  out: Uint8Array | Uint8ClampedArray,
  region = { x0: 0, y0: 0, x1: width, y1: height },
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
