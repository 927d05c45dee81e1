/**
 * Run by tests/unit/allocation.test.ts in a child process whose young generation is tiny
 * (`--max-semi-space-size=1`), so that even one small object per ray would set off collections
 * by the hundred: traces a tile 10 and then 100 times with the engine named on the command line,
 * colours and item ids as the trace workers ask for them, counting garbage collections, and
 * prints one JSON line.
 */

import { PerformanceObserver } from 'node:perf_hooks';
import { icosphere, terrain } from '../../src/meshes/generate.ts';
import { REFINE_PASS, SAMPLE_BYTES, createTileTracer, drawnItemCount, packScene, sampleCount, type Tile, type TraceEngine } from '../../src/tracer/index.ts';
import { meshScene } from './mesh-scenes.ts';
import { asPathScene } from './path-scenes.ts';
import { PATH_SUM_FIELDS } from '../../src/tracer/layout.ts';

const engine = process.argv[2] as TraceEngine;
/** `adaptive`: trace a tile of the adaptive refine pass (2×2 jittered rays where edges are) instead. */
const adaptive = process.argv[3] === 'adaptive';
/** `path`: trace path tiles (one sample of each of the tile's pixels a time) of the scene switched to the path integrator. */
const paths = process.argv[3] === 'path';

const texture = { width: 4, height: 4, rgba: new Uint8Array(64).map((_, i) => (i % 4 === 3 ? (i % 8 === 3 ? 0 : 255) : i * 16)) };
/**
 * Every shape, texture holes, noise, checkerboard, a point light and a disc light, portals,
 * reflection, transparency and refraction; the last two spheres are made meshes (smooth with a
 * holed texture by texture coordinates, and flat with a checkerboard).
 */
const SCENE = `global {\n width 64\n height 64\n max_reflect 4\n${adaptive ? ' highdef 2\n sampling adaptive\n' : ''}}\neye {\n coords -100 0 0\n}\n` +
  'light {\n coords -50 30 40\n}\nlight {\n coords -50 -30 40\n color 8080FF\n size 10\n samples 4\n}\n' +
  'item {\n type sphere\n radius 20\n reflect 50\n checkerboard 20\n}\n' +
  'item {\n type cylinder\n radius 5\n coords 10 30 0\n opacity 50\n pnoise 2\n pnoise_octave 3\n}\n' +
  'item {\n type sphere\n radius 8\n coords -20 -10 10\n opacity 10\n refract_index 1.5\n}\n' +
  'item {\n type cone\n radius 0.1\n coords 10 -30 0\n limits 0 0 0 0 -20 20\n}\n' +
  'item {\n type plane\n coords 0 0 -20\n tex t.png\n tex_rep 1\n}\n' +
  'item {\n type portal\n coords 30 0 0\n rot 0 90 0\n radius 15\n portal_id 1\n}\n' +
  'item {\n type portal\n coords 0 0 40\n rot 0 180 0\n radius 15\n portal_id 1\n}\n' +
  'item {\n type sphere\n coords 10 0 -15\n rot 0 0 30\n tex t.png\n tex_rep 1\n opacity 70\n}\n' +
  'item {\n type sphere\n coords 0 -20 20\n checkerboard 10\n reflect 30\n}\n';

let collections = 0;
const observer = new PerformanceObserver((list) => {
  collections += list.getEntries().length;
});
observer.observe({ entryTypes: ['gc'] });

/** Collections while `work` runs (their entries arrive a moment later). */
async function collectionsDuring(work: () => void): Promise<number> {
  await new Promise((resolve) => setTimeout(resolve, 20));
  const before = collections;
  work();
  await new Promise((resolve) => setTimeout(resolve, 50));
  return collections - before;
}

const meshes = [terrain(12, { size: 40, height: 4 }), icosphere(2, 8)];
const packed = packScene(meshScene(SCENE, meshes, [{ mesh: 0, smooth: true }, { mesh: 1 }], new Map([['t.png', texture]]), 2));
if (paths) {
  // Every item diffuse, glossy (the reflective ones), see-through or glass as its keys say, and
  // the sky, both lights and the first sphere emitting; a thin lens.
  const albedo = [0.6, 0.5, 0.4] as const;
  asPathScene(packed, {
    sky: [0.2, 0.3, 0.4],
    lensRadius: 1,
    focusDistance: 100,
    items: Array.from({ length: drawnItemCount(packed) }, (_, i) => ({ albedo, albedo2: [0.1, 0.2, 0.3] as const, roughness: i === 0 ? 0.2 : 0, emission: i === 0 || i === 8 ? ([2, 2, 2] as const) : undefined })),
    lights: [[1000, 1000, 1000], [500, 500, 800]],
  });
}
const tracer = createTileTracer(packed, engine);
const tile: Tile = { pass: adaptive || paths ? REFINE_PASS : 5, x0: 0, y0: 0, x1: 64, y1: 64 };
const out = new Uint8Array(sampleCount(tile) * SAMPLE_BYTES);
const ids = new Int32Array(sampleCount(tile));
const sums = new Float64Array(sampleCount(tile) * PATH_SUM_FIELDS);
let sample = 0;
const trace = (times: number) => () => {
  for (let i = 0; i < times; i++) {
    if (paths) {
      tracer.tracePathTile(tile, sample, sample + 1, sums, ids);
      sample++;
    } else {
      tracer.traceTile(tile, out, ids);
    }
  }
};
trace(20)(); // warm up: let the optimising compiler settle
const before = tracer.rayCounts();
const few = await collectionsDuring(trace(10));
const many = await collectionsDuring(trace(100));
const after = tracer.rayCounts();
observer.disconnect();
console.log(
  JSON.stringify({
    few,
    many,
    camera: after.camera - before.camera,
    secondary: after.shadow + after.reflected + after.transmitted - (before.shadow + before.reflected + before.transmitted),
  }),
);
