/**
 * Progressive accumulation of path traced samples, on made-up samples (the same sums a kernel
 * would write: exact multiples of `PATH_SUM_QUANTUM`): the plan gives every pixel each of its
 * samples once, the accumulator's bytes and noise follow their definitions and do not depend on
 * how the samples were split or in what order they came, and the tile pool hands path tiles out
 * and their sums back, over any number of workers.
 */

import { describe, expect, it } from 'vitest';
import {
  ACCUMULATE_PASS,
  CompletedSamples,
  PASS_SIZES,
  PathAccumulator,
  accumulationRounds,
  forEachSample,
  isPathTile,
  planAccumulation,
  planPathTiles,
  planTiles,
  sampleCount,
  type PathTile,
  type Tile,
} from '../../src/tracer/index.ts';
import { linearToSrgb } from '../../src/tracer/colour-space.ts';
import { HEADER_FIELDS, LUMINANCE_BLUE, LUMINANCE_GREEN, LUMINANCE_RED, PATH_SUM_FIELDS, PATH_SUM_QUANTUM } from '../../src/tracer/layout.ts';
import { MOST_ROUND_SAMPLES } from '../../src/tracer/passes.ts';
import type { FromWorker, ToWorker } from '../../src/workers/protocol.ts';
import { TilePool, type TracePort } from '../../src/workers/tile-pool.ts';

/** A made-up sample's linear R, G, B: a hash of pixel and sample, quantized as the kernel does, from 0 to about 1.5 (some clip). */
function sampleColour(x: number, y: number, s: number): [number, number, number] {
  let h = (Math.imul(x + 1, 0x9e3779b1) ^ Math.imul(y + 7, 0x85ebca6b) ^ Math.imul(s + 13, 0xc2b2ae35)) >>> 0;
  const next = () => {
    h ^= h << 13;
    h ^= h >>> 17;
    h ^= h << 5;
    h >>>= 0;
    return (h % 100_000) * PATH_SUM_QUANTUM;
  };
  return [next(), next(), next()];
}

/** The samples every pixel of `accumulator` holds (the fewest any pixel holds), counted from its pixels. */
const fewestSamples = (accumulator: PathAccumulator) => (accumulator.counts.length === 0 ? 0 : Math.min(...accumulator.counts));

const luminance = ([r, g, b]: readonly number[]) => LUMINANCE_RED * r + LUMINANCE_GREEN * g + LUMINANCE_BLUE * b;

/** What `tracePathTile` writes for a tile: per traced pixel, the sums over the tile's range. */
function syntheticSums(tile: PathTile): Float64Array {
  const sums = new Float64Array(sampleCount(tile) * PATH_SUM_FIELDS);
  let i = 0;
  forEachSample(tile, (x, y) => {
    for (let s = tile.firstSample; s < tile.endSample; s++) {
      const colour = sampleColour(x, y, s);
      sums[i] += colour[0];
      sums[i + 1] += colour[1];
      sums[i + 2] += colour[2];
      sums[i + 3] += luminance(colour) ** 2;
    }
    i += PATH_SUM_FIELDS;
  });
  return sums;
}

/** The display bytes of a frame accumulated from `tiles` in the order given. */
function accumulate(width: number, height: number, tiles: readonly PathTile[], exposure = 1): { bytes: Uint8Array; accumulator: PathAccumulator } {
  const accumulator = new PathAccumulator(width, height, exposure);
  for (const tile of tiles) accumulator.add(tile, syntheticSums(tile));
  const bytes = new Uint8Array(width * height * 3);
  accumulator.writeImage(bytes);
  return { bytes, accumulator };
}

/** A deterministic shuffle (xorshift), for tiles arriving in any order. */
function shuffled<T>(items: readonly T[], seed: number): T[] {
  const out = [...items];
  let state = seed;
  for (let i = out.length - 1; i > 0; i--) {
    state ^= state << 13;
    state ^= state >>> 17;
    state ^= state << 5;
    const j = (state >>> 0) % (i + 1);
    [out[i], out[j]] = [out[j], out[i]];
  }
  return out;
}

