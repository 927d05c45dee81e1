/**
 * The host side of the tracing kernel (`assembly/`) in its three builds (`TraceEngine`):
 * compiling or instantiating it once per scene, placing a scene in its linear memory, and tracing
 * tiles through it. The same code runs in a browser worker, a Node worker thread and a unit test,
 * and hosts all three builds: the JavaScript one (wasm2js's) takes the very imports of the
 * WebAssembly ones, with a plain object standing for the memory (see `KernelMemory`).
 *
 * A kernel's memory holds, from address `SCENE_AT`, the packed scene, and after it the instance's
 * private area: its scratch (the BVH walk's stack, a last blocker per light) and the bytes of the
 * tile being traced or of the probe's ray and answer. A scene packed into a shared memory (`packSharedScene`) is imported as is by
 * every worker's kernel, each growing the memory by a private area of its own; any other scene
 * is copied into a memory of the worker's own.
 */

import { Header, HEADER_FIELDS, ITEM_ID_BYTES, PATH_SUM_FIELDS, REFINE_TILE_SIDE } from '../layout.ts';
import { packScene, type SceneAllocator } from '../pack/pack.ts';
import { repackScene, type PackedRevision, type RepackedScene } from '../pack/repack.ts';
import { type PackedScene } from '../pack/packed-scene.ts';
import { PASS_SIZES, REFINE_PASS, TILE_SAMPLES, passSize, sampleCount, skipsEarlierSamples, type Tile } from '../passes.ts';
import { SAMPLE_BYTES, type RayCounts, type TileTracer } from '../tile-tracer.ts';
import type { Scene } from '../../scene-lang/index.ts';
import { instantiateKernel } from './generated/kernel-js.ts';
import { defaultEngine, isWasmEngine, kernelModule, type TraceEngine } from './engine.ts';

/**
 * Where a scene starts in a kernel's memory: address 0 means "no item" to the kernel, and below
 * this lies the kernel's static data (the tables of the sRGB curve's `Math.pow`, about 6 KB from
 * address 1024), which instantiating the module writes; each instance checks it fits.
 */
export const SCENE_AT = 16384;
const PAGE_BYTES = 65536;
/** Samples of the largest tile (of the six passes or the adaptive refine pass). */
const MAX_TILE_SAMPLES = Math.max(...TILE_SAMPLES, REFINE_TILE_SIDE) ** 2;
/** Bytes of the largest tile's result: its colours, then an i32 item id per sample. */
const MAX_TILE_BYTES = MAX_TILE_SAMPLES * (SAMPLE_BYTES + ITEM_ID_BYTES);
/** Pixels of the largest path tile (`tracePathTile`), 64 a side. */
const MAX_PATH_TILE_PIXELS = 64 * 64;
/** Bytes of a path pixel's sums (f64 each). */
const PATH_SUM_BYTES = PATH_SUM_FIELDS * 8;
/** Bytes of the largest path tile's result: its sums, then an i32 item id per pixel. */
const MAX_PATH_TILE_BYTES = MAX_PATH_TILE_PIXELS * (PATH_SUM_BYTES + ITEM_ID_BYTES);
/** Pages a shared scene's memory may grow by, for the private areas of the workers reading it. */
const SHARED_GROWTH_PAGES = 1024;

/** The kernel's exports (`assembly/index.ts`). Addresses are byte offsets in its memory. */
export interface KernelExports {
  bind(scene: number, scratch: number): void;
  traceTile(pass: number, size: number, x0: number, y0: number, x1: number, y1: number, out: number, ids: number): number;
  refineTile(x0: number, y0: number, x1: number, y1: number, out: number, ids: number): number;
  rayCount(kind: number): number;
  resetRayCounts(): void;
  nonFiniteColours(): number;
  tracePathTile(size: number, skips: number, x0: number, y0: number, x1: number, y1: number, sampleStart: number, sampleEnd: number, out: number, ids: number): number;
  scratchBytes(scene: number): number;
  headerFields(): number;
  staticDataEnd(): number;
  // The probes of `probe.ts`.
  probe(ray: number, answer: number): number;
  aimFirstRay(x: number, y: number, ray: number): void;
  traceRay(ray: number, colour: number): void;
  castRays(rays: number, count: number, shadow: number, answers: number): void;
  // The maths for the unit tests, of `assembly/checks.ts`.
  refractionOf(dx: number, dy: number, dz: number, nx: number, ny: number, nz: number, n1: number, n2: number, out: number): number;
  discPointOf(index: number, count: number, rotation: number, out: number): void;
  noiseAt(x: number, y: number, z: number): number;
  placedRay(tag: number, grid: number, seed: number, x: number, y: number, ray: number, out: number): void;
  decodedSrgb(encoded: number): number;
  encodedSrgb(linear: number): number;
  slabBoundBelow(x: number): number;
  slabBoundAbove(x: number): number;
}

/** The host functions the kernel imports: JavaScript's `Math`, so that it rounds as every host does. */
const HOST_MATH = { acos: Math.acos, sin: Math.sin, cos: Math.cos, tan: Math.tan, exp: Math.exp };

