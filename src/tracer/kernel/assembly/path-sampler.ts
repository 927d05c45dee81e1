/**
 * The path integrator's random numbers: each a pure function of the scene seed, the pixel, the
 * sample index and the dimension, with no state carried from one sample to the next, so that any
 * split of a pixel's samples among tiles, passes and workers draws the same numbers.
 *
 * The pixel position (dimensions 0 and 1) is the 2D Sobol sequence, whose first two dimensions
 * are a (0, 2)-sequence: every prefix of 2^k points puts one in each of 2^k equal strata of the
 * square, whatever their shape. Each pixel scrambles it by a nested uniform (Owen) scramble
 * seeded by its hash, in the hashed form of Burley, "Practical Hash-based Owen Scrambling"
 * (JCGT 2020), which keeps that property and decorrelates neighbouring pixels. Every other
 * dimension (lens, lobe, light, direction, roulette) is a hash of the sample's hash and the
 * dimension.
 */

import { mix32, unitOfHash } from './hash';
import { seed } from './bound-scene';

/** Mixed into a pixel's hash, so that the path samples do not repeat the jitter's numbers. */
const PATH_PIXEL_SALT: i32 = 0x68e31da4;
/** Mixed into the second Sobol dimension's scramble, so that its two dimensions are scrambled apart. */
const SECOND_DIMENSION_SALT: i32 = 0x1b56c4e9;
/** The step between dimensions' hash inputs: 2³² over the golden ratio, odd, so no two dimensions meet. */
const DIMENSION_STEP: i32 = 0x9e3779b9;

/** The hash of the pixel `startPixel` set, and of the sample `startSample` set. */
let pixelHash: i32 = 0;
let sampleHash: i32 = 0;

/** The sample's position in its pixel's square, in [0, 1)² (`startSample`). */
export let pixelU: f64 = 0;
export let pixelV: f64 = 0;

/** The bits of `v` in reverse order. */
// @ts-ignore: decorator
@inline function reverseBits(v: u32): u32 {
  v = ((v >>> 1) & 0x55555555) | ((v & 0x55555555) << 1);
  v = ((v >>> 2) & 0x33333333) | ((v & 0x33333333) << 2);
  v = ((v >>> 4) & 0x0f0f0f0f) | ((v & 0x0f0f0f0f) << 4);
  v = ((v >>> 8) & 0x00ff00ff) | ((v & 0x00ff00ff) << 8);
  return (v >>> 16) | (v << 16);
}

/**
 * The nested uniform scramble of the fraction `v` (a 32-bit fixed-point number) seeded by
 * `scramble`: a hash whose every output bit depends only on the input bits above it (Laine and
 * Karras' permutation, with Burley's constants) applied to the reversed bits.
 */
// @ts-ignore: decorator
@inline function owenScramble(v: u32, scramble: u32): u32 {
  let x = reverseBits(v);
  x ^= x * 0x3d20adea;
  x += scramble;
  x *= (scramble >>> 16) | 1;
  x ^= x * 0x05526c56;
  x ^= x * 0x53a22864;
  return reverseBits(x);
}

/** Sets the pixel whose samples the next `startSample` calls draw. */
// @ts-ignore: decorator
@inline export function startPixel(x: i32, y: i32): void {
  pixelHash = mix32(seed ^ mix32(x + mix32(y ^ PATH_PIXEL_SALT)));
}

/**
 * Sets sample `index` of the pixel: its hash, which every `dimension` reads, and its position in
 * the pixel's square (`pixelU`, `pixelV`): point `index` of the Sobol (0, 2)-sequence, scrambled.
 */
// @ts-ignore: decorator
@inline export function startSample(index: i32): void {
  sampleHash = mix32(pixelHash ^ mix32(index));
  // The first dimension is the van der Corput sequence (the index's bits reversed); the second
  // the Sobol generator matrix's: each set bit of the index adds (xor) a column, v_k = v_{k−1} ^ (v_{k−1} >> 1).
  const first = reverseBits(<u32>index);
  let second: u32 = 0;
  let column: u32 = 0x80000000;
  for (let bits = <u32>index; bits != 0; bits >>>= 1) {
    if ((bits & 1) != 0) second ^= column;
    column ^= column >>> 1;
  }
  pixelU = <f64>owenScramble(first, <u32>pixelHash) / 4294967296;
  pixelV = <f64>owenScramble(second, <u32>mix32(pixelHash ^ SECOND_DIMENSION_SALT)) / 4294967296;
}

/** The sample's uniform number in [0, 1) of dimension `dimension` (2 and up). */
// @ts-ignore: decorator
@inline export function dimension(dimension: i32): f64 {
  return unitOfHash(mix32(sampleHash + dimension * DIMENSION_STEP));
}