describe('the path plan', () => {
  it('grows its rounds 1, 2, 4, … up to the most a round adds, the last cut at spp', () => {
    expect(accumulationRounds(1, 64)).toEqual([[1, 2], [2, 4], [4, 8], [8, 16], [16, 32], [32, 48], [48, 64]]);
    expect(accumulationRounds(1, 1)).toEqual([]);
    expect(accumulationRounds(0, 5)).toEqual([[0, 1], [1, 3], [3, 5]]);
    const long = accumulationRounds(1, 1000);
    expect(Math.max(...long.map(([a, b]) => b - a))).toBe(MOST_ROUND_SAMPLES);
    expect(long.at(-1)![1]).toBe(1000);
  });

  it.each([
    [1, 1, 1],
    [33, 17, 5],
    [100, 70, 64],
    [257, 130, 3],
  ])('gives every pixel of a %i×%i frame each of its %i samples exactly once, the first in the six passes', (width, height, spp) => {
    const plan = planPathTiles(width, height, spp);
    const firstPasses = plan.filter((tile) => tile.pass < PASS_SIZES.length);
    // The six passes are the Whitted model's tiles, each tracing the first sample.
    expect(firstPasses.map(({ pass, x0, y0, x1, y1 }) => ({ pass, x0, y0, x1, y1 }))).toEqual(planTiles(width, height));
    expect(firstPasses.every((tile) => tile.firstSample === 0 && tile.endSample === 1)).toBe(true);
    expect(plan.slice(firstPasses.length).every((tile) => tile.pass === ACCUMULATE_PASS)).toBe(true);
    // Per pixel, a bit per sample: each set exactly once.
    const seen = new Uint8Array(width * height * spp);
    let twice = 0;
    for (const tile of plan) {
      forEachSample(tile, (x, y) => {
        for (let s = tile.firstSample; s < tile.endSample; s++) twice += seen[(y * width + x) * spp + s]++;
      });
    }
    expect(twice).toBe(0);
    expect(seen.every((hit) => hit === 1)).toBe(true);
  });

  it('counts the samples every pixel has as rounds complete, in any order of arrival', () => {
    const plan = planPathTiles(130, 70, 10);
    const completed = new CompletedSamples(plan);
    const accumulator = new PathAccumulator(130, 70, 1);
    const sums = (tile: PathTile) => new Float64Array(sampleCount(tile) * PATH_SUM_FIELDS);
    // Out of order, every pixel has at least the samples counted (a pixel may have more, of ranges not all back).
    let under = 0;
    for (const tile of shuffled(plan, 99)) {
      completed.add(tile);
      accumulator.add(tile, sums(tile));
      if (completed.samplesEveryPixelHas > fewestSamples(accumulator)) under++;
    }
    expect(under).toBe(0);
    expect(completed.samplesEveryPixelHas).toBe(10);
    // In order, at each round's end exactly the pixels' count.
    const inOrder = new CompletedSamples(plan);
    const counts = new PathAccumulator(130, 70, 1);
    const atRoundEnds: [number, number][] = [];
    plan.forEach((tile, i) => {
      inOrder.add(tile);
      counts.add(tile, sums(tile));
      if (plan[i + 1]?.endSample !== tile.endSample) atRoundEnds.push([inOrder.samplesEveryPixelHas, fewestSamples(counts)]);
    });
    expect(atRoundEnds.map(([counted]) => counted)).toEqual([1, 2, 4, 8, 10]);
    expect(atRoundEnds.every(([counted, pixels]) => counted === pixels)).toBe(true);
    // A shard's share of the samples, from sample 4 to 9: 5 samples when all are back.
    const share = new CompletedSamples(planAccumulation(130, 70, 4, 9));
    for (const tile of planAccumulation(130, 70, 4, 9)) share.add(tile);
    expect(share.samplesEveryPixelHas).toBe(5);
    expect(new CompletedSamples(planTiles(10, 10)).samplesEveryPixelHas).toBe(0);
  });

  it('cuts accumulation into whole-frame rounds of tiles that hold every pixel of their rectangle', () => {
    const tiles = planAccumulation(130, 70, 1, 4);
    expect(tiles.every((tile) => sampleCount(tile) === (tile.x1 - tile.x0) * (tile.y1 - tile.y0))).toBe(true);
    expect(new Set(tiles.map((tile) => `${tile.firstSample}-${tile.endSample}`))).toEqual(new Set(['1-2', '2-4']));
    expect(planTiles(130, 70).some(isPathTile as (tile: Tile) => boolean)).toBe(false);
  });
});

