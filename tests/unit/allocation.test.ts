/**
 * Per-ray code allocates nothing: tracing ten times as many rays must not cause more garbage
 * collections. (A tracer that allocated even one small object per ray would make millions.)
 */

import { PerformanceObserver } from 'node:perf_hooks';
import { describe, expect, it } from 'vitest';
import { SAMPLE_BYTES, TileRenderer, sampleCount, type Tile } from '../../src/tracer/index.ts';
import { buildClean } from '../support/scenes.ts';

const texture = { width: 4, height: 4, rgba: new Uint8Array(64).map((_, i) => (i % 4 === 3 ? (i % 8 === 3 ? 0 : 255) : i * 16)) };
const SCENE = `global {\n width 64\n height 64\n max_reflect 4\n}\neye {\n coords -100 0 0\n}\n` +
  'light {\n coords -50 30 40\n}\nlight {\n coords -50 -30 40\n color 8080FF\n}\n' +
  'item {\n type sphere\n radius 20\n reflect 50\n checkerboard 20\n}\n' +
  'item {\n type cylinder\n radius 5\n coords 10 30 0\n opacity 50\n pnoise 2\n pnoise_octave 3\n}\n' +
  'item {\n type cone\n radius 0.1\n coords 10 -30 0\n limits 0 0 0 0 -20 20\n}\n' +
  'item {\n type plane\n coords 0 0 -20\n tex t.png\n tex_rep 1\n}\n' +
  'item {\n type portal\n coords 30 0 0\n rot 0 90 0\n radius 15\n portal_id 1\n}\n' +
  'item {\n type portal\n coords 0 0 40\n rot 0 180 0\n radius 15\n portal_id 1\n}\n';

function countCollections(work: () => void): Promise<number> {
  return new Promise((resolve) => {
    let collections = 0;
    const observer = new PerformanceObserver((list) => {
      collections += list.getEntries().length;
    });
    observer.observe({ entryTypes: ['gc'] });
    work();
    // GC entries are delivered asynchronously; give them a moment to arrive.
    setTimeout(() => {
      observer.disconnect();
      resolve(collections);
    }, 50);
  });
}

describe('per-ray allocation', () => {
  it('does not grow garbage with the number of rays traced', async () => {
    const { packed } = buildClean(SCENE, new Map([['t.png', texture]]));
    const renderer = new TileRenderer(packed);
    const tile: Tile = { pass: 5, x0: 0, y0: 0, x1: 64, y1: 64 };
    const out = new Uint8Array(sampleCount(tile) * SAMPLE_BYTES);
    const trace = (times: number) => () => {
      for (let i = 0; i < times; i++) renderer.traceTile(tile, out);
    };
    trace(20)(); // warm up: let the optimising compiler settle
    const raysBefore = renderer.tracer.rays.camera;
    const few = await countCollections(trace(10));
    const many = await countCollections(trace(100));
    const rays = renderer.tracer.rays;
    const traced = rays.camera - raysBefore;
    expect(traced).toBe(110 * sampleCount(tile));
    expect(rays.shadow + rays.reflected + rays.transmitted).toBeGreaterThan(traced);
    // 100 tiles is ~300 000 camera rays and over a million in all; allow the odd collection from
    // the per-tile closure, never one that scales with the rays.
    expect(many).toBeLessThanOrEqual(few + 2);
  });
});
