/**
 * Which tracer traces tiles: one of the kernel's three builds (`kernel/`, all from the one
 * AssemblyScript source, the only code that intersects, shades and integrates): `simd`, `scalar`
 * WebAssembly where SIMD is missing, and `js`, wasm2js's JavaScript of it, where WebAssembly may
 * not be compiled. All give the same bytes.
 */

import type { Scene } from '../../scene-lang/index.ts';
import {
  KERNEL_ENGINES,
  KernelTileRenderer,
  fastestKernelEngine,
  isWasmEngine,
  kernelEngineAvailable,
  packSharedScene,
  repackSharedScene,
  sharedScenesAvailable,
  type KernelEngine,
} from './kernel.ts';
import { packScene } from '../pack/pack.ts';
import { repackScene, type PackedRevision } from '../pack/repack.ts';
import type { PackedScene } from '../pack/packed-scene.ts';
import type { TileTracer } from '../tile-tracer.ts';

/** The engines a user may choose (the CLI's `--engine`, the page's `?engine=`), fastest first. */
export const TRACE_ENGINES = KERNEL_ENGINES;
export type TraceEngine = KernelEngine;

/** Whether `name` is one of `TRACE_ENGINES`. */
export function isTraceEngine(name: string): name is KernelEngine {
  return (TRACE_ENGINES as readonly string[]).includes(name);
}

/** Whether this thread's scenes can be shared: asked once. */
let shared: boolean | null = null;

/** The fastest engine this thread runs: `simd` where SIMD WebAssembly compiles, else `scalar`, else `js`. */
export function defaultEngine(): KernelEngine {
  return fastestKernelEngine();
}

/** Whether this thread can run `engine`. */
export function engineAvailable(engine: TraceEngine): boolean {
  return kernelEngineAvailable(engine);
}

/** A tile tracer for `packed`; reuse it for every tile of a render. */
export function createTileTracer(packed: PackedScene, engine: TraceEngine = defaultEngine()): TileTracer {
  return new KernelTileRenderer(packed, engine);
}

/**
 * Packs a scene for a pool of workers: into shared memory where this host has it (Node, or a
 * cross-origin isolated page) and this thread's engine is WebAssembly, so that every worker reads
 * the one copy; else into a buffer that each worker receives a copy of. (A `js` worker handed a
 * shared scene copies it into a memory of its own.)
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
  return (shared ??= isWasmEngine(defaultEngine()) && sharedScenesAvailable());
}
