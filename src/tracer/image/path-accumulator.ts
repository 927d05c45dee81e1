/**
 * The image of a path traced render, the same for the page, the CLI and a merge of shards: per
 * pixel the sums its tiles bring (`PathSumField`: linear R, G, B and luminance², over its samples)
 * and how many samples they hold; the kernel has scaled every sample by 2^exposure already. A
 * pixel shows the mean of its samples, encoded to
 * sRGB and rounded to 8 bits (clamped). The sums are exact (`PATH_SUM_QUANTUM`), so any split of
 * the samples among tiles, workers and shards, in any order of arrival, gives the same bytes.
 *
 * The noise estimate is the mean, over the pixels bright enough to have one, of the relative
 * standard error of the pixel's mean luminance: with n ≥ 2 samples of luminance ℓ, mean μ = Σℓ/n
 * and sample variance s² = (Σℓ² − n·μ²)/(n − 1), the pixel's is √(s²/n) / μ. A pixel whose
 * mean luminance is below `NOISE_DARKEST_LUMINANCE` is left out: its relative error says nothing
 * the eye can see, and near 0 it grows without bound.
 */

import { linearToSrgb } from '../colour-space.ts';
import { LUMINANCE_BLUE, LUMINANCE_GREEN, LUMINANCE_RED, PATH_SUM_FIELDS, PathSumField } from '../layout.ts';
import { forEachSample, isPathTile, sampleCount, type PathTile, type Tile } from '../passes.ts';
import type { SampleImage } from './sample-image.ts';
import { SAMPLE_BYTES } from '../tile-tracer.ts';

/**
 * The darkest exposed linear mean luminance whose relative error the noise estimate counts: 1/255,
 * which sRGB encodes to byte 13 (a pixel darker than that is near black on any screen).
 */
export const NOISE_DARKEST_LUMINANCE = 1 / 255;

/** The 8-bit sRGB byte of a linear value already scaled by the exposure: clamped to [0, 1], rounded half up. */
function displayByte(exposed: number): number {
  const clamped = exposed > 0 ? (exposed < 1 ? exposed : 1) : 0; // NaN → 0
  return Math.floor(linearToSrgb(clamped) * 255 + 0.5);
}

export class PathAccumulator {
  /** Per pixel, row by row, `PATH_SUM_FIELDS` sums over the samples added so far. */
  readonly sums: Float64Array;
  /** Per pixel, the samples added so far. */
  readonly counts: Uint32Array;
  /** The display bytes of the last tile `paintTileResult` added (grown to the largest tile). */
  private meanBytes = new Uint8Array(0);

  constructor(
    readonly width: number,
    readonly height: number,
    /**
     * The scene's 2^exposure, which every sum already includes (the kernel applies it): kept so
     * that a merge refuses parts of another exposure (set anew by `clear`).
     */
    public exposureScale: number,
    /** Where the sums and counts live (memory shared with trace workers: `SharedFrame`); by default fresh, all 0. */
    storage: { readonly sums: Float64Array; readonly counts: Uint32Array } = {
      sums: new Float64Array(width * height * PATH_SUM_FIELDS),
      counts: new Uint32Array(width * height),
    },
  ) {
    if (storage.sums.length !== width * height * PATH_SUM_FIELDS || storage.counts.length !== width * height) {
      throw new Error(`a path image of ${width}×${height} was given storage of ${storage.counts.length} pixels`);
    }
    ({ sums: this.sums, counts: this.counts } = storage);
  }

  /** Forgets every sample, for another render of the same size (at `exposureScale`, by default the same). */
  clear(exposureScale = this.exposureScale): void {
    this.exposureScale = exposureScale;
    this.sums.fill(0);
    this.counts.fill(0);
  }

  /**
   * Adds a path tile's sums (`PATH_SUM_FIELDS` per traced pixel, `forEachSample` order, as
   * `tracePathTile` writes them) to its pixels. With `meanBytes`, writes there each traced
   * pixel's display bytes after the addition (`SAMPLE_BYTES` each, the same order): what
   * `SampleImage.paintTile` paints.
   */
  add(tile: PathTile, sums: Float64Array, meanBytes?: Uint8Array): void {
    const samples = tile.endSample - tile.firstSample;
    const { width, counts } = this;
    const all = this.sums;
    let i = 0;
    forEachSample(tile, (x, y) => {
      const pixel = y * width + x;
      const at = pixel * PATH_SUM_FIELDS;
      const from = i * PATH_SUM_FIELDS;
      for (let field = 0; field < PATH_SUM_FIELDS; field++) all[at + field] += sums[from + field];
      counts[pixel] += samples;
      if (meanBytes) this.writePixel(pixel, meanBytes, i * SAMPLE_BYTES);
      i++;
    });
  }

