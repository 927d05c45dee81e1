/**
 * STAND-IN until branch path-lang lands its `colour-space.ts` (the one definition): the sRGB
 * transfer functions of IEC 61966-2-1, in the subset TypeScript and AssemblyScript both compile,
 * so that the kernel's texel decoding can be built and tested meanwhile. The merge takes
 * path-lang's file.
 */

/** The linear value of an sRGB-encoded one, both in [0, 1]. */
export function srgbToLinear(encoded: number): number {
  if (encoded <= 0.04045) return encoded / 12.92;
  return Math.pow((encoded + 0.055) / 1.055, 2.4);
}

/** The sRGB encoding of a linear value, both in [0, 1]. */
export function linearToSrgb(linear: number): number {
  if (linear <= 0.0031308) return linear * 12.92;
  return 1.055 * Math.pow(linear, 1 / 2.4) - 0.055;
}
