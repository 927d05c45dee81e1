import { describe, expect, it } from 'vitest';
import { SAMPLING_STRATEGIES } from '../../src/scene-lang/index.ts';
import {
  ESTIMATED_REFINED_SHARE,
  REFINE_PASS,
  SampleImage,
  renderCostFacts,
  createTileTracer,
  planTiles,
  refinesEdges,
  renderSamples,
  sampleBufferSize,
  sampleCount,
  SAMPLE_BYTES,
  type PackedScene,
} from '../../src/tracer/index.ts';
import { KernelChecks } from '../../src/tracer/kernel/checks.ts';
import { Header, REFINE_TILE_SIDE, SamplingTag } from '../../src/tracer/layout.ts';
import { LATTICE_HASH } from '../../src/tracer/pack/perlin.ts';
import { buildClean } from '../support/scenes.ts';
import { seededRandom } from '../../scripts/support/seeded-random.ts';

const scene = (highdef: string) => `global {\n width 64\n height 48\n highdef ${highdef}\n}\neye {\n coords -100 0 0\n}\n` +
  'light {\n coords -50 30 40\n}\nitem {\n type sphere\n radius 20\n checkerboard 20\n color FF0000\n}\n' +
  'item {\n type plane\n coords 0 0 -20\n checkerboard 10\n}\n';

