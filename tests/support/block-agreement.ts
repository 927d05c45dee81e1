/**
 * How a render is held against a reference renderer's converged image: the mean of each square
 * block, per channel, wherever the reference's mean is bright enough for a relative error to
 * mean something. Both images are linear RGB, the same size, 3 floats per pixel.
 */

import type { LinearImage } from './pfm.ts';

export interface BlockDisagreement {
  /** The block's top-left pixel. */
  readonly x: number;
  readonly y: number;
  readonly channel: 'R' | 'G' | 'B';
  readonly rendered: number;
  readonly reference: number;
  /** (rendered − reference) / reference. */
  readonly relative: number;
}

export interface BlockAgreement {
  /** Block-channels compared (the reference's mean above the floor). */
  readonly compared: number;
  /** Those off by more than the tolerance, worst first. */
  readonly disagreements: readonly BlockDisagreement[];
  /** The largest |relative| error of any compared block-channel. */
  readonly worst: number;
  /** The mean signed relative error over the compared block-channels (a bias shows here). */
  readonly meanRelative: number;
}

const CHANNELS = ['R', 'G', 'B'] as const;

/** Compares the `side`×`side` block means (blocks that fit whole) of `rendered` and `reference`. */
export function compareBlocks(rendered: LinearImage, reference: LinearImage, side: number, floor: number, tolerance: number): BlockAgreement {
  if (rendered.width !== reference.width || rendered.height !== reference.height) {
    throw new Error(`a ${rendered.width}×${rendered.height} render against a ${reference.width}×${reference.height} reference`);
  }
  const blockMean = (image: LinearImage, bx: number, by: number, channel: number) => {
    let sum = 0;
    for (let y = by; y < by + side; y++) for (let x = bx; x < bx + side; x++) sum += image.rgb[(y * image.width + x) * 3 + channel];
    return sum / (side * side);
  };
  const disagreements: BlockDisagreement[] = [];
  let compared = 0;
  let worst = 0;
  let relativeSum = 0;
  for (let by = 0; by + side <= reference.height; by += side) {
    for (let bx = 0; bx + side <= reference.width; bx += side) {
      for (let c = 0; c < 3; c++) {
        const expected = blockMean(reference, bx, by, c);
        if (!(expected > floor)) continue;
        const got = blockMean(rendered, bx, by, c);
        const relative = (got - expected) / expected;
        compared++;
        relativeSum += relative;
        worst = Math.max(worst, Math.abs(relative));
        if (!(Math.abs(relative) <= tolerance)) disagreements.push({ x: bx, y: by, channel: CHANNELS[c], rendered: got, reference: expected, relative });
      }
    }
  }
  disagreements.sort((a, b) => Math.abs(b.relative) - Math.abs(a.relative));
  return { compared, disagreements, worst, meanRelative: compared > 0 ? relativeSum / compared : 0 };
}
