/**
 * The scenes and helpers the kernel's tests share (`kernel.test.ts`: its tiles against its probes
 * and its plain loop; `engines.test.ts`: its three builds against each other): small scenes made
 * to reach the kernel's edges, and tracing the first passes of a scene tile by tile.
 */

import { icosphere, terrain, torusKnot } from '../../src/meshes/generate.ts';
import { SAMPLING_STRATEGIES } from '../../src/scene-lang/index.ts';
import { SAMPLE_BYTES, createTileTracer, planTiles, refinesEdges, sampleBufferSize, sampleCount, type PackedScene, type TraceEngine } from '../../src/tracer/index.ts';
import { meshTestScenes } from './mesh-scenes.ts';

/**
 * The bytes and item ids of every tile of the first `passes` passes (the adaptive refine pass
 * being the seventh), one after another, and the rays they took (`engine`: the fastest this thread runs, by default).
 */
export function traceCoarsePasses(packed: PackedScene, engine: TraceEngine | undefined, passes: number) {
  const { width, height } = sampleBufferSize(packed);
  const tracer = createTileTracer(packed, engine);
  const tiles = planTiles(width, height, refinesEdges(packed)).filter((tile) => tile.pass < passes);
  const samples = tiles.reduce((sum, tile) => sum + sampleCount(tile), 0);
  const bytes = new Uint8Array(samples * SAMPLE_BYTES);
  const ids = new Int32Array(samples);
  let at = 0;
  for (const tile of tiles) {
    const count = sampleCount(tile);
    tracer.traceTile(tile, bytes.subarray(at * SAMPLE_BYTES, (at + count) * SAMPLE_BYTES), ids.subarray(at, at + count));
    at += count;
  }
  return { tiles, bytes, ids, rays: tracer.rayCounts() };
}

/** How many bytes differ between `a` and `b` (a difference in length counting as that many). */
export function differingBytes(a: Uint8Array, b: Uint8Array): number {
  let differing = 0;
  for (let i = 0; i < a.length; i++) if (a[i] !== b[i]) differing++;
  return differing + Math.abs(a.length - b.length);
}

/** A small scene of edges for the sampling strategies: a checkered ball, thin posts, a checker floor. */
export const samplingScene = (sampling: string, highdef: string, threshold = '') =>
  `global {\n width 40\n height 30\n distscreen 60\n highdef ${highdef}\n sampling ${sampling}\n${threshold ? ` sampling_threshold ${threshold}\n` : ''}}\n` +
  'eye {\n coords -100 0 10\n}\nlight {\n coords -60 40 60\n}\n' +
  'item {\n type sphere\n radius 22\n checkerboard 9\n color FF2000\n reflect 30\n}\n' +
  'item {\n type cylinder\n coords -40 12 0\n radius 0.6\n color 20E040\n}\n' +
  'item {\n type plane\n coords 0 0 -20\n checkerboard 4\n color F0F0F0\n}\n';

/** The sampling strategies at draft, plain and supersampled `highdef` (and corner's `highdef u n`). */
export const SAMPLING_CASES = SAMPLING_STRATEGIES.flatMap((sampling) =>
  ['0.5', '1', '3', ...(sampling === 'corner' ? ['2 3'] : [])].map((highdef) => [sampling, highdef] as const),
);

/**
 * Coincident floors, cylinders and spheres (ties, inside a pair and between a pair and an
 * unpaired item), a cylinder parallel to the centre camera ray (the linear case) paired with one
 * that the ray hits, seen through transparent items and in mirrors.
 */
export const PAIRED_SCENE =
  'global {\n width 64\n height 48\n max_reflect 4\n}\neye {\n coords -100 0 0\n}\nlight {\n coords -50 30 40\n}\n' +
  'item {\n type plane\n coords 0 0 -20\n color ff0000\n reflect 30\n}\n' +
  'item {\n type plane\n coords 0 0 -20\n color 00ff00\n}\n' +
  'item {\n type plane\n coords 0 0 -20\n color 0000ff\n}\n' +
  'item {\n type plane\n coords 0 0 40\n opacity 50\n}\n' +
  'item {\n type cylinder\n radius 3\n coords 0 20 0\n rot 0 90 0\n opacity 60\n}\n' +
  'item {\n type cylinder\n radius 5\n coords 30 0 0\n color ff00ff\n}\n' +
  'item {\n type cylinder\n radius 5\n coords 30 0 0\n color 00ffff\n}\n' +
  'item {\n type cylinder\n radius 4\n coords 50 -20 0\n rot 20 0 0\n reflect 50\n}\n' +
  'item {\n type cylinder\n radius 2\n coords 60 0 0\n limits 0 0 0 0 -5 5\n}\n' +
  'item {\n type sphere\n radius 10\n coords 40 -10 5\n reflect 40\n}\n' +
  'item {\n type sphere\n radius 10\n coords 40 -10 5\n color 00ff00\n}\n' +
  'item {\n type sphere\n radius 6\n coords 20 15 -10\n opacity 50\n}\n' +
  'item {\n type sphere\n radius 4\n coords 60 20 -12\n}\n' +
  'item {\n type sphere\n radius 4\n coords 60 -25 8\n reflect 60\n}\n';