/**
 * What the kernel reads its memory through: a `WebAssembly.Memory`, or for the `js` build a plain
 * object holding an ArrayBuffer, which wasm2js's code gives a `grow` that replaces the buffer by a
 * bigger copy (as a grown memory's buffer is replaced). No WebAssembly is needed for that one.
 */
interface KernelMemory {
  readonly buffer: ArrayBufferLike;
  grow(pages: number): number;
}

/** Whether scenes can be packed into shared memory here (SharedArrayBuffer: Node, or a cross-origin isolated page). */
export function sharedScenesAvailable(): boolean {
  // A page that is not cross-origin isolated may not post shared memory to its workers.
  if ((globalThis as { crossOriginIsolated?: boolean }).crossOriginIsolated === false) return false;
  try {
    const memory = new WebAssembly.Memory({ initial: 1, maximum: 1, shared: true });
    return typeof SharedArrayBuffer !== 'undefined' && memory.buffer instanceof SharedArrayBuffer;
  } catch {
    return false;
  }
}

/** A packed scene whose buffer is a shared kernel memory, which workers import instead of copying. */
export interface SharedPackedScene extends PackedScene {
  readonly memory: WebAssembly.Memory;
}

/** Whether `packed` lives in a shared kernel memory (`packSharedScene`). */
export function isSharedScene(packed: PackedScene): packed is SharedPackedScene {
  // Where WebAssembly is absent there is no such memory (and no `WebAssembly.Memory` to ask).
  return typeof WebAssembly !== 'undefined' && 'memory' in packed && packed.memory instanceof WebAssembly.Memory;
}

/** Packs `scene` into a shared memory at the address kernels expect it, for all workers to read. */
export function packSharedScene(scene: Scene): SharedPackedScene {
  const memory = sharedSceneMemory();
  return { ...packScene(scene, { allocate: memory.allocate }), memory: memory.get() };
}

/**
 * Packs `scene` into a new shared memory as `packSharedScene` would, by copying the packing of an
 * earlier revision where the edit allows it (see `repackScene`).
 */
export function repackSharedScene(previous: PackedRevision, scene: Scene): SharedPackedScene & RepackedScene {
  const memory = sharedSceneMemory();
  return { ...repackScene(previous, scene, { allocate: memory.allocate }), memory: memory.get() };
}

/** Whether this thread's scenes are packed for workers into shared memory: asked once. */
let shared: boolean | null = null;

