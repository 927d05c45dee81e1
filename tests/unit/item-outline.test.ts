/** The outline's rings around the items at the cursor: each pixel's 8-neighbour distance from them, capped. */

import { describe, expect, it } from 'vitest';
import { FAR, OUTLINE_RINGS, outlineRings } from '../../src/app/item-outline.ts';

/** The definition: the least Chebyshev distance to an outlined pixel, FAR past OUTLINE_RINGS. */
function ringsByDefinition(ids: Int32Array, width: number, height: number, outlined: Uint8Array): Uint8Array {
  const rings = new Uint8Array(width * height).fill(FAR);
  for (let y = 0; y < height; y++) {
    for (let x = 0; x < width; x++) {
      let best = Infinity;
      for (let v = 0; v < height; v++) {
        for (let u = 0; u < width; u++) {
          const id = ids[v * width + u];
          if (id >= 0 && outlined[id] === 1) best = Math.min(best, Math.max(Math.abs(u - x), Math.abs(v - y)));
        }
      }
      if (best <= OUTLINE_RINGS) rings[y * width + x] = best;
    }
  }
  return rings;
}

/** A deterministic pseudo-random sequence (xorshift), so that a failure can be made again. */
function randomSequence(seed: number): () => number {
  let state = seed;
  return () => {
    state ^= state << 13;
    state ^= state >>> 17;
    state ^= state << 5;
    return (state >>> 0) / 2 ** 32;
  };
}

describe('outlineRings', () => {
  it('gives every pixel its distance from the outlined items, as the definition does', () => {
    const random = randomSequence(19);
    for (let round = 0; round < 60; round++) {
      const width = 1 + Math.floor(random() * 17);
      const height = 1 + Math.floor(random() * 13);
      const items = 1 + Math.floor(random() * 4);
      // Sparse or dense item pixels, and background (−1) between them.
      const density = random();
      const ids = Int32Array.from({ length: width * height }, () => (random() < density * 0.3 ? Math.floor(random() * items) : -1));
      const outlined = Uint8Array.from({ length: items }, () => (random() < 0.5 ? 1 : 0));
      expect(outlineRings(ids, width, height, outlined)).toEqual(ringsByDefinition(ids, width, height, outlined));
    }
  });

  it('rings one outlined pixel with squares, and leaves the far corners alone', () => {
    const width = 9;
    const ids = new Int32Array(width * width).fill(-1);
    ids[4 * width + 4] = 0;
    const rings = outlineRings(ids, width, width, Uint8Array.of(1));
    expect(rings[4 * width + 4]).toBe(0);
    expect(rings[3 * width + 5]).toBe(1);
    expect(rings[2 * width + 6]).toBe(2);
    expect(rings[1 * width + 4]).toBe(3);
    expect(rings[0]).toBe(FAR);
    // Nothing outlined: nothing ringed.
    expect([...outlineRings(ids, width, width, Uint8Array.of(0))].every((ring) => ring === FAR)).toBe(true);
  });
});
