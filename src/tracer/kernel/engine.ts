/**
 * Which tracer traces tiles: one of the kernel's three builds (`kernel.ts` hosts them all, all from
 * the one AssemblyScript source, the only code that intersects, shades and integrates): `simd`,
 * `scalar` WebAssembly where SIMD is missing, and `js`, wasm2js's JavaScript of it, where
 * WebAssembly may not be compiled. All give the same bytes.
 */

import { KERNEL_WASM_SCALAR, KERNEL_WASM_SCALAR_SHARED, KERNEL_WASM_SIMD, KERNEL_WASM_SIMD_SHARED } from './generated/kernel-wasm.ts';

/**
 * The kernel's builds (scripts/build-kernel.mjs), which a user may choose (the CLI's `--engine`,
 * the page's `?engine=`), fastest first: WebAssembly with SIMD, WebAssembly without it, and
 * wasm2js's JavaScript of the latter.
 */
export const TRACE_ENGINES = ['simd', 'scalar', 'js'] as const;
/** One of `TRACE_ENGINES`. */
export type TraceEngine = (typeof TRACE_ENGINES)[number];

/** Whether `name` is one of `TRACE_ENGINES`. */
export function isTraceEngine(name: string): name is TraceEngine {
  return (TRACE_ENGINES as readonly string[]).includes(name);
}

/** The WebAssembly builds, which can import a shared memory. */
export type WasmEngine = Exclude<TraceEngine, 'js'>;
const WASM_BUILDS: Record<WasmEngine, { own: string; shared: string }> = {
  simd: { own: KERNEL_WASM_SIMD, shared: KERNEL_WASM_SIMD_SHARED },
  scalar: { own: KERNEL_WASM_SCALAR, shared: KERNEL_WASM_SCALAR_SHARED },
};
const modules = new Map<string, WebAssembly.Module>();

/** The bytes of a base64 text (a build, as `generated/kernel-wasm.ts` holds it). */
function decodeBase64(text: string): Uint8Array<ArrayBuffer> {
  const binary = atob(text);
  const bytes = new Uint8Array(binary.length);
  for (let i = 0; i < binary.length; i++) bytes[i] = binary.charCodeAt(i);
  return bytes;
}

/** A WebAssembly build of the kernel for a memory of its own or a shared one, compiled once per thread. */
export function kernelModule(engine: WasmEngine, shared: boolean): WebAssembly.Module {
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
export function engineAvailable(engine: TraceEngine): boolean {
  if (engine === 'js') return true;
  try {
    kernelModule(engine, false);
    return true;
  } catch {
    return false;
  }
}

let fastest: TraceEngine | null = null;

/** The fastest build this thread runs: `simd` where SIMD WebAssembly compiles, else `scalar`, else `js`. Asked once. */
export function defaultEngine(): TraceEngine {
  return (fastest ??= TRACE_ENGINES.find(engineAvailable) ?? 'js');
}

/** Whether `engine` is a WebAssembly build, which can import a scene's shared memory. */
export function isWasmEngine(engine: TraceEngine): engine is WasmEngine {
  return engine !== 'js';
}
