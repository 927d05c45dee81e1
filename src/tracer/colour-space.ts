/**
 * STAND-IN until branch path-lang lands its `colour-space.ts` (the one definition): the sRGB
 * encoding of IEC 61966-2-1, so the accumulator can be built and tested meanwhile. The merge
 * takes path-lang's file.
 */

/** The sRGB encoding of a linear value, both in [0, 1]. */
export function linearToSrgb(linear: number): number {
  if (linear <= 0.0031308) return linear * 12.92;
  return 1.055 * Math.pow(linear, 1 / 2.4) - 0.055;
}
