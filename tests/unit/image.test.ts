import { describe, expect, it } from 'vitest';
import { SampleImage, displayRegion, planTiles, resolvePixels, sampleCount, type Tile } from '../../src/tracer/index.ts';

/** Fake tile results: each sample's colour encodes its position, so painting can be checked. */
function fakeSamples(tile: Tile, colour: (x: number, y: number) => [number, number, number]): Uint8Array {
  const out = new Uint8Array(sampleCount(tile) * 3);
  let i = 0;
  const size = [32, 16, 8, 4, 2, 1][tile.pass];
  for (let y = Math.ceil(tile.y0 / size) * size; y < tile.y1; y += size) {
    for (let x = Math.ceil(tile.x0 / size) * size; x < tile.x1; x += size) {
      if (tile.pass > 0 && x % (2 * size) === 0 && y % (2 * size) === 0) continue;
      out.set(colour(x, y), i);
      i += 3;
    }
  }
  return out;
}

const positional = (x: number, y: number): [number, number, number] => [x & 255, y & 255, (x + y) & 255];

describe('painting samples', () => {
  it('fills each sample\'s square in the first pass', () => {
    const image = new SampleImage(40, 40);
    const [first] = planTiles(40, 40);
    image.paintTile(first, fakeSamples(first, positional));
    // (5, 7) lies in the square of sample (0, 0); (35, 3) in that of (32, 0).
    expect(Array.from(image.samples.subarray((7 * 40 + 5) * 3, (7 * 40 + 5) * 3 + 3))).toEqual([0, 0, 0]);
    expect(Array.from(image.samples.subarray((3 * 40 + 35) * 3, (3 * 40 + 35) * 3 + 3))).toEqual([32, 0, 32]);
  });

  it('ends with every pixel its own sample, whatever order the tiles arrive in', () => {
    const tiles = planTiles(70, 45);
    const inOrder = new SampleImage(70, 45);
    for (const tile of tiles) inOrder.paintTile(tile, fakeSamples(tile, positional));
    const reversed = new SampleImage(70, 45);
    for (const tile of [...tiles].reverse()) reversed.paintTile(tile, fakeSamples(tile, positional));
    expect(reversed.samples).toEqual(inOrder.samples);
    for (let y = 0; y < 45; y++) {
      for (let x = 0; x < 70; x++) {
        expect(Array.from(inOrder.samples.subarray((y * 70 + x) * 3, (y * 70 + x) * 3 + 3))).toEqual(positional(x, y));
      }
    }
  });

  it('shows after each pass the sample of the finest square painted over every pixel', () => {
    const tiles = planTiles(70, 45);
    const image = new SampleImage(70, 45);
    [32, 16, 8, 4, 2, 1].forEach((size, pass) => {
      for (const tile of tiles.filter((t) => t.pass === pass)) image.paintTile(tile, fakeSamples(tile, positional));
      for (let y = 0; y < 45; y++) {
        for (let x = 0; x < 70; x++) {
          const corner = positional(x - (x % size), y - (y % size));
          expect(Array.from(image.samples.subarray((y * 70 + x) * 3, (y * 70 + x) * 3 + 3))).toEqual(corner);
        }
      }
    });
  });

  it('paints a reused buffer as a new one after clear()', () => {
    const tiles = planTiles(70, 45);
    const fresh = new SampleImage(70, 45);
    for (const tile of tiles) fresh.paintTile(tile, fakeSamples(tile, positional));
    const reused = new SampleImage(70, 45);
    for (const tile of tiles) reused.paintTile(tile, fakeSamples(tile, () => [1, 2, 3]));
    reused.clear();
    for (const tile of tiles) reused.paintTile(tile, fakeSamples(tile, positional));
    expect(reused.samples).toEqual(fresh.samples);
  });
});

