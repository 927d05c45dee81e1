/**
 * The sRGB transfer functions of IEC 61966-2-1, defined once: every RRGGBB colour of a path
 * traced scene and every texel is sRGB-encoded and is decoded with `srgbToLinear` before light
 * is computed with it; the path integrator's linear radiance is encoded with `linearToSrgb`
 * before it is written to 8 bits. The packer and the hosts compile this file with TypeScript and
 * the kernel (`kernel/assembly/`) with AssemblyScript, as `layout.ts` is, so it imports nothing
 * and uses only what both accept: `number` (f64 in AssemblyScript) and `Math`.
 */

/** Below this encoded value the curve is the straight segment c/12.92. */
const ENCODED_KNEE = 0.04045;
/** Below this linear value (ENCODED_KNEE/12.92) the curve is the straight segment 12.92·l. */
const LINEAR_KNEE = 0.0031308;
const LINEAR_SLOPE = 12.92;
const OFFSET = 0.055;
const GAMMA = 2.4;

/** The linear value of an sRGB-encoded one, both in [0, 1]. */
export function srgbToLinear(encoded: number): number {
  if (encoded <= ENCODED_KNEE) return encoded / LINEAR_SLOPE;
  return Math.pow((encoded + OFFSET) / (1 + OFFSET), GAMMA);
}

/** The sRGB encoding of a linear value, both in [0, 1]. */
export function linearToSrgb(linear: number): number {
  if (linear <= LINEAR_KNEE) return linear * LINEAR_SLOPE;
  return (1 + OFFSET) * Math.pow(linear, 1 / GAMMA) - OFFSET;
}
