/**
 * The corpus's rule for "the same image": at least a share of pixels within a tolerance on every
 * colour channel, compared at the reference's size (ours box-averaged down by a whole factor if
 * larger). The pixel comparison itself is the CLI's (`src/node/image-compare.ts`).
 */

import { boxDownsample, compareImages, differenceImage as redOverDimmed } from '../../src/node/image-compare.ts';
import type { RgbaImage } from '../../src/node/png.ts';

export { boxDownsample };

export interface Agreement {
  readonly share: number;
  readonly differing: number;
  readonly total: number;
  readonly maxDelta: number;
}

/** `ours` at the size of `reference`: box-averaged down by the whole factor between them. */
function atReferenceSize(ours: RgbaImage, reference: RgbaImage): RgbaImage {
  if (ours.width === reference.width && ours.height === reference.height) return ours;
  const factor = ours.width / reference.width;
  if (!Number.isInteger(factor) || ours.height !== reference.height * factor) {
    throw new Error(`sizes ${ours.width}×${ours.height} and ${reference.width}×${reference.height} differ by no whole factor`);
  }
  return boxDownsample(ours, factor);
}

/** Compares RGB of `ours` with `reference` (alpha is ignored). */
export function agreement(ours: RgbaImage, reference: RgbaImage, tolerance = 8): Agreement {
  const { differing, total, maxDelta } = compareImages(atReferenceSize(ours, reference), reference, tolerance, 3);
  return { share: 1 - differing / total, differing, total, maxDelta };
}

/** An image that shows where two images differ (red) over a dimmed copy of the reference. */
export function differenceImage(ours: RgbaImage, reference: RgbaImage, tolerance = 8): RgbaImage {
  return redOverDimmed(atReferenceSize(ours, reference), reference, tolerance, 3);
}
