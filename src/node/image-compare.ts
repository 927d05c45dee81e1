/**
 * Comparing two RGBA images pixel by pixel, for `rt-render check` and the project's own golden
 * and corpus tests: a pixel differs when one of its channels differs by more than a threshold.
 */

import type { RgbaImage } from './png.ts';

/** How two images of the same size differ. */
export interface ImageDifference {
  /** Pixels with a channel that differs by more than the threshold. */
  readonly differing: number;
  readonly total: number;
  /** The largest difference of any channel of any pixel (0 to 255). */
  readonly maxDelta: number;
  /** The first differing pixel, row by row from the top left, or null. */
  readonly first: { readonly x: number; readonly y: number } | null;
}

/** Which channels count: RGBA, or RGB when alpha is to be ignored (references without it). */
export type Channels = 3 | 4;

/** The largest channel difference of pixel `pixel` between two images of the same size. */
function pixelDelta(a: Uint8Array, b: Uint8Array, pixel: number, channels: Channels): number {
  let worst = 0;
  for (let c = 0, i = pixel * 4; c < channels; c++) {
    const delta = Math.abs(a[i + c] - b[i + c]);
    if (delta > worst) worst = delta;
  }
  return worst;
}

/** Whether two byte arrays hold the same bytes. */
function sameBytes(a: Uint8Array, b: Uint8Array): boolean {
  return Buffer.from(a.buffer, a.byteOffset, a.byteLength).equals(Buffer.from(b.buffer, b.byteOffset, b.byteLength));
}

/** Whether two images have the same width and height (the comparisons below need it). */
export function sameSize(a: RgbaImage, b: RgbaImage): boolean {
  return a.width === b.width && a.height === b.height;
}

/** Counts the pixels of `actual` that differ from `expected` by more than `threshold`. */
export function compareImages(actual: RgbaImage, expected: RgbaImage, threshold = 0, channels: Channels = 4): ImageDifference {
  if (!sameSize(actual, expected)) throw new Error(`cannot compare a ${actual.width}×${actual.height} image with a ${expected.width}×${expected.height} one`);
  const total = expected.width * expected.height;
  // Equal bytes (a passing golden check, the usual case) differ nowhere: one memory compare
  // instead of the walk below. A negative threshold counts even equal pixels, so it walks.
  if (threshold >= 0 && sameBytes(actual.data, expected.data)) return { differing: 0, total, maxDelta: 0, first: null };
  let differing = 0;
  let maxDelta = 0;
  let first = -1;
  for (let pixel = 0; pixel < total; pixel++) {
    const delta = pixelDelta(actual.data, expected.data, pixel, channels);
    if (delta > threshold) {
      if (differing === 0) first = pixel;
      differing++;
    }
    if (delta > maxDelta) maxDelta = delta;
  }
  return { differing, total, maxDelta, first: first < 0 ? null : { x: first % expected.width, y: Math.floor(first / expected.width) } };
}

/**
 * An image of where two images differ: the differing pixels in red over a dimmed grey copy of
 * `expected` (a third of its brightness), so the place of a difference reads at a glance.
 */
export function differenceImage(actual: RgbaImage, expected: RgbaImage, threshold = 0, channels: Channels = 4): RgbaImage {
  if (!sameSize(actual, expected)) throw new Error(`cannot compare a ${actual.width}×${actual.height} image with a ${expected.width}×${expected.height} one`);
  const data = new Uint8Array(expected.data.length);
  for (let pixel = 0, i = 0; pixel < expected.width * expected.height; pixel++, i += 4) {
    const differs = pixelDelta(actual.data, expected.data, pixel, channels) > threshold;
    const grey = (expected.data[i] + expected.data[i + 1] + expected.data[i + 2]) / 9;
    data[i] = differs ? 255 : grey;
    data[i + 1] = differs ? 0 : grey;
    data[i + 2] = differs ? 0 : grey;
    data[i + 3] = 255;
  }
  return { width: expected.width, height: expected.height, data };
}

/** Box-averages an image down by a whole factor (rounding half up), to compare it at a smaller size. */
export function boxDownsample(image: RgbaImage, factor: number): RgbaImage {
  if (factor === 1) return image;
  const width = Math.floor(image.width / factor);
  const height = Math.floor(image.height / factor);
  const data = new Uint8Array(width * height * 4);
  const count = factor * factor;
  for (let y = 0; y < height; y++) {
    for (let x = 0; x < width; x++) {
      for (let c = 0; c < 4; c++) {
        let sum = 0;
        for (let dy = 0; dy < factor; dy++) {
          for (let dx = 0; dx < factor; dx++) sum += image.data[((y * factor + dy) * image.width + x * factor + dx) * 4 + c];
        }
        data[(y * width + x) * 4 + c] = Math.floor((2 * sum + count) / (2 * count));
      }
    }
  }
  return { width, height, data };
}
