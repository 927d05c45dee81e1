import { describe, expect, it } from 'vitest';
import { planTiles, renderSamples, sampleCount, SAMPLE_BYTES, TileRenderer } from '../../src/tracer/index.ts';
import { LATTICE_HASH, improvedNoise } from '../../src/tracer/perlin.ts';
import { buildClean } from '../support/scenes.ts';

const scene = (highdef: string) => `global {\n width 64\n height 48\n highdef ${highdef}\n}\neye {\n coords -100 0 0\n}\n` +
  'light {\n coords -50 30 40\n}\nitem {\n type sphere\n radius 20\n checkerboard 20\n color FF0000\n}\n' +
  'item {\n type plane\n coords 0 0 -20\n checkerboard 10\n}\n';

describe('sampling', () => {
  it('traces a tile to the same bytes on any renderer, in any order', () => {
    const { packed } = buildClean(scene('1'));
    const tiles = planTiles(64, 48);
    const a = new TileRenderer(packed);
    const b = new TileRenderer(packed);
    for (const tile of [...tiles].reverse()) b.traceTile(tile, new Uint8Array(sampleCount(tile) * SAMPLE_BYTES));
    for (const tile of tiles) {
      const first = new Uint8Array(sampleCount(tile) * SAMPLE_BYTES);
      const second = new Uint8Array(first.length);
      a.traceTile(tile, first);
      b.traceTile(tile, second);
      expect(second).toEqual(first);
    }
  });

  it('seeds random rays from the scene and the sample, so renders repeat bit for bit', () => {
    const jittered = buildClean(scene('1 4')).packed;
    const once = renderSamples(jittered).image.samples;
    const twice = renderSamples(buildClean(scene('1 4')).packed).image.samples;
    expect(twice).toEqual(once);
    const plain = renderSamples(buildClean(scene('1')).packed).image.samples;
    // Extra rays soften edges: some samples must differ from the centre-only render.
    let differing = 0;
    for (let i = 0; i < plain.length; i++) if (plain[i] !== once[i]) differing++;
    expect(differing).toBeGreaterThan(10);
    expect(renderSamples(jittered).rays.camera).toBe(64 * 48 * 5);
  });

  it('traces width·u × height·u samples for highdef u', () => {
    expect(renderSamples(buildClean(scene('2')).packed).image.samples.length).toBe(128 * 96 * 3);
    expect(renderSamples(buildClean(scene('0.5')).packed).image.samples.length).toBe(32 * 24 * 3);
  });
});

describe('Perlin noise', () => {
  it('uses a permutation of 0…255, written twice', () => {
    const first = Array.from(LATTICE_HASH.subarray(0, 256));
    expect([...first].sort((a, b) => a - b)).toEqual(Array.from({ length: 256 }, (_, i) => i));
    expect(Array.from(LATTICE_HASH.subarray(256))).toEqual(first);
    expect(first.slice(0, 4)).toEqual([151, 160, 137, 91]);
  });

  it('is zero on the lattice, bounded, and continuous', () => {
    expect(improvedNoise(3, -7, 12)).toBe(0);
    let state = 7;
    for (let i = 0; i < 2000; i++) {
      state = (Math.imul(state, 1664525) + 1013904223) >>> 0;
      const x = (state / 2 ** 32) * 50 - 25;
      const n = improvedNoise(x, x * 0.7, -x * 1.3);
      expect(Math.abs(n)).toBeLessThanOrEqual(1.01);
      expect(Math.abs(improvedNoise(x + 1e-7, x * 0.7, -x * 1.3) - n)).toBeLessThan(1e-5);
    }
  });
});
