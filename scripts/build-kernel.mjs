// Compiles the tracing kernel (src/tracer/kernel/assembly/, AssemblyScript) into the three trace
// engines, from the one source:
//   simd    WebAssembly with SIMD (f64x2 in pairs.ts, the f32x4 slab test of a mesh node in meshes.ts);
//   scalar  the same kernel without SIMD, where a host's WebAssembly lacks it (the SIMD sites have
//           scalar twins chosen at compile time by ASC_FEATURE_SIMD);
//   js      Binaryen's wasm2js of the scalar build: JavaScript with the same arithmetic, for hosts
//           where WebAssembly is absent or may not be compiled (a Content-Security-Policy without
//           'wasm-unsafe-eval').
// The WebAssembly builds are written base64-encoded into src/tracer/kernel/generated/kernel-wasm.ts,
// each for a memory of its own and for a shared memory that every worker of a render reads the
// scene from; the JavaScript one into src/tracer/kernel/generated/kernel-js.ts, as a function that
// instantiates it. Every host (browser workers, Node worker threads, tests) imports them without
// a fetch or a file read. Run by `npm ci` (prepare) and before dev, build and tests; it does nothing
// when both generated files are newer than every source. scripts/render.js imports
// buildKernelIfStale, so that `npm run render` checks it in its own process.
//
// Plain JavaScript, so that it runs straight after `npm ci` with nothing but Node.

