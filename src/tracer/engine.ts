/**
 * Which tracer traces tiles: the WebAssembly kernel (`kernel/`), the only code that intersects,
 * shades and integrates.
 */

import type { Scene } from '../scene-lang/index.ts';
import { KernelTileRenderer, packSharedScene, repackSharedScene, sharedScenesAvailable } from './kernel/kernel.ts';
import { packScene, repackScene, type PackedRevision } from './pack.ts';
import type { PackedScene } from './packed-scene.ts';
import type { TileTracer } from './tile-tracer.ts';

/** The engines a tile can be traced by. */
export type TraceEngine = 'kernel';

/** Whether this thread's scenes can be shared: asked once. */
let shared: boolean | null = null;

/** The engine tiles are traced by here. */
export function defaultEngine(): TraceEngine {
  return 'kernel';
}

/** A tile tracer for `packed`; reuse it for every tile of a render. */
export function createTileTracer(packed: PackedScene, engine: TraceEngine = defaultEngine()): TileTracer {
  switch (engine) {
    case 'kernel':
      return new KernelTileRenderer(packed);
  }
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
  return (shared ??= sharedScenesAvailable());
}