describe('resolving the shown image', () => {
  it('writes the same bytes into any output, word-aligned or not, for any highdef and region', () => {
    for (const [width, height, supersample] of [[37, 23, 1], [37, 23, 2], [37, 23, 3], [37, 23, 0.25], [40, 24, 0.5]]) {
      const bufferWidth = supersample >= 1 ? width * supersample : Math.ceil(width * supersample);
      const bufferHeight = supersample >= 1 ? height * supersample : Math.ceil(height * supersample);
      const image = new SampleImage(bufferWidth, bufferHeight);
      image.samples.forEach((_, i) => (image.samples[i] = (i * 37 + (i >> 5)) & 255));
      for (const region of [undefined, { x0: 3, y0: 5, x1: 29, y1: 19 }]) {
        const aligned = new Uint8ClampedArray(width * height * 4);
        const unaligned = new Uint8Array(width * height * 4 + 1).subarray(1);
        resolvePixels(image, supersample, width, height, aligned, region);
        resolvePixels(image, supersample, width, height, unaligned, region);
        expect(Array.from(aligned), `highdef ${supersample}`).toEqual(Array.from(unaligned));
      }
    }
  });


  it('averages u×u samples per pixel for highdef u > 1, rounding half up', () => {
    const image = new SampleImage(4, 2);
    // Pixel (0, 0) ← samples (0,0), (1,0), (0,1), (1,1).
    image.samples.set([10, 0, 255, 11, 0, 255], 0);
    image.samples.set([10, 1, 255, 10, 2, 254], 12);
    const out = new Uint8Array(2 * 1 * 4);
    resolvePixels(image, 2, 2, 1, out);
    expect(Array.from(out.subarray(0, 4))).toEqual([10, 1, 255, 255]);
  });

  it('fills 1/u pixels per sample for highdef u < 1', () => {
    const image = new SampleImage(2, 1);
    image.samples.set([1, 2, 3, 4, 5, 6]);
    const out = new Uint8Array(4 * 2 * 4);
    resolvePixels(image, 0.5, 4, 2, out);
    const pixel = (x: number, y: number) => Array.from(out.subarray((y * 4 + x) * 4, (y * 4 + x) * 4 + 3));
    expect([pixel(0, 0), pixel(1, 1), pixel(2, 0), pixel(3, 1)]).toEqual([[1, 2, 3], [1, 2, 3], [4, 5, 6], [4, 5, 6]]);
  });

  it('copies the rows of the 32-pass it is told repeat, to the same bytes as resolving them', () => {
    for (const [width, height, supersample] of [[70, 45, 1], [37, 23, 3], [70, 45, 0.25]]) {
      const bufferWidth = supersample >= 1 ? width * supersample : Math.ceil(width * supersample);
      const bufferHeight = supersample >= 1 ? height * supersample : Math.ceil(height * supersample);
      const image = new SampleImage(bufferWidth, bufferHeight);
      for (const tile of planTiles(bufferWidth, bufferHeight).filter((t) => t.pass === 0)) image.paintTile(tile, fakeSamples(tile, positional));
      for (const region of [undefined, { x0: 3, y0: 5, x1: 29, y1: 19 }]) {
        const copied = new Uint8ClampedArray(width * height * 4);
        const resolved = new Uint8ClampedArray(width * height * 4);
        resolvePixels(image, supersample, width, height, copied, region, 32);
        resolvePixels(image, supersample, width, height, resolved, region);
        expect(Array.from(copied), `highdef ${supersample}`).toEqual(Array.from(resolved));
      }
    }
  });

  it('maps a buffer rectangle to the shown pixels it affects', () => {
    expect(displayRegion({ x0: 32, y0: 0, x1: 65, y1: 31 }, 2, 100, 100)).toEqual({ x0: 16, y0: 0, x1: 33, y1: 16 });
    expect(displayRegion({ x0: 32, y0: 0, x1: 64, y1: 32 }, 0.25, 200, 100)).toEqual({ x0: 128, y0: 0, x1: 200, y1: 100 });
  });
});
