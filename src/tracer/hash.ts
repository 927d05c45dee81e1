/**
 * The integer hash that seeds every random choice of a render (jittered camera rays, the turn of
 * a soft light's sample pattern): Math.imul, so that the kernel's i32 multiply
 * (`kernel/assembly/hash.ts`) gives the same bits.
 */

/** A 32-bit integer hash step (a murmur3-style finaliser). */
export function mix32(h: number): number {
  h ^= h >>> 16;
  h = Math.imul(h, 0x85ebca6b);
  h ^= h >>> 13;
  h = Math.imul(h, 0xc2b2ae35);
  h ^= h >>> 16;
  return h | 0;
}
