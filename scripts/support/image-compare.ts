/**
 * The corpus's rule for "the same image": at least a share of pixels within a tolerance on every
 * channel, compared at the reference's size (ours box-averaged down by a whole factor if larger).
 */

import type { RgbaImage } from '../../src/node/png.ts';

export interface Agreement {
  readonly share: number;
  readonly differing: number;
  readonly total: number;
  readonly maxDelta: number;
}

/** Box-averages an image down by a whole factor (rounding half up). */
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

/** Compares RGB of `ours` with `reference` (alpha is ignored). */
export function agreement(ours: RgbaImage, reference: RgbaImage, tolerance = 8): Agreement {
  let image = ours;
  if (ours.width !== reference.width || ours.height !== reference.height) {
    const factor = ours.width / reference.width;
    if (!Number.isInteger(factor) || ours.height !== reference.height * factor) {
      throw new Error(`sizes ${ours.width}×${ours.height} and ${reference.width}×${reference.height} differ by no whole factor`);
    }
    image = boxDownsample(ours, factor);
  }
  let differing = 0;
  let maxDelta = 0;
  const total = reference.width * reference.height;
  for (let i = 0; i < total; i++) {
    let worst = 0;
    for (let c = 0; c < 3; c++) worst = Math.max(worst, Math.abs(image.data[i * 4 + c] - reference.data[i * 4 + c]));
    if (worst > tolerance) differing++;
    if (worst > maxDelta) maxDelta = worst;
  }
  return { share: 1 - differing / total, differing, total, maxDelta };
}

/** An image that shows where two images differ (red) over a dimmed copy of the reference. */
export function differenceImage(ours: RgbaImage, reference: RgbaImage, tolerance = 8): RgbaImage {
  const factor = ours.width / reference.width;
  const image = factor === 1 ? ours : boxDownsample(ours, factor);
  const data = new Uint8Array(reference.data.length);
  for (let i = 0; i < reference.width * reference.height; i++) {
    let worst = 0;
    for (let c = 0; c < 3; c++) worst = Math.max(worst, Math.abs(image.data[i * 4 + c] - reference.data[i * 4 + c]));
    const grey = (reference.data[i * 4] + reference.data[i * 4 + 1] + reference.data[i * 4 + 2]) / 9;
    data[i * 4] = worst > tolerance ? 255 : grey;
    data[i * 4 + 1] = worst > tolerance ? 0 : grey;
    data[i * 4 + 2] = worst > tolerance ? 0 : grey;
    data[i * 4 + 3] = 255;
  }
  return { width: reference.width, height: reference.height, data };
}