import { execFile } from 'node:child_process';
import { promisify } from 'node:util';
import { mkdirSync, readFileSync, readdirSync, statSync, writeFileSync, mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const sources = join(root, 'src/tracer/kernel/assembly');
const layout = join(root, 'src/tracer/layout.ts');
// The sRGB transfer functions, which the kernel compiles from the hosts' own file as it does the layout.
const colourSpace = join(root, 'src/tracer/colour-space.ts');
const generated = join(root, 'src/tracer/kernel/generated');
const wasmOutput = join(generated, 'kernel-wasm.ts');
const jsOutput = join(generated, 'kernel-js.ts');
const compiler = join(root, 'node_modules/assemblyscript/bin/asc.js');
// Binaryen comes with AssemblyScript (its dependency), so no package of its own.
const wasm2js = join(root, 'node_modules/binaryen/bin/wasm2js');
const run = promisify(execFile);

/** Builds the kernel unless its generated modules are newer than every source (or `force`). */
export async function buildKernelIfStale(force = false) {
  const inputs = [layout, colourSpace, fileURLToPath(import.meta.url), ...readdirSync(sources).map((name) => join(sources, name))];
  const newestInput = Math.max(...inputs.map((file) => statSync(file).mtimeMs));
  let upToDate = false;
  try {
    upToDate = Math.min(statSync(wasmOutput).mtimeMs, statSync(jsOutput).mtimeMs) > newestInput;
  } catch {
    // Not built yet.
  }
  if (upToDate && !force) return;
  await buildKernel();
}

async function buildKernel() {
  // -O3 for speed; the stub runtime and no assertions, because the kernel allocates nothing and
  // its inputs come from the packer; no abort import, so the host supplies only Math functions.
  const common = ['--runtime', 'stub', '-O3', '--noAssert', '--use', 'abort=', '--importMemory', '--initialMemory', '1'];
  const shared = ['--sharedMemory', '--maximumMemory', '65536', '--enable', 'threads'];
  const simd = ['--enable', 'simd'];
  const variants = {
    KERNEL_WASM_SIMD: simd,
    KERNEL_WASM_SIMD_SHARED: [...simd, ...shared],
    KERNEL_WASM_SCALAR: [],
    KERNEL_WASM_SCALAR_SHARED: shared,
  };
  const work = mkdtempSync(join(tmpdir(), 'rt-kernel-'));
  const encoded = {};
  let javascript;
  try {
    // The compilers run side by side: each is a Node process of its own.
    const compile = async (name, flags) => {
      const wasm = join(work, `${name}.wasm`);
      await run(process.execPath, [compiler, join(sources, 'index.ts'), ...common, ...flags, '-o', wasm]);
      encoded[name] = readFileSync(wasm).toString('base64');
      return wasm;
    };
    const [scalarWasm] = await Promise.all([
      compile('KERNEL_WASM_SCALAR', variants.KERNEL_WASM_SCALAR),
      ...Object.entries(variants)
        .filter(([name]) => name !== 'KERNEL_WASM_SCALAR')
        .map(([name, flags]) => compile(name, flags)),
    ]);
    // wasm2js cannot translate a SIMD instruction: that it succeeds also shows the scalar build has none.
    const js = join(work, 'kernel.js');
    await run(process.execPath, [wasm2js, scalarWasm, '--all-features', '-O3', '-o', js]);
    javascript = instantiable(readFileSync(js, 'utf8'));
  } catch (error) {
    // A compiler's own message says what is wrong with the source.
    process.stderr.write(`${error.stdout ?? ''}${error.stderr ?? ''}`);
    throw new Error(`building the kernel failed: ${error.message.split('\n')[0]}`);
  } finally {
    rmSync(work, { recursive: true, force: true });
  }
  mkdirSync(generated, { recursive: true });
  const banner = `// Generated by scripts/build-kernel.mjs from src/tracer/kernel/assembly/: do not edit, do not commit.\n`;
  writeFileSync(
    wasmOutput,
    banner +
      Object.keys(variants)
        .map((name) => `export const ${name} = '${encoded[name]}';\n`)
        .join(''),
  );
  writeFileSync(jsOutput, banner + javascript);
  const kilobytes = (bytes) => `${Math.round(bytes / 1024)} KB`;
  console.log(
    `kernel: ${Object.keys(variants).map((n) => `${n} ${kilobytes((encoded[n].length * 3) / 4)}`).join(', ')}, js ${kilobytes(javascript.length)}`,
  );
}

/**
 * wasm2js writes an ES module that imports its host functions from a module named `host` and
 * instantiates itself once, over a memory of 64 KB, when loaded. The trace engine needs one
 * instance per scene, over a memory the host made: this keeps wasm2js's `asmFunc(imports)` (whose
 * imports are those of the WebAssembly builds: `env.memory`, an object with a `buffer` that it
 * gives a `grow`, and `host`) and exports it, dropping the import and the instance. What wasm2js
 * writes before `asmFunc` is kept: the writing of the kernel's static data (the tables of
 * `Math.pow`) into the memory, which `asmFunc` calls on every instantiation.
 */
function instantiable(module) {
  const hostImport = "import * as host from 'host';";
  const start = module.indexOf('function asmFunc(imports) {');
  const end = module.indexOf('\nvar memasmFunc = ');
  const preludeAt = module.indexOf(hostImport);
  if (start < 0 || end < start || preludeAt < 0 || preludeAt > start) {
    throw new Error('wasm2js wrote a module of an unexpected shape: see instantiable() in scripts/build-kernel.mjs');
  }
  return (
    '// @ts-nocheck: machine-written JavaScript, typed where kernel.ts imports it.\n' +
    '// wasm2js\'s globals moved into typed arrays by scripts/build-kernel.mjs (globalsInTypedArrays).\n' +
    '/** Instantiates the kernel as JavaScript: the `imports` of the WebAssembly builds, the same exports. */\n' +
    'export function instantiateKernel(imports) {\n  return asmFunc(imports);\n}\n' +
    module.slice(preludeAt + hostImport.length, start) +
    globalsInTypedArrays(module.slice(start, end)) +
    '\n'
  );
}

/**
 * wasm2js keeps the kernel's globals (the ray under test, the nearest hit so far, …) as variables
 * of its closure. V8 stores a closure variable holding a double as a heap number, and a fresh one
 * for each write: garbage on every ray. Moved into a Float64Array (the f64 globals) and an
 * Int32Array (the i32 ones), each write is a store, and each read gives the very value (a double,
 * or an int32 as `| 0` gives it), so the arithmetic is untouched.
 */
function globalsInTypedArrays(body) {
  const declaration = /^ var global\$(\d+) = (-?[0-9.]+);\n/gm;
  const slots = new Map();
  const initial = { f64: [], i32: [] };
  for (const [, index, value] of body.matchAll(declaration)) {
    // wasm2js writes an f64 constant with a decimal point, an i32 one without.
    const type = value.includes('.') ? 'f64' : 'i32';
    slots.set(index, `${type}Globals[${initial[type].length}]`);
    initial[type].push(value);
  }
  if (slots.size === 0) throw new Error('wasm2js wrote no globals of the expected shape: see globalsInTypedArrays() in scripts/build-kernel.mjs');
  const declarations =
    ` var f64Globals = new Float64Array([${initial.f64.join(', ')}]);\n` + ` var i32Globals = new Int32Array([${initial.i32.join(', ')}]);\n`;
  let first = true;
  const withoutDeclarations = body.replace(declaration, () => {
    const replacement = first ? declarations : '';
    first = false;
    return replacement;
  });
  const rewritten = withoutDeclarations.replace(/\bglobal\$(\d+)\b/g, (name, index) => {
    const slot = slots.get(index);
    if (!slot) throw new Error(`wasm2js's ${name} has no declaration: see globalsInTypedArrays() in scripts/build-kernel.mjs`);
    return slot;
  });
  return rewritten;
}

// Run as a script (npm run build:kernel), not when imported by scripts/render.js.
if (process.argv[1] === fileURLToPath(import.meta.url)) {
  buildKernelIfStale(process.argv.includes('--force')).catch((error) => {
    console.error(error.message);
    process.exit(1);
  });
}