describe('the path accumulator', () => {
  const width = 70;
  const height = 45;
  const spp = 12;

  it('shows each pixel\'s mean (the kernel has exposed every sample), encoded to sRGB and rounded to 8 bits, whatever exposure the scene has', () => {
    // The scene's exposure only travels with the accumulator (for merges); it must not scale again.
    const { bytes } = accumulate(width, height, planPathTiles(width, height, spp), 1.6);
    let wrong = 0;
    let clipped = 0;
    for (let y = 0; y < height; y++) {
      for (let x = 0; x < width; x++) {
        const mean = [0, 0, 0];
        for (let s = 0; s < spp; s++) sampleColour(x, y, s).forEach((c, k) => (mean[k] += c / spp));
        for (let k = 0; k < 3; k++) {
          const exposed = Math.min(1, mean[k]);
          if (exposed === 1) clipped++;
          if (bytes[(y * width + x) * 3 + k] !== Math.round(linearToSrgb(exposed) * 255)) wrong++;
        }
      }
    }
    expect(wrong).toBe(0);
    // The made-up samples reach past 1 sometimes, so clamping is exercised too.
    expect(clipped).toBeGreaterThan(0);
  });

  it('gives the same bytes whatever the order of the tiles and however the samples are split', () => {
    const plan = planPathTiles(width, height, spp);
    const inOrder = accumulate(width, height, plan).bytes;
    expect(accumulate(width, height, shuffled(plan, 12345)).bytes).toEqual(inOrder);
    expect(accumulate(width, height, [...plan].reverse()).bytes).toEqual(inOrder);
    // All samples in one accumulation round of 12, or cut at 5: the sums are exact.
    const oneRange: PathTile[] = [{ pass: ACCUMULATE_PASS, x0: 0, y0: 0, x1: width, y1: height, firstSample: 0, endSample: spp }];
    expect(accumulate(width, height, oneRange).bytes).toEqual(inOrder);
    const split = [...planAccumulation(width, height, 5, spp), ...planAccumulation(width, height, 0, 5)];
    expect(accumulate(width, height, split).bytes).toEqual(inOrder);
  });

  it('writes a tile\'s pixels\' running means for painting, in the tile\'s order', () => {
    const accumulator = new PathAccumulator(width, height, 1);
    const plan = planPathTiles(width, height, 4);
    const last = plan.at(-1)!;
    const image = new Uint8Array(width * height * 3);
    for (const tile of plan.slice(0, -1)) accumulator.add(tile, syntheticSums(tile));
    const painted = new Uint8Array(sampleCount(last) * 3);
    accumulator.add(last, syntheticSums(last), painted);
    accumulator.writeImage(image);
    let i = 0;
    let wrong = 0;
    forEachSample(last, (x, y) => {
      for (let k = 0; k < 3; k++) if (painted[i * 3 + k] !== image[(y * width + x) * 3 + k]) wrong++;
      i++;
    });
    expect(wrong).toBe(0);
  });

  it('counts the samples every pixel has', () => {
    const plan = planPathTiles(width, height, spp);
    const accumulator = new PathAccumulator(width, height, 1);
    const firstPasses = plan.filter((tile) => tile.pass < PASS_SIZES.length);
    for (const tile of firstPasses.slice(0, -1)) accumulator.add(tile, syntheticSums(tile));
    expect(fewestSamples(accumulator)).toBe(0);
    accumulator.add(firstPasses.at(-1)!, syntheticSums(firstPasses.at(-1)!));
    expect(fewestSamples(accumulator)).toBe(1);
    const rounds = plan.slice(firstPasses.length);
    const [firstRound] = accumulationRounds(1, spp);
    for (const tile of rounds.filter((t) => t.firstSample === firstRound[0])) accumulator.add(tile, syntheticSums(tile));
    expect(fewestSamples(accumulator)).toBe(firstRound[1]);
    for (const tile of rounds.filter((t) => t.firstSample !== firstRound[0])) accumulator.add(tile, syntheticSums(tile));
    expect(fewestSamples(accumulator)).toBe(spp);
  });

  it('estimates the noise as the mean relative standard error of the pixels\' mean luminance, leaving out dark pixels', () => {
    const { accumulator } = accumulate(width, height, planPathTiles(width, height, spp));
    // Worked out directly, in two passes over each pixel's samples.
    let total = 0;
    let counted = 0;
    for (let y = 0; y < height; y++) {
      for (let x = 0; x < width; x++) {
        const values = Array.from({ length: spp }, (_, s) => luminance(sampleColour(x, y, s)));
        const mean = values.reduce((a, b) => a + b, 0) / spp;
        if (mean < 1 / 255) continue;
        const variance = values.reduce((a, v) => a + (v - mean) ** 2, 0) / (spp - 1);
        total += Math.sqrt(variance / spp) / mean;
        counted++;
      }
    }
    expect(counted).toBeGreaterThan(width * height * 0.9);
    expect(accumulator.noise()).toBeCloseTo(total / counted, 10);
    // With one sample a pixel has no variance; a black frame has no relative error at all.
    expect(accumulate(width, height, planPathTiles(width, height, 1)).accumulator.noise()).toBeNull();
    const black = new PathAccumulator(4, 4, 1);
    black.add({ pass: ACCUMULATE_PASS, x0: 0, y0: 0, x1: 4, y1: 4, firstSample: 0, endSample: 8 }, new Float64Array(16 * PATH_SUM_FIELDS));
    expect(black.noise()).toBeNull();
    // Four times the samples halve it (about: the made-up samples are independent).
    const more = accumulate(width, height, planPathTiles(width, height, spp * 4)).accumulator.noise()!;
    expect(more / accumulator.noise()!).toBeGreaterThan(0.4);
    expect(more / accumulator.noise()!).toBeLessThan(0.6);
  });

  it('adds a whole frame of sums, as a shard\'s part holds them, to the same bytes', () => {
    const whole = accumulate(width, height, planPathTiles(width, height, spp)).bytes;
    const frame = (first: number, end: number) => {
      const part = new PathAccumulator(width, height, 1);
      for (const tile of planAccumulation(width, height, first, end)) part.add(tile, syntheticSums(tile));
      return part.sums;
    };
    const merged = new PathAccumulator(width, height, 1);
    merged.addFrame(frame(7, spp), spp - 7);
    merged.addFrame(frame(0, 7), 7);
    const bytes = new Uint8Array(width * height * 3);
    merged.writeImage(bytes);
    expect(bytes).toEqual(whole);
    expect(() => merged.addFrame(new Float64Array(3), 1)).toThrow(/has 12600 sums, not 3/);
  });
});