describe('sampling', () => {
  it('traces a tile to the same bytes on any renderer, in any order', () => {
    const { packed } = buildClean(scene('1'));
    const tiles = planTiles(64, 48);
    const a = createTileTracer(packed);
    const b = createTileTracer(packed);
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

/** The scene above with a sampling strategy (and, for adaptive, a threshold). */
const sampled = (sampling: string, highdef: string, threshold?: number) =>
  scene(highdef).replace('global {\n', `global {\n sampling ${sampling}\n${threshold === undefined ? '' : ` sampling_threshold ${threshold}\n`}`);

/**
 * Renders `packed` with every tile traced by a tracer of its own (as if each went to another
 * worker), in a shuffled order.
 */
function renderScattered(packed: PackedScene, seed: number): Uint8Array {
  const { width, height } = sampleBufferSize(packed);
  const tiles = planTiles(width, height, refinesEdges(packed));
  const random = seededRandom(seed);
  for (let i = tiles.length - 1; i > 0; i--) {
    const j = Math.floor(random() * (i + 1));
    [tiles[i], tiles[j]] = [tiles[j], tiles[i]];
  }
  const image = new SampleImage(width, height);
  tiles.forEach((tile) => {
    const out = new Uint8Array(sampleCount(tile) * SAMPLE_BYTES);
    createTileTracer(packed).traceTile(tile, out);
    image.paintTile(tile, out);
  });
  return image.samples;
}

describe('sampling strategies', () => {
  it.each(SAMPLING_STRATEGIES)('render %s to the same bytes whatever tracer traces which tile, in any order', (sampling) => {
    const { packed } = buildClean(sampled(sampling, '3'));
    const inOrder = renderSamples(packed).image.samples;
    expect(renderScattered(packed, 1)).toEqual(inOrder);
    expect(renderScattered(packed, 2)).toEqual(inOrder);
  });

  it('trace one sample per pixel, the mean of k×k rays, for every strategy but corner', () => {
    for (const sampling of ['middle', 'grid', 'random', 'jittered'] as const) {
      const { packed } = buildClean(sampled(sampling, '3'));
      const { image, rays } = renderSamples(packed);
      expect(image.samples.length, sampling).toBe(64 * 48 * 3);
      expect(rays.camera, sampling).toBe(64 * 48 * (sampling === 'middle' ? 1 : 9));
    }
    // Drafts keep the draft's buffer: each cell is the pixel.
    expect(renderSamples(buildClean(sampled('grid', '0.5')).packed).image.samples.length).toBe(32 * 24 * 3);
  });

  it('place rays where each strategy says, inside the sample', () => {
    const checks = new KernelChecks(buildClean(scene('1')).packed);
    const positions = (tag: SamplingTag, k: number, x: number, y: number) =>
      Array.from({ length: k * k }, (_, ray) => checks.placeRay(tag, k, 12345, x, y, ray));
    expect(positions(SamplingTag.Middle, 1, 7, 3)).toEqual([[7.5, 3.5]]);
    expect(positions(SamplingTag.Corner, 1, 7, 3)).toEqual([[7, 3]]);
    expect(positions(SamplingTag.Grid, 2, 7, 3)).toEqual([[7.25, 3.25], [7.75, 3.25], [7.25, 3.75], [7.75, 3.75]]);
    for (const k of [1, 3, 4]) {
      const jittered = positions(SamplingTag.Jittered, k, 7, 3);
      // One ray in each stratum, row by row.
      jittered.forEach(([px, py], ray) => {
        expect(Math.floor((px - 7) * k), `ray ${ray}`).toBe(ray % k);
        expect(Math.floor((py - 3) * k), `ray ${ray}`).toBe(Math.floor(ray / k));
      });
      for (const [px, py] of positions(SamplingTag.Random, k, 7, 3)) {
        expect(px >= 7 && px < 8 && py >= 3 && py < 4).toBe(true);
      }
    }
    // Random points are not the grid's, and differ from pixel to pixel.
    expect(positions(SamplingTag.Random, 2, 7, 3)).not.toEqual(positions(SamplingTag.Grid, 2, 7, 3));
    expect(positions(SamplingTag.Random, 2, 7, 3).map(([px, py]) => [px - 7, py - 3])).not.toEqual(
      positions(SamplingTag.Random, 2, 8, 3).map(([px, py]) => [px - 8, py - 3]),
    );
  });

  /**
   * A white floor and a black sky, unlit: the horizon is the buffer's middle row line, y = H/2,
   * below which every ray hits the floor. With H = 9 it cuts row 4 in half, so a pixel's colour
   * there is 255 × the share of its rays below y = 4.5.
   */
  const horizon = (sampling: string, highdef: string) =>
    `global {\n width 6\n height 9\n distscreen 50\n highdef ${highdef}\n sampling ${sampling}\n}\n` +
    'item {\n type plane\n coords 0 0 -10\n color FFFFFF\n}\n';

  it('cover a half-covered pixel by the share of its rays that fall on the covered half', () => {
    const row = (sampling: string, highdef: string, y: number) => {
      const { image } = renderSamples(buildClean(horizon(sampling, highdef)).packed);
      return Array.from({ length: 6 }, (_, x) => image.samples[(y * 6 + x) * 3]);
    };
    // Rows wholly above and below the horizon, for every strategy.
    for (const sampling of ['middle', 'grid', 'random', 'jittered', 'adaptive']) {
      expect(row(sampling, '4', 3), sampling).toEqual([0, 0, 0, 0, 0, 0]);
      expect(row(sampling, '4', 5), sampling).toEqual([255, 255, 255, 255, 255, 255]);
    }
    // Two of a 4×4 grid's rows, and two of a jittered pattern's rows of strata, lie below 4.5.
    expect(row('grid', '4', 4)).toEqual(Array(6).fill(Math.floor((255 * 8) / 16)));
    expect(row('jittered', '4', 4)).toEqual(Array(6).fill(Math.floor((255 * 8) / 16)));
    expect(row('grid', '3', 4)).toEqual(Array(6).fill(Math.floor((255 * 3) / 9)));
    // Random points cover it by chance: some share of 16, not the same in every pixel.
    const random = row('random', '4', 4);
    expect(random.every((value) => Array.from({ length: 17 }, (_, m) => Math.floor((255 * m) / 16)).includes(value))).toBe(true);
    expect(new Set(random).size).toBeGreaterThan(1);
    // The centre ray lies on the horizon itself, parallel to the floor: it misses.
    expect(row('middle', '4', 4)).toEqual([0, 0, 0, 0, 0, 0]);
    // The corner strategy at highdef 1 traces row 4 at y = 4, above the horizon.
    expect(row('corner', '1', 4)).toEqual([0, 0, 0, 0, 0, 0]);
  });

  it('refine exactly the pixels whose centre colour differs from a neighbour by more than the threshold', () => {
    for (const threshold of [0, 16, 60, 255]) {
      const adaptive = buildClean(sampled('adaptive', '3', threshold)).packed;
      const middle = renderSamples(buildClean(sampled('middle', '1')).packed).image.samples;
      // The jittered render with the adaptive scene's seed: what a refined pixel must be.
      const jitteredScene = buildClean(sampled('jittered', '3')).packed;
      new Float64Array(jitteredScene.buffer, jitteredScene.byteOffset, Header.Seed + 1)[Header.Seed] = new Float64Array(adaptive.buffer, adaptive.byteOffset, Header.Seed + 1)[Header.Seed];
      const jittered = renderSamples(jitteredScene).image.samples;
      const { image, rays } = renderSamples(adaptive);
      let refined = 0, wrong = 0;
      for (let y = 0; y < 48; y++) {
        for (let x = 0; x < 64; x++) {
          let differs = false;
          for (let dy = -1; dy <= 1; dy++) {
            for (let dx = -1; dx <= 1; dx++) {
              const nx = x + dx, ny = y + dy;
              if (nx < 0 || ny < 0 || nx >= 64 || ny >= 48) continue;
              for (let c = 0; c < 3; c++) if (Math.abs(middle[(y * 64 + x) * 3 + c] - middle[(ny * 64 + nx) * 3 + c]) > threshold) differs = true;
            }
          }
          if (differs) refined++;
          const expected = differs ? jittered : middle;
          for (let c = 0; c < 3; c++) if (image.samples[(y * 64 + x) * 3 + c] !== expected[(y * 64 + x) * 3 + c]) wrong++;
        }
      }
      expect(wrong, `threshold ${threshold}`).toBe(0);
      if (threshold === 0) expect(refined).toBeGreaterThan(64 * 48 * 0.5);
      if (threshold === 16) expect(refined).toBeGreaterThan(100);
      if (threshold === 16) expect(refined).toBeLessThan(64 * 48 * 0.6);
      if (threshold === 255) expect(refined).toBe(0);
      // Camera rays: one per pixel in the passes 32…1, then the refine pass's centre rays over
      // each tile and its border, and k² for each refined pixel.
      const tiles = planTiles(64, 48, true).filter((tile) => tile.pass === REFINE_PASS);
      const bordered = tiles.reduce((sum, t) => sum + (Math.min(64, t.x1 + 1) - Math.max(0, t.x0 - 1)) * (Math.min(48, t.y1 + 1) - Math.max(0, t.y0 - 1)), 0);
      expect(rays.camera, `threshold ${threshold}`).toBe(64 * 48 + bordered + 9 * refined);
    }
  });

  it('refines in tiles that each depend on the scene alone, borders included', () => {
    // Tiles of the refine pass are REFINE_TILE_SIDE a side; a scene wider than one tile has inner borders.
    const wide = sampled('adaptive', '2').replace('width 64', `width ${REFINE_TILE_SIDE + 20}`);
    const { packed } = buildClean(wide);
    expect(renderScattered(packed, 3)).toEqual(renderSamples(packed).image.samples);
  });

  it('tell the render estimate their samples and camera rays per sample', () => {
    const facts = (sampling: string, highdef: string) => renderCostFacts(buildClean(sampled(sampling, highdef)).packed);
    expect(facts('corner', '2 3')).toMatchObject({ samples: 128 * 96, cameraRaysPerSample: 4 });
    expect(facts('middle', '3')).toMatchObject({ samples: 64 * 48, cameraRaysPerSample: 1 });
    for (const sampling of ['grid', 'random', 'jittered']) expect(facts(sampling, '3')).toMatchObject({ samples: 64 * 48, cameraRaysPerSample: 9 });
    // Adaptive: the centre ray, the refine pass's centre rays again, and k² for the share it is assumed to refine.
    expect(facts('adaptive', '4')).toMatchObject({ samples: 64 * 48, cameraRaysPerSample: 2 + ESTIMATED_REFINED_SHARE * 16 });
    expect(facts('adaptive', '1')).toMatchObject({ samples: 64 * 48, cameraRaysPerSample: 1 });
  });

  it('has no refine pass where it would refine nothing (adaptive with k = 1) or for other strategies', () => {
    expect(refinesEdges(buildClean(sampled('adaptive', '1')).packed)).toBe(false);
    expect(refinesEdges(buildClean(sampled('adaptive', '0.5')).packed)).toBe(false);
    expect(refinesEdges(buildClean(sampled('jittered', '4')).packed)).toBe(false);
    expect(refinesEdges(buildClean(sampled('adaptive', '2')).packed)).toBe(true);
    expect(planTiles(64, 48, true).some((tile) => tile.pass === REFINE_PASS)).toBe(true);
    expect(planTiles(64, 48).some((tile) => tile.pass === REFINE_PASS)).toBe(false);
  });

  it('seeds random, jittered and adaptive sampling from the scene, so renders repeat bit for bit', () => {
    for (const sampling of ['random', 'jittered', 'adaptive']) {
      const once = renderSamples(buildClean(sampled(sampling, '2')).packed).image.samples;
      expect(renderSamples(buildClean(sampled(sampling, '2')).packed).image.samples, sampling).toEqual(once);
    }
    const seedOf = (text: string) => {
      const { packed } = buildClean(text);
      return new Float64Array(packed.buffer, packed.byteOffset, Header.Seed + 1)[Header.Seed];
    };
    expect(seedOf(sampled('jittered', '2'))).not.toBe(0);
    expect(seedOf(sampled('grid', '2'))).toBe(0);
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
    // The kernel's noise, over the lattice the packer wrote.
    const checks = new KernelChecks(buildClean(scene('1')).packed);
    const improvedNoise = (x: number, y: number, z: number) => checks.noise(x, y, z);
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