/**
 * The optics at their edges: a glass ball inside water and one crossing its surface (nested and
 * overlapping media), a slab of two planes, a camera under water (it starts inside a medium no
 * ray entered), total internal reflection, a refracting mirror ball (three rays per hit) deep
 * enough to reach the ray-tree limit, a holed texture on glass, and a disc light beside a point
 * light with random rays.
 */
export const OPTICS_SCENES = {
  media:
    'global {\n width 64\n height 48\n max_reflect 8\n}\neye {\n coords -120 0 40\n rot 0 20 0\n}\nlight {\n coords -50 30 80\n size 20\n samples 5\n}\nlight {\n coords 0 -60 60\n}\n' +
    'item {\n type plane\n opacity 10\n color 3080c0\n refract_index 1.33\n limits -60 60 -60 60 0 0\n}\n' +
    'item {\n type sphere\n coords 10 -10 -15\n radius 12\n opacity 5\n refract_index 1.5\n}\n' +
    'item {\n type sphere\n coords 0 25 0\n radius 12\n opacity 0\n refract_index 1.6\n reflect 20\n}\n' +
    'item {\n type plane\n coords 0 0 -40\n checkerboard 10\n}\n' +
    'item {\n type plane\n coords 60 0 0\n rot 0 -80 0\n opacity 0\n refract_index 1.5\n}\n' +
    'item {\n type plane\n coords 70 0 0\n rot 0 100 0\n opacity 0\n refract_index 1.5\n}\n' +
    'item {\n type sphere\n coords 40 -30 10\n radius 8\n opacity 30\n refract_index 1.5\n tex t.png\n tex_rep 1\n}\n',
  underWater:
    'global {\n width 48\n height 48\n max_reflect 5\n highdef 1 2\n}\neye {\n coords 0 0 -30\n rot 0 -50 0\n}\nlight {\n coords 0 0 80\n size 30\n samples 3\n}\n' +
    'item {\n type plane\n opacity 0\n refract_index 1.33\n}\n' +
    'item {\n type plane\n coords 0 0 -80\n checkerboard 15\n}\nitem {\n type sphere\n coords 60 0 40\n radius 20\n color ff8000\n}\n',
  deepTree:
    'global {\n width 24\n height 24\n max_reflect 14\n}\neye {\n coords -60 0 0\n}\n' +
    'item {\n type sphere\n radius 20\n opacity 0\n reflect 30\n refract_index 1.5\n}\n' +
    'item {\n type sphere\n radius 8\n opacity 0\n refract_index 2\n}\nitem {\n type plane\n coords 0 0 -30\n checkerboard 8\n reflect 50\n}\n',
};

/** The texture `OPTICS_SCENES` name as t.png: colours, a hole and half-transparent texels. */
export const OPTICS_TEXTURE = { width: 4, height: 4, rgba: new Uint8Array(64).map((_, i) => (i % 4 === 3 ? (i % 8 === 3 ? 0 : 128) : i * 16)) };

/** The meshes of `meshEdgeScenes`, made by `generate` (this tree's generators, or an older tree's for `edge-digests.ts`). */
export const meshEdgeMeshes = (generate: { torusKnot: typeof torusKnot; terrain: typeof terrain; icosphere: typeof icosphere }) => ({
  knot: generate.torusKnot({ radius: 8, tube: 2.5, tubularSegments: 96, radialSegments: 12 }),
  terrain: generate.terrain(30, { size: 60, height: 4 }),
  sphere: generate.icosphere(3, 9),
});

/** Mesh scenes at their edges: a torus knot, a terrain, a sphere, and a group drawing one mesh twice. */
export const meshEdgeScenes = () => meshTestScenes(meshEdgeMeshes({ torusKnot, terrain, icosphere }));
