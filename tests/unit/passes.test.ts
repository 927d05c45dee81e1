import { describe, expect, it } from 'vitest';
import { PASS_SIZES, REFINE_PASS, forEachSample, planTiles, sampleCount, tracedInPass } from '../../src/tracer/index.ts';

describe('the progressive pass plan', () => {
  it('has the square sizes 32, 16, 8, 4, 2, 1', () => {
    expect(PASS_SIZES).toEqual([32, 16, 8, 4, 2, 1]);
  });

  it.each([
    [1, 1],
    [33, 17],
    [100, 75],
    [257, 130],
    [1024, 768],
  ])('traces every sample of a %i×%i buffer exactly once over the six passes', (width, height) => {
    const count = new Uint8Array(width * height);
    const passOf = new Int8Array(width * height).fill(-1);
    let outsideTile = 0;
    for (const tile of planTiles(width, height)) {
      forEachSample(tile, (x, y) => {
        if (x < tile.x0 || x >= tile.x1 || y < tile.y0 || y >= tile.y1) outsideTile++;
        count[y * width + x]++;
        passOf[y * width + x] = tile.pass;
      });
    }
    expect(outsideTile).toBe(0);
    expect(count.every((c) => c === 1)).toBe(true);
    let wrongPass = 0;
    for (let y = 0; y < height; y++) {
      for (let x = 0; x < width; x++) if (!tracedInPass(passOf[y * width + x], x, y)) wrongPass++;
    }
    expect(wrongPass).toBe(0);
  });

  it('traces in the first pass exactly the multiples of 32, and in pass s the multiples of s not of 2s', () => {
    expect(tracedInPass(0, 0, 0)).toBe(true);
    expect(tracedInPass(0, 32, 64)).toBe(true);
    expect(tracedInPass(0, 16, 0)).toBe(false);
    expect(tracedInPass(1, 16, 0)).toBe(true);
    expect(tracedInPass(1, 32, 32)).toBe(false);
    expect(tracedInPass(5, 3, 8)).toBe(true);
    expect(tracedInPass(5, 2, 8)).toBe(false);
  });

  it('orders tiles pass by pass, coarsest first', () => {
    const passes = planTiles(300, 200).map((t) => t.pass);
    expect(passes).toEqual([...passes].sort((a, b) => a - b));
    expect(new Set(passes)).toEqual(new Set([0, 1, 2, 3, 4, 5]));
  });

  it('ends with the refine pass, which holds every sample once more, only when asked', () => {
    const seen = new Uint8Array(150 * 70);
    const tiles = planTiles(150, 70, true);
    expect(tiles.map((t) => t.pass)).toEqual([...planTiles(150, 70).map((t) => t.pass), ...tiles.filter((t) => t.pass === REFINE_PASS).map(() => REFINE_PASS)]);
    for (const tile of tiles.filter((t) => t.pass === REFINE_PASS)) {
      expect([tile.x1 - tile.x0 <= 64, tile.y1 - tile.y0 <= 64]).toEqual([true, true]);
      forEachSample(tile, (x, y) => seen[y * 150 + x]++);
    }
    expect(seen.every((count) => count === 1)).toBe(true);
    expect(tracedInPass(REFINE_PASS, 3, 5)).toBe(true);
  });

  it('counts the samples forEachSample visits', () => {
    for (const tile of planTiles(70, 40, true)) {
      let visited = 0;
      forEachSample(tile, () => visited++);
      expect(sampleCount(tile)).toBe(visited);
      expect(visited).toBeGreaterThan(0);
    }
  });
});
