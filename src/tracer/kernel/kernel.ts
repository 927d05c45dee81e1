/**
 * The host side of the tracing kernel (`assembly/`) in its three builds (`KernelEngine`):
 * compiling or instantiating it once per scene, placing a scene in its linear memory, and tracing
 * tiles through it. The same code runs in a browser worker, a Node worker thread and a unit test,
 * and hosts all three builds: the JavaScript one (wasm2js's) takes the very imports of the
 * WebAssembly ones, with a plain object standing for the memory (see `KernelMemory`).
 *
 * A kernel's memory holds, from address `SCENE_AT`, the packed scene, and after it the worker's
 * private area: its scratch (the BVH walk's stack, a last blocker per light) and the bytes of the
 * tile being traced. A scene packed into a shared memory (`packSharedScene`) is imported as is by
 * every worker's kernel, each growing the memory by a private area of its own; any other scene
 * is copied into a memory of the worker's own.
 */

import { Header, HEADER_FIELDS, REFINE_TILE_SIDE } from '../layout.ts';
import { packScene, repackScene, type PackedRevision, type RepackedScene, type SceneAllocator } from '../pack.ts';
import { sceneViews, type PackedScene } from '../packed-scene.ts';
import { PASS_SIZES, REFINE_PASS, TILE_SAMPLES, type Tile } from '../passes.ts';
import { SAMPLE_BYTES } from '../render-tile.ts';
import type { RayCounts } from '../tracer.ts';
import type { Scene } from '../../scene-lang/index.ts';
import { instantiateKernel } from './generated/kernel-js.ts';
import { KERNEL_WASM_SCALAR, KERNEL_WASM_SCALAR_SHARED, KERNEL_WASM_SIMD, KERNEL_WASM_SIMD_SHARED } from './generated/kernel-wasm.ts';

/**
 * The kernel's builds (scripts/build-kernel.mjs), fastest first: WebAssembly with SIMD, WebAssembly
 * without it, and wasm2js's JavaScript of the latter, which runs where WebAssembly may not be
 * compiled. All three give the same bytes.
 */
export const KERNEL_ENGINES = ['simd', 'scalar', 'js'] as const;
export type KernelEngine = (typeof KERNEL_ENGINES)[number];

/** Where a scene starts in a kernel's memory: address 0 means "no item" to the kernel. */
const SCENE_AT = 1024;
const PAGE_BYTES = 65536;
/** Samples of the largest tile (of the six passes or the adaptive refine pass). */
const MAX_TILE_SAMPLES = Math.max(...TILE_SAMPLES, REFINE_TILE_SIDE) ** 2;
/** Bytes of the largest tile's result: 3 per sample, then an i32 item id per sample. */
const MAX_TILE_BYTES = MAX_TILE_SAMPLES * (SAMPLE_BYTES + 4);
/** Pages a shared scene's memory may grow by, for the private areas of the workers reading it. */
const SHARED_GROWTH_PAGES = 1024;

interface KernelExports {
  bind(scene: number, scratch: number): void;
  traceTile(pass: number, size: number, x0: number, y0: number, x1: number, y1: number, out: number, ids: number): number;
  refineTile(x0: number, y0: number, x1: number, y1: number, out: number, ids: number): number;
  rayCount(kind: number): number;
  resetRayCounts(): void;
  scratchBytes(lights: number): number;
  headerFields(): number;
}

/** The host functions the kernel imports: the very `Math` the JavaScript tracer calls. */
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

type WasmEngine = Exclude<KernelEngine, 'js'>;
const WASM_BUILDS: Record<WasmEngine, { own: string; shared: string }> = {
  simd: { own: KERNEL_WASM_SIMD, shared: KERNEL_WASM_SIMD_SHARED },
  scalar: { own: KERNEL_WASM_SCALAR, shared: KERNEL_WASM_SCALAR_SHARED },
};
const modules = new Map<string, WebAssembly.Module>();

function decodeBase64(text: string): Uint8Array<ArrayBuffer> {
  const binary = atob(text);
  const bytes = new Uint8Array(binary.length);
  for (let i = 0; i < binary.length; i++) bytes[i] = binary.charCodeAt(i);
  return bytes;
}