function sharesScenes(): boolean {
  return (shared ??= isWasmEngine(defaultEngine()) && sharedScenesAvailable());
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

/** An allocator of one scene's shared memory, and the memory it made. */
function sharedSceneMemory(): { allocate: SceneAllocator; get: () => WebAssembly.Memory } {
  let memory: WebAssembly.Memory | null = null;
  return {
    allocate(byteLength) {
      const pages = Math.ceil((SCENE_AT + byteLength) / PAGE_BYTES);
      memory = new WebAssembly.Memory({ initial: pages, maximum: pages + SHARED_GROWTH_PAGES, shared: true });
      return { buffer: memory.buffer, byteOffset: SCENE_AT };
    },
    get: () => memory!,
  };
}

/**
 * A kernel instance bound to one packed scene, with a private area of `extraBytes` of its own
 * after the scratch the scene needs (at `freeAt`): the tile tracer's and the probes' common start.
 */
export class KernelInstance {
  readonly kernel: KernelExports;
  readonly memory: KernelMemory;
  readonly sceneAt: number;
  /** The scratch area the kernel was bound with. */
  readonly privateAt: number;
  /** The first of the `extraBytes` that are the caller's own (8-byte aligned). */
  readonly freeAt: number;

  constructor(packed: PackedScene, extraBytes: number, readonly engine: TraceEngine) {
    // The kernel trusts the header's offsets and counts, so a buffer that cannot hold the header
    // it claims is refused here, before the kernel reads past it.
    const headerBytes = HEADER_FIELDS * 8;
    if (packed.byteLength < headerBytes || new Float64Array(packed.buffer, packed.byteOffset, HEADER_FIELDS)[Header.ByteLength] > packed.byteLength) {
      throw new Error(`the packed scene is not in the layout the kernel reads: ${packed.byteLength} bytes, shorter than its header says`);
    }
    // A WebAssembly build imports a shared scene's memory as is; the `js` build copies every scene
    // into a memory of its own.
    const shared = isWasmEngine(engine) && isSharedScene(packed);
    if (shared) {
      this.memory = packed.memory;
      this.sceneAt = packed.byteOffset;
    } else {
      this.sceneAt = SCENE_AT;
      const pages = Math.ceil((SCENE_AT + packed.byteLength) / PAGE_BYTES);
      // wasm2js's code writes `grow` into its memory object, and a new `buffer` when it grows.
      this.memory = isWasmEngine(engine)
        ? new WebAssembly.Memory({ initial: pages })
        : ({ buffer: new ArrayBuffer(pages * PAGE_BYTES) } as KernelMemory);
      new Uint8Array(this.memory.buffer, SCENE_AT, packed.byteLength).set(
        new Uint8Array(packed.buffer, packed.byteOffset, packed.byteLength),
      );
    }
    const imports = { env: { memory: this.memory }, host: HOST_MATH };
    this.kernel = isWasmEngine(engine)
      ? (new WebAssembly.Instance(kernelModule(engine, shared), imports as WebAssembly.Imports).exports as unknown as KernelExports)
      : (instantiateKernel(imports) as unknown as KernelExports);
    if (this.kernel.headerFields() !== HEADER_FIELDS) throw new Error('the tracing kernel was built for another scene layout: run npm run build:kernel');
    if (this.kernel.staticDataEnd() > SCENE_AT) {
      throw new Error(`the tracing kernel's static data ends at byte ${this.kernel.staticDataEnd()}, past where scenes start (SCENE_AT, ${SCENE_AT}): raise SCENE_AT`);
    }
    // This instance's own area, past everything the memory holds: the scratch the kernel asks for
    // this scene, then the caller's bytes. memory.grow is atomic, so on a shared memory each worker
    // gets an area of its own whatever the others do.
    const scratch = Math.ceil(this.kernel.scratchBytes(this.sceneAt) / 8) * 8;
    this.privateAt = this.memory.grow(Math.ceil((scratch + extraBytes) / PAGE_BYTES)) * PAGE_BYTES;
    this.freeAt = this.privateAt + scratch;
    this.bind();
  }

  /** Binds the scene afresh (nothing of earlier rays kept) and sets the ray counts to zero. */
  bind(): void {
    this.kernel.bind(this.sceneAt, this.privateAt);
    this.kernel.resetRayCounts();
  }

  /** Rays traced since the last `bind`, by kind. */
  rayCounts(): RayCounts {
    const k = this.kernel;
    return { camera: k.rayCount(0), shadow: k.rayCount(1), reflected: k.rayCount(2), transmitted: k.rayCount(3) };
  }
}

/** Traces tiles of one packed scene through a build of the kernel (`createTileTracer`). */
class KernelTileRenderer implements TileTracer {
  private readonly instance: KernelInstance;
  /** The tile result area in the kernel's memory: the colours, then the item ids (4-byte aligned). */
  private readonly tileAt: number;
  private readonly idsAt: number;
  /** The same area for a path tile: its sums (8-byte aligned), then the item ids. */
  private readonly pathIdsAt: number;

  constructor(packed: PackedScene, engine: TraceEngine) {
    this.instance = new KernelInstance(packed, Math.max(MAX_TILE_BYTES, MAX_PATH_TILE_BYTES), engine);
    this.tileAt = this.instance.freeAt;
    this.idsAt = this.tileAt + MAX_TILE_SAMPLES * SAMPLE_BYTES;
    this.pathIdsAt = this.tileAt + MAX_PATH_TILE_PIXELS * PATH_SUM_BYTES;
  }

  restart(): void {
    this.instance.bind();
  }

  traceTile(tile: Tile, out: Uint8Array, ids?: Int32Array): void {
    const kernel = this.instance.kernel;
    const bytes =
      tile.pass === REFINE_PASS
        ? kernel.refineTile(tile.x0, tile.y0, tile.x1, tile.y1, this.tileAt, this.idsAt)
        : kernel.traceTile(tile.pass, PASS_SIZES[tile.pass], tile.x0, tile.y0, tile.x1, tile.y1, this.tileAt, this.idsAt);
    // A grown shared memory has a new buffer: take it afresh for every tile.
    const buffer = this.instance.memory.buffer;
    out.set(new Uint8Array(buffer, this.tileAt, bytes));
    if (ids) ids.set(new Int32Array(buffer, this.idsAt, bytes / SAMPLE_BYTES));
  }

  tracePathTile(tile: Tile, firstSample: number, endSample: number, sums: Float64Array, ids?: Int32Array): void {
    const pixels = sampleCount(tile);
    if (pixels > MAX_PATH_TILE_PIXELS) throw new Error(`a path tile traces at most ${MAX_PATH_TILE_PIXELS} pixels, not ${pixels}`);
    const bytes = this.instance.kernel.tracePathTile(
      passSize(tile.pass), skipsEarlierSamples(tile.pass) ? 1 : 0, tile.x0, tile.y0, tile.x1, tile.y1, firstSample, endSample, this.tileAt, this.pathIdsAt,
    );
    // A grown shared memory has a new buffer: take it afresh for every tile.
    const buffer = this.instance.memory.buffer;
    sums.set(new Float64Array(buffer, this.tileAt, bytes / 8));
    if (ids) ids.set(new Int32Array(buffer, this.pathIdsAt, bytes / PATH_SUM_BYTES));
  }

  rayCounts(): RayCounts {
    return this.instance.rayCounts();
  }

  nonFiniteColours(): number {
    return this.instance.kernel.nonFiniteColours();
  }
}

/** A tile tracer for `packed` through build `engine` of the kernel; reuse it for every tile of a render. */
export function createTileTracer(packed: PackedScene, engine: TraceEngine = defaultEngine()): TileTracer {
  return new KernelTileRenderer(packed, engine);
}
