/**
 * SHA-256 digests of what the kernel traces for the edge scenes of `kernel-cases.ts` (paired
 * ties, optics, mesh edges, sampling cases): every tile of every pass, the samples' bytes and
 * their item ids (i32, little-endian), tile after tile in plan order. `edge-digests.json` holds
 * them as they were at d4e19e2, where the hand-written JavaScript tracer and the kernel agreed on
 * them byte for byte; `tests/unit/edge-digests.test.ts` holds this tree's simd build to them.
 *
 * The tracer's modules come as a parameter, so the same cases can be traced by another tree's
 * (`scripts/edge-digests.ts`, run from that tree): the scene texts are this file's in both, and
 * each tree compiles and packs them itself (the packing may differ between trees; the traced
 * samples and ids may not).
 */

import { createHash } from 'node:crypto';
import { SAMPLING_STRATEGIES } from '../../src/scene-lang/index.ts';
import { OPTICS_SCENES, OPTICS_TEXTURE, PAIRED_SCENE, SAMPLING_CASES, meshEdgeMeshes, samplingScene } from './kernel-cases.ts';

/** The file of frozen digests beside this one. */
export const EDGE_DIGESTS_FILE = new URL('./edge-digests.json', import.meta.url);

/** What the cases need of a tree (its src/ modules), typed loosely: an older tree's types differ. */
export interface TracerModules {
  buildSceneWith(text: string, textures?: ReadonlyMap<string, unknown>, meshes?: ReadonlyMap<string, unknown>): { scene: unknown };
  packScene(scene: unknown, options?: { hierarchy?: boolean }): unknown;
  createTileTracer(packed: unknown, engine?: string): { traceTile(tile: unknown, out: Uint8Array, ids?: Int32Array): void };
  planTiles(width: number, height: number, refine?: boolean): unknown[];
  refinesEdges(packed: unknown): boolean;
  sampleBufferSize(packed: unknown): { width: number; height: number };
  sampleCount(tile: unknown): number;
  SAMPLE_BYTES: number;
  torusKnot: (...args: never[]) => unknown;
  terrain: (...args: never[]) => unknown;
  icosphere: (...args: never[]) => unknown;
  meshTestScenes(make: unknown): Record<string, () => unknown>;
}

/** Digests of one case. */
export interface EdgeDigest {
  readonly samples: string;
  readonly ids: string;
}

/** Each edge case by name, as a packed scene made by `modules`. */
export function edgeCases(modules: TracerModules): Record<string, () => unknown> {
  const built = (text: string, textures?: ReadonlyMap<string, unknown>) => {
    const scene = modules.buildSceneWith(text, textures).scene;
    if (!scene) throw new Error(`an edge scene has errors:\n${text}`);
    return scene;
  };
  const cases: Record<string, () => unknown> = {};
  for (const hierarchy of [true, false]) cases[`paired, hierarchy ${hierarchy}`] = () => modules.packScene(built(PAIRED_SCENE), { hierarchy });
  for (const [name, text] of Object.entries(OPTICS_SCENES)) cases[`optics ${name}`] = () => modules.packScene(built(text, new Map([['t.png', OPTICS_TEXTURE]])));
  const meshes = modules.meshTestScenes(meshEdgeMeshes(modules as never));
  for (const [name, make] of Object.entries(meshes)) cases[`mesh ${name}`] = () => modules.packScene(make());
  for (const [sampling, highdef] of SAMPLING_CASES) cases[`sampling ${sampling}, highdef ${highdef}`] = () => modules.packScene(built(samplingScene(sampling, highdef)));
  for (const threshold of ['0', '5', '40', '255']) cases[`sampling adaptive, highdef 4, threshold ${threshold}`] = () => modules.packScene(built(samplingScene('adaptive', '4', threshold)));
  // The strategies the sampling cases cover, so that a strategy added later is noticed here.
  if (!SAMPLING_STRATEGIES.every((sampling) => SAMPLING_CASES.some(([s]) => s === sampling))) throw new Error('a sampling strategy has no edge case');
  return cases;
}

/** The digests of every tile of every pass of `packed`, traced by `engine` of `modules`. */
export function edgeDigest(modules: TracerModules, packed: unknown, engine: string): EdgeDigest {
  const { width, height } = modules.sampleBufferSize(packed);
  const tracer = modules.createTileTracer(packed, engine);
  const samples = createHash('sha256');
  const ids = createHash('sha256');
  for (const tile of modules.planTiles(width, height, modules.refinesEdges(packed))) {
    const count = modules.sampleCount(tile);
    const bytes = new Uint8Array(count * modules.SAMPLE_BYTES);
    const tileIds = new Int32Array(count);
    tracer.traceTile(tile, bytes, tileIds);
    samples.update(bytes);
    const view = new DataView(new ArrayBuffer(count * 4));
    tileIds.forEach((id, i) => view.setInt32(i * 4, id, true));
    ids.update(new Uint8Array(view.buffer));
  }
  return { samples: samples.digest('hex'), ids: ids.digest('hex') };
}