/** A WebAssembly build of the kernel for a memory of its own or a shared one, compiled once per thread. */
function kernelModule(engine: WasmEngine, shared: boolean): WebAssembly.Module {
  const key = `${engine} ${shared}`;
  let module = modules.get(key);
  if (!module) {
    const build = WASM_BUILDS[engine];
    module = new WebAssembly.Module(decodeBase64(shared ? build.shared : build.own));
    modules.set(key, module);
  }
  return module;
}

/**
 * Whether this thread can run `engine`: a WebAssembly build where WebAssembly is present, allowed
 * (a page's Content-Security-Policy may forbid compiling it) and has the build's features (SIMD);
 * the `js` build everywhere.
 */
export function kernelEngineAvailable(engine: KernelEngine): boolean {
  if (engine === 'js') return true;
  try {
    kernelModule(engine, false);
    return true;
  } catch {
    return false;
  }
}

/** Whether `engine` is a WebAssembly build, which can import a scene's shared memory. */
export function isWasmEngine(engine: KernelEngine): engine is WasmEngine {
  return engine !== 'js';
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

/** What both tile tracers offer: the JavaScript `TileRenderer` and the kernel's. */
export interface TileTracer {
  /**
   * Traces every sample of `tile` into `out` (3 bytes each, in `forEachSample` order) and, when
   * given, into `ids` the index of the drawn item each sample's centre ray hit first (−1: none).
   */
  traceTile(tile: Tile, out: Uint8Array, ids?: Int32Array): void;
  /** Rays traced since the tracer was made or restarted, by kind. */
  rayCounts(): RayCounts;
  /** Starts a new render of the same scene: counts at zero, nothing of the last render kept. */
  restart(): void;
}

/**
 * Traces tiles of one packed scene through a build of the kernel. A WebAssembly build imports a
 * shared scene's memory as is; the `js` build copies every scene into a memory of its own.
 */
export class KernelTileRenderer implements TileTracer {
  private readonly kernel: KernelExports;
  private readonly memory: KernelMemory;
  /** The tile result area in the kernel's memory: the colours, then the item ids (4-byte aligned). */
  private readonly tileAt: number;
  private readonly idsAt: number;
  private readonly sceneAt: number;
  private readonly privateAt: number;

  constructor(packed: PackedScene, engine: KernelEngine) {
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
      : (instantiateKernel(imports) as KernelExports);
    if (this.kernel.headerFields() !== HEADER_FIELDS) throw new Error('the tracing kernel was built for another scene layout: run npm run build:kernel');
    // This worker's own area, past everything the memory holds: the scratch the kernel asks for
    // this scene, then the tile's bytes. memory.grow is atomic, so on a shared memory each worker
    // gets an area of its own whatever the others do.
    const scratch = Math.ceil(this.kernel.scratchBytes(sceneViews(packed).header[Header.LightCount]) / 8) * 8;
    this.privateAt = this.memory.grow(Math.ceil((scratch + MAX_TILE_BYTES) / PAGE_BYTES)) * PAGE_BYTES;
    this.tileAt = this.privateAt + scratch;
    this.idsAt = this.tileAt + MAX_TILE_SAMPLES * SAMPLE_BYTES;
    this.restart();
  }

  restart(): void {
    this.kernel.bind(this.sceneAt, this.privateAt);
    this.kernel.resetRayCounts();
  }

  traceTile(tile: Tile, out: Uint8Array, ids?: Int32Array): void {
    const bytes =
      tile.pass === REFINE_PASS
        ? this.kernel.refineTile(tile.x0, tile.y0, tile.x1, tile.y1, this.tileAt, this.idsAt)
        : this.kernel.traceTile(tile.pass, PASS_SIZES[tile.pass], tile.x0, tile.y0, tile.x1, tile.y1, this.tileAt, this.idsAt);
    // A grown shared memory has a new buffer: take it afresh for every tile.
    out.set(new Uint8Array(this.memory.buffer, this.tileAt, bytes));
    if (ids) ids.set(new Int32Array(this.memory.buffer, this.idsAt, bytes / SAMPLE_BYTES));
  }

  rayCounts(): RayCounts {
    const k = this.kernel;
    return { camera: k.rayCount(0), shadow: k.rayCount(1), reflected: k.rayCount(2), transmitted: k.rayCount(3) };
  }
}
