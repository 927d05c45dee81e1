/**
 * The integer hash that seeds random choices (jittered camera rays, the turn of a soft light's
 * sample pattern): i32 multiplies wrap, as Math.imul does.
 */

/** A 32-bit integer hash step (a murmur3-style finaliser). */
// @ts-ignore: decorator
@inline export function mix32(h: i32): i32 {
  h ^= h >>> 16;
  h = h * 0x85ebca6b;
  h ^= h >>> 13;
  h = h * 0xc2b2ae35;
  h ^= h >>> 16;
  return h;
}

/** The 32-bit hash `h`, read as unsigned, as a fraction in [0, 1): a multiple of 2⁻³². */
// @ts-ignore: decorator
@inline export function unitOfHash(h: i32): f64 {
  return <f64>(<u32>h) / 4294967296;
}
