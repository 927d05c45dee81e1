/**
 * Which tracer traces tiles: the WebAssembly kernel (`kernel/`), or the JavaScript tracer
 * (`tracer.ts`, `render-tile.ts`) that it is held against and that stands in where WebAssembly
 * cannot run (a page whose policy forbids compiling it). Both give the same bytes.
 */

import type { Scene } from '../scene-lang/index.ts';
import { KernelTileRenderer, kernelAvailable, packSharedScene, repackSharedScene, sharedScenesAvailable, type TileTracer } from './kernel/kernel.ts';
import { packScene, repackScene, type PackedRevision } from './pack.ts';
import type { PackedScene } from './packed-scene.ts';
import { TileRenderer } from './render-tile.ts';

export type TraceEngine = 'kernel' | 'javascript';

/** Whether this thread can run the kernel, and whether its scenes can be shared: asked once. */
let available: boolean | null = null;
let shared: boolean | null = null;

/** The kernel where this thread can run it, else the JavaScript tracer. */
export function defaultEngine(): TraceEngine {
  available ??= kernelAvailable();
  return available ? 'kernel' : 'javascript';
}

/** A tile tracer for `packed`; reuse it for every tile of a render. */
export function createTileTracer(packed: PackedScene, engine: TraceEngine = defaultEngine()): TileTracer {
  return engine === 'kernel' ? new KernelTileRenderer(packed) : new TileRenderer(packed);
}

/**
 * Packs a scene for a pool of workers: into shared memory where this host has it (Node, or a
 * cross-origin isolated page), so that every worker reads the one copy; else into a buffer that
 * each worker receives a copy of.
 */
export function packForWorkers(scene: Scene): PackedScene {
  return sharesScenes() ? packSharedScene(scene) : packScene(scene);
}

/**
 * Packs `scene` for a pool of workers as `packForWorkers` does, from the packing of an earlier
 * revision (which `packForWorkers` or this made): after a small edit it copies that packing and
 * rewrites only what changed (see `repackScene`), which is the same bytes, sooner.
 */
export function repackForWorkers(previous: PackedRevision, scene: Scene): PackedScene {
  return sharesScenes() ? repackSharedScene(previous, scene) : repackScene(previous, scene);
}

function sharesScenes(): boolean {
  return (shared ??= sharedScenesAvailable() && defaultEngine() === 'kernel');
}