/** A worker that answers path tiles with made-up sums, after a delay of its own (so answers cross). */
class SyntheticPathWorker implements TracePort {
  readonly tiles: Tile[] = [];
  private onMessage: (message: FromWorker) => void = () => {};
  constructor(private readonly delayMs: (job: number) => number) {}

  post(message: ToWorker): void {
    if (message.type !== 'tile') return;
    const tile = message.tile;
    this.tiles.push(tile);
    if (!isPathTile(tile)) throw new Error('a path render sent a tile without a sample range');
    const sums = syntheticSums(tile);
    const ids = new Int32Array(tile.firstSample === 0 ? sampleCount(tile) : 0).fill(7);
    const report = { rays: { camera: sampleCount(tile), shadow: 0, reflected: 0, transmitted: 0 }, engine: 'js' as const, msTrace: 0 };
    setTimeout(() => this.onMessage({ type: 'path-tile-done', renderId: message.renderId, jobId: message.jobId, sums, ids, report }), this.delayMs(message.jobId));
  }

  listen(onMessage: (message: FromWorker) => void): void {
    this.onMessage = onMessage;
  }

  terminate(): void {}
}

describe('a tile pool rendering a path traced frame', () => {
  const width = 90;
  const height = 70;
  const spp = 9;
    // Only a header: the made-up workers read no scene, the pool only its sampling.
  const scene = { buffer: new ArrayBuffer(HEADER_FIELDS * 8), byteOffset: 0, byteLength: HEADER_FIELDS * 8 };

  async function render(workers: number, delayMs: (job: number) => number) {
    const ports: SyntheticPathWorker[] = [];
    const pool = new TilePool(() => {
      const port = new SyntheticPathWorker(delayMs);
      ports.push(port);
      return port;
    }, workers);
    const accumulator = new PathAccumulator(width, height, 1);
    const plan = planPathTiles(width, height, spp);
    let idsOfFirstSamples = 0;
    let idsOfLaterSamples = 0;
    try {
      await pool.render(
        scene,
        {
          onTile: () => {
            throw new Error('a path render gave a tile of bytes');
          },
          onPathTile: (tile, sums, _report, ids) => {
            accumulator.add(tile, sums);
            if (tile.firstSample === 0) idsOfFirstSamples += ids.length;
            else idsOfLaterSamples += ids.length;
          },
        },
        plan,
      ).done;
    } finally {
      pool.close();
    }
    const bytes = new Uint8Array(width * height * 3);
    accumulator.writeImage(bytes);
    return { bytes, accumulator, ports, idsOfFirstSamples, idsOfLaterSamples };
  }

  it('gives the same bytes on 1 and 3 workers, answers crossing, and sends ids with the first sample only', async () => {
    const one = await render(1, () => 0);
    const three = await render(3, (job) => (job * 7919) % 5);
    expect(three.bytes).toEqual(one.bytes);
    expect(fewestSamples(three.accumulator)).toBe(spp);
    expect(three.ports.every((port) => port.tiles.length > 0)).toBe(true);
    expect(one.idsOfFirstSamples).toBe(width * height);
    expect(one.idsOfLaterSamples).toBe(0);
    expect(accumulate(width, height, planPathTiles(width, height, spp)).bytes).toEqual(one.bytes);
  });

  it('fails a render whose path tiles have nowhere to go', async () => {
    const pool = new TilePool(() => new SyntheticPathWorker(() => 0), 1);
    try {
      await expect(pool.render(scene, { onTile: () => {} }, planPathTiles(8, 8, 2)).done).rejects.toThrow(/cannot take its sums/);
    } finally {
      pool.close();
    }
  });
});