  /** Adds a path tile's sums (`add`) and returns its traced pixels' display bytes after it, in scratch memory the next call reuses. */
  addForDisplay(tile: PathTile, sums: Float64Array): Uint8Array {
    const bytes = sampleCount(tile) * SAMPLE_BYTES;
    if (this.meanBytes.length < bytes) this.meanBytes = new Uint8Array(bytes);
    const means = this.meanBytes.subarray(0, bytes);
    this.add(tile, sums, means);
    return means;
  }

  /** Adds a whole frame's sums (`PATH_SUM_FIELDS` per pixel, row by row), each pixel's over `samples` samples: a shard's part. */
  addFrame(sums: Float64Array, samples: number): void {
    if (sums.length !== this.sums.length) throw new Error(`a frame of ${this.width}×${this.height} has ${this.sums.length} sums, not ${sums.length}`);
    for (let i = 0; i < sums.length; i++) this.sums[i] += sums[i];
    for (let pixel = 0; pixel < this.counts.length; pixel++) this.counts[pixel] += samples;
  }

  /** Writes pixel `pixel`'s display bytes (R, G, B) at `out[at]`; black before any sample. */
  private writePixel(pixel: number, out: Uint8Array, at: number): void {
    const count = this.counts[pixel];
    if (count === 0) {
      out[at] = out[at + 1] = out[at + 2] = 0;
      return;
    }
    const scale = 1 / count;
    const sum = pixel * PATH_SUM_FIELDS;
    out[at] = displayByte(this.sums[sum + PathSumField.Red] * scale);
    out[at + 1] = displayByte(this.sums[sum + PathSumField.Green] * scale);
    out[at + 2] = displayByte(this.sums[sum + PathSumField.Blue] * scale);
  }

  /** Writes every pixel's display bytes into `out` (RGB, row by row: a `SampleImage`'s samples, the buffer being the image). */
  writeImage(out: Uint8Array): void {
    for (let pixel = 0; pixel < this.counts.length; pixel++) this.writePixel(pixel, out, pixel * SAMPLE_BYTES);
  }

  /** The noise estimate (see the top of this file), or null while no pixel has one (fewer than 2 samples, or all too dark). */
  noise(): number | null {
    const { sums, counts } = this;
    let total = 0;
    let counted = 0;
    for (let pixel = 0; pixel < counts.length; pixel++) {
      const n = counts[pixel];
      if (n < 2) continue;
      const at = pixel * PATH_SUM_FIELDS;
      const mean = (LUMINANCE_RED * sums[at + PathSumField.Red] + LUMINANCE_GREEN * sums[at + PathSumField.Green] + LUMINANCE_BLUE * sums[at + PathSumField.Blue]) / n;
      if (!(mean >= NOISE_DARKEST_LUMINANCE)) continue;
      const variance = Math.max(0, (sums[at + PathSumField.LuminanceSquared] - n * mean * mean) / (n - 1));
      total += Math.sqrt(variance / n) / mean;
      counted++;
    }
    return counted === 0 ? null : total / counted;
  }
}

/**
 * Paints a traced tile's result into `image`, the same for the page and for a worker painting a
 * shared frame: a tile's samples as they are; a path tile's sums added into `accumulator` first,
 * and its pixels' running means painted like samples (the first sample in its pass's squares, an
 * accumulation tile pixel by pixel). Returns whether the tile came in pass order (`paintTile`).
 */
export function paintTileResult(image: SampleImage, accumulator: PathAccumulator | null, tile: Tile, result: Uint8Array | Float64Array): boolean {
  if (!(result instanceof Float64Array)) return image.paintTile(tile, result);
  if (!accumulator || !isPathTile(tile)) throw new Error("a path tile's sums came to a render that is not path traced");
  return image.paintTile(tile, accumulator.addForDisplay(tile, result));
}
