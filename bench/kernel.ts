/**
 * `npm run bench -- --kernel [--quick] [--baseline REV] [--runs N]`: the tracing kernel's own
 * benchmark, on one thread.
 *
 * 1. Hit tests: nanoseconds per ray–item test of cylinders, spheres and planes, 2^20 random rays
 *    against 12 unbounded items of one shape, in the scalar kernel (`intersect`, item by item)
 *    and in the SIMD kernel (pairs of items in f64x2 lanes, `pairs.ts`). The pairs' nearest root
 *    and item per ray must be the scalar test's, bit for bit.
 * 2. Tiles: ns per sample and Mrays/s of the first passes of the heaviest corpus scenes, traced by
 *    this tree's kernel and by the kernel of git revision REV (default main, compiled here from
 *    its sources, tracing the scene as REV's packer lays it out), paired: each run traces every
 *    variant in turn. The baseline must trace the same bytes and rays.
 *
 * Figures are medians of the runs (default 5; `--runs N`), with the best run beside them; a
 * variant's speed against another is the median of their per-run ratios, which pairing keeps
 * steady on a shared, noisy machine. `--only hits|tiles` runs one half. Prints tables, then one
 * JSON document.
 */

import { execFileSync } from 'node:child_process';
import { existsSync, mkdirSync, mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { cpus, tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { pathToFileURL } from 'node:url';
import { buildSceneWith, type TextureLoad } from '../src/scene-lang/index.ts';
import { loadSceneFile } from '../src/node/load-scene.ts';
import {
  PASS_SIZES,
  SAMPLE_BYTES,
  createTileTracer,
  packScene,
  planTiles,
  sampleBufferSize,
  sampleCount,
  type PackedScene,
  type RayCounts,
  type Tile,
} from '../src/tracer/index.ts';
import { SCENE_AT } from '../src/tracer/kernel/kernel.ts';
import { seededRandom } from '../scripts/support/seeded-random.ts';
import { median } from './median.ts';

const root = resolve(import.meta.dirname, '..');
const corpus = process.env.RT_CONFORMANCE_DIR ?? resolve(root, '../shared/conformance');
const args = process.argv.slice(2);
const quick = args.includes('--quick');
const option = (name: string, fallback: string) => (args.includes(name) ? args[args.indexOf(name) + 1] : fallback);
const baseline = option('--baseline', 'main');
const runs = Number(option('--runs', quick ? '3' : '5'));
/** `--only hits` or `--only tiles`: one half of the benchmark. */
const only = option('--only', 'both');
const RAY_COUNT = quick ? 1 << 17 : 1 << 20;
const ITEMS_PER_SHAPE = 12;
/** Tiles of the passes before this one: a sixteenth of the samples, spread over the whole image. */
const TILE_PASSES = quick ? 3 : 4;
const HEAVY_SCENES = ['cylinders_3-spheres_reflect', 'origin', 'ventil'];
const compiler = join(root, 'node_modules/assemblyscript/bin/asc.js');
/** The flags of scripts/build-kernel.mjs for a memory of the kernel's own. */
const KERNEL_FLAGS = ['--runtime', 'stub', '-O3', '--noAssert', '--use', 'abort=', '--importMemory', '--initialMemory', '1', '--enable', 'simd'];
const HOST_MATH = { acos: Math.acos, sin: Math.sin, cos: Math.cos, tan: Math.tan, exp: Math.exp };
const PAGE_BYTES = 65536;

const pad = (text: string | number, width: number) => String(text).padStart(width);

function compileAssemblyScript(entry: string): WebAssembly.Module {
  const work = mkdtempSync(join(tmpdir(), 'rt-bench-asc-'));
  try {
    const wasm = join(work, 'out.wasm');
    execFileSync(process.execPath, [compiler, entry, ...KERNEL_FLAGS, '-o', wasm], { stdio: 'inherit' });
    return new WebAssembly.Module(readFileSync(wasm));
  } finally {
    rmSync(work, { recursive: true, force: true });
  }
}

/** A git revision's kernel, compiler and packer, which together traced scenes before this tree's changes. */
interface Baseline {
  readonly module: WebAssembly.Module;
  /** The scene of `text` as the revision compiles and packs it (its scene graph may differ from this tree's). */
  readonly packText: (text: string, textures: ReadonlyMap<string, TextureLoad>) => PackedScene;
}

/**
 * The kernel, compiler and packer of git revision `rev`, from git's copy of its `src/`: the kernel
 * compiled here, the compiler and packer imported. Null where git cannot give them.
 */
async function baselineAtRevision(rev: string): Promise<Baseline | null> {
  // Inside node_modules, so that the revision's imports of packages resolve to this tree's.
  mkdirSync(join(root, 'node_modules/.cache'), { recursive: true });
  const work = mkdtempSync(join(root, 'node_modules/.cache/rt-bench-rev-'));
  try {
    execFileSync('sh', ['-c', `git archive --format=tar "$1" src | tar -x -C "$2"`, 'sh', rev, work], { cwd: root, stdio: ['ignore', 'ignore', 'ignore'] });
    const module = compileAssemblyScript(join(work, 'src/tracer/kernel/assembly/index.ts'));
    // The packer moved into src/tracer/pack/ (older revisions have it at src/tracer/pack.ts).
    const packerPath = ['src/tracer/pack/pack.ts', 'src/tracer/pack.ts'].map((path) => join(work, path)).find((path) => existsSync(path))!;
    const packer = (await import(pathToFileURL(packerPath).href)) as { packScene: typeof packScene };
    const language = (await import(pathToFileURL(join(work, 'src/scene-lang/index.ts')).href)) as { buildSceneWith: typeof buildSceneWith };
    return { module, packText: (text, textures) => packer.packScene(language.buildSceneWith(text, textures).scene!) };
  } catch {
    return null;
  } finally {
    rmSync(work, { recursive: true, force: true });
  }
}


// ---- 1. Hit tests -------------------------------------------------------------------------

type Shape = 'cylinder' | 'sphere' | 'plane';

/** Twelve items of one shape spread over the box [−200, 200]³, turned every way. */
function shapeScene(shape: Shape, next: () => number): PackedScene {
  const within = (extent: number) => ((next() * 2 - 1) * extent).toFixed(3);
  let text = 'global {\n width 16\n height 16\n}\n';
  for (let i = 0; i < ITEMS_PER_SHAPE; i++) {
    const radius = shape === 'cylinder' ? 5 + next() * 10 : 10 + next() * 20;
    text += `item {\n type ${shape}\n radius ${radius.toFixed(3)}\n coords ${within(150)} ${within(150)} ${within(150)}\n rot ${within(180)} ${within(180)} ${within(180)}\n}\n`;
  }
  const built = buildSceneWith(text);
  if (!built.scene) throw new Error(`the ${shape} scene does not build: ${built.diagnostics.map((d) => d.message).join('; ')}`);
  // No hierarchy: every item is unbounded, as planes and cylinders are in the corpus.
  return packScene(built.scene, { hierarchy: false });
}

/** RAY_COUNT rays from points in the box [−200, 200]³ in uniformly random directions. */
function randomRays(next: () => number): Float64Array {
  const rays = new Float64Array(RAY_COUNT * 6);
  for (let i = 0; i < RAY_COUNT; i++) {
    const z = next() * 2 - 1;
    const angle = next() * 2 * Math.PI;
    const across = Math.sqrt(1 - z * z);
    rays.set([(next() * 2 - 1) * 200, (next() * 2 - 1) * 200, (next() * 2 - 1) * 200, across * Math.cos(angle), across * Math.sin(angle), z], i * 6);
  }
  return rays;
}

/** Nearest root and item index per ray (−1 and −1 for none), 2 numbers each. */
type Nearest = Float64Array;

interface RayTestExports {
  bind(scene: number, scratch: number): void;
  nearestOneByOne(rays: number, count: number, out: number): void;
  nearestPaired(rays: number, count: number, out: number): void;
}

/** The bench module in a memory of its own: scene, scratch, rays, results. */
function rayTestInstance(module: WebAssembly.Module, packed: PackedScene, rays: Float64Array) {
  const sceneBytes = Math.ceil(packed.byteLength / 16) * 16;
  const scratchAt = SCENE_AT + sceneBytes;
  const raysAt = scratchAt + 4096;
  const outAt = raysAt + rays.byteLength;
  const memory = new WebAssembly.Memory({ initial: Math.ceil((outAt + RAY_COUNT * 16) / PAGE_BYTES) });
  new Uint8Array(memory.buffer, SCENE_AT, packed.byteLength).set(new Uint8Array(packed.buffer, packed.byteOffset, packed.byteLength));
  new Float64Array(memory.buffer, raysAt, rays.length).set(rays);
  const exports = new WebAssembly.Instance(module, { env: { memory }, host: HOST_MATH }).exports as unknown as RayTestExports;
  exports.bind(SCENE_AT, scratchAt);
  return { exports, raysAt, out: new Float64Array(memory.buffer, outAt, RAY_COUNT * 2) };
}

function sameBits(a: Float64Array, b: Float64Array): boolean {
  const x = new BigUint64Array(a.buffer, a.byteOffset, a.length);
  const y = new BigUint64Array(b.buffer, b.byteOffset, b.length);
  for (let i = 0; i < x.length; i++) if (x[i] !== y[i]) return false;
  return x.length === y.length;
}

interface HitTestFigure {
  shape: Shape;
  variant: string;
  nsPerTest: number;
  bestNsPerTest: number;
  /** The scalar kernel's time over this variant's, median of the per-run ratios. */
  speedupOverScalar: number;
  msRuns: number[];
  hitFraction: number;
  identical: boolean;
}

function benchHitTests(): HitTestFigure[] {
  const module = compileAssemblyScript(join(root, 'bench/assembly/ray-tests.ts'));
  const figures: HitTestFigure[] = [];
  const next = seededRandom(2012);
  for (const shape of ['cylinder', 'sphere', 'plane'] as const) {
    const packed = shapeScene(shape, next);
    const rays = randomRays(next);
    const reference: Nearest = new Float64Array(RAY_COUNT * 2);
    const wasm = rayTestInstance(module, packed, rays);
    const variants: { name: string; run: (out: Nearest) => void }[] = [
      { name: 'wasm scalar', run: (out) => { wasm.exports.nearestOneByOne(wasm.raysAt, RAY_COUNT, wasm.out.byteOffset); out.set(wasm.out); } },
      { name: 'wasm simd f64x2', run: (out) => { wasm.exports.nearestPaired(wasm.raysAt, RAY_COUNT, wasm.out.byteOffset); out.set(wasm.out); } },
    ];
    variants[0].run(reference);
    let hits = 0;
    for (let i = 0; i < RAY_COUNT; i++) if (reference[i * 2 + 1] >= 0) hits++;
    const results = variants.map(() => new Float64Array(RAY_COUNT * 2));
    const ms = variants.map((): number[] => []);
    // A warm-up round, then `runs` rounds, each timing every variant in turn.
    for (let round = -1; round < runs; round++) {
      variants.forEach((variant, v) => {
        const started = performance.now();
        variant.run(results[v]);
        if (round >= 0) ms[v].push(performance.now() - started);
      });
    }
    variants.forEach((variant, v) =>
      figures.push({
        shape,
        variant: variant.name,
        nsPerTest: +((median(ms[v]) * 1e6) / (RAY_COUNT * ITEMS_PER_SHAPE)).toFixed(2),
        bestNsPerTest: +((Math.min(...ms[v]) * 1e6) / (RAY_COUNT * ITEMS_PER_SHAPE)).toFixed(2),
        speedupOverScalar: +median(ms[v].map((x, run) => ms[0][run] / x)).toFixed(2),
        msRuns: ms[v].map((m) => +m.toFixed(1)),
        hitFraction: +(hits / RAY_COUNT).toFixed(3),
        identical: sameBits(results[v], reference),
      }),
    );
  }
  return figures;
}

// ---- 2. Tiles -----------------------------------------------------------------------------

interface TileTracing {
  traceTile(tile: Tile, out: Uint8Array): void;
  rayCounts(): RayCounts;
}

interface KernelExports {
  bind(scene: number, scratch: number): void;
  traceTile(pass: number, size: number, x0: number, y0: number, x1: number, y1: number, out: number, ids: number): number;
  rayCount(kind: number): number;
  scratchBytes(lights: number): number;
}

/** Any build of the kernel tracing tiles, hosted as src/tracer/kernel/kernel.ts hosts the current one. */
function moduleTileTracer(module: WebAssembly.Module, packed: PackedScene): TileTracing {
  const privateAt = SCENE_AT + Math.ceil(packed.byteLength / 16) * 16;
  const tileAt = privateAt + 65536;
  // The tile's colours (3 bytes a sample), then its item ids (4 bytes a sample; builds before them ignore the address).
  const idsAt = tileAt + 64 * 64 * 3;
  const memory = new WebAssembly.Memory({ initial: Math.ceil((idsAt + 64 * 64 * 4) / PAGE_BYTES) + 1 });
  new Uint8Array(memory.buffer, SCENE_AT, packed.byteLength).set(new Uint8Array(packed.buffer, packed.byteOffset, packed.byteLength));
  const kernel = new WebAssembly.Instance(module, { env: { memory }, host: HOST_MATH }).exports as unknown as KernelExports;
  kernel.bind(SCENE_AT, privateAt);
  return {
    traceTile(tile, out) {
      const bytes = kernel.traceTile(tile.pass, PASS_SIZES[tile.pass], tile.x0, tile.y0, tile.x1, tile.y1, tileAt, idsAt);
      out.set(new Uint8Array(memory.buffer, tileAt, bytes));
    },
    rayCounts: () => ({ camera: kernel.rayCount(0), shadow: kernel.rayCount(1), reflected: kernel.rayCount(2), transmitted: kernel.rayCount(3) }),
  };
}

interface TileFigure {
  scene: string;
  variant: string;
  samples: number;
  rays: number;
  nsPerSample: number;
  bestNsPerSample: number;
  /** The baseline kernel's time over this variant's, median of the per-run ratios. */
  speedupOverBaseline: number | null;
  mraysPerSecond: number;
  msRuns: number[];
  identical: boolean;
}

async function benchTiles(baselineAt: Baseline | null): Promise<TileFigure[]> {
  const figures: TileFigure[] = [];
  for (const name of HEAVY_SCENES) {
    const file = join(corpus, 'scenes', `${name}.rt`);
    if (!existsSync(file)) continue;
    const { scene, source } = await loadSceneFile(file);
    // A plain buffer, which every kernel copies into a memory of its own.
    const packed = packScene(scene!);
    const { width, height } = sampleBufferSize(packed);
    const tiles = planTiles(width, height).filter((tile) => tile.pass < TILE_PASSES);
    const samples = tiles.reduce((sum, tile) => sum + sampleCount(tile), 0);
    const variants: { name: string; make: () => TileTracing }[] = [
      { name: 'kernel', make: () => createTileTracer(packed, 'simd') },
      { name: 'kernel scalar', make: () => createTileTracer(packed, 'scalar') },
    ];
    // The baseline traces the scene as its own packer lays it out.
    const textures = new Map(scene!.textures.map((texture) => [texture.path, texture.image]));
    if (baselineAt) variants.push({ name: `kernel@${baseline}`, make: () => moduleTileTracer(baselineAt.module, baselineAt.packText(source, textures)) });
    const tracers = variants.map((v) => v.make());
    const images = variants.map(() => new Uint8Array(samples * SAMPLE_BYTES));
    const ms = variants.map((): number[] => []);
    const rays = variants.map(() => 0);
    for (let round = -1; round < runs; round++) {
      tracers.forEach((tracer, v) => {
        const before = tracer.rayCounts();
        let at = 0;
        const started = performance.now();
        for (const tile of tiles) {
          const out = images[v].subarray(at, at + sampleCount(tile) * SAMPLE_BYTES);
          tracer.traceTile(tile, out);
          at += out.length;
        }
        const elapsed = performance.now() - started;
        const after = tracer.rayCounts();
        rays[v] = after.camera + after.shadow + after.reflected + after.transmitted - (before.camera + before.shadow + before.reflected + before.transmitted);
        if (round >= 0) ms[v].push(elapsed);
      });
    }
    const base = baselineAt ? variants.length - 1 : -1;
    variants.forEach((variant, v) => {
      const m = median(ms[v]);
      figures.push({
        scene: name,
        variant: variant.name,
        samples,
        rays: rays[v],
        nsPerSample: Math.round((m * 1e6) / samples),
        bestNsPerSample: Math.round((Math.min(...ms[v]) * 1e6) / samples),
        speedupOverBaseline: base >= 0 ? +median(ms[v].map((x, run) => ms[base][run] / x)).toFixed(2) : null,
        mraysPerSecond: +(rays[v] / m / 1000).toFixed(2),
        msRuns: ms[v].map((x) => Math.round(x)),
        identical: images[v].every((byte, i) => byte === images[0][i]) && rays[v] === rays[0],
      });
    });
  }
  return figures;
}

// ---- Report -------------------------------------------------------------------------------

console.log(`tracing kernel, one thread, ${cpus()[0]?.model ?? 'unknown CPU'}, Node ${process.version}, median of ${runs} runs`);
const hitTests = only === 'tiles' ? [] : benchHitTests();
if (hitTests.length > 0) {
  console.log(`\nhit tests: ${RAY_COUNT} random rays × ${ITEMS_PER_SHAPE} unbounded items of one shape, nearest root per ray`);
  console.log(`${'shape'.padEnd(10)}${'variant'.padEnd(18)}${pad('ns/test', 9)}${pad('best', 7)}${pad('× scalar', 9)}${pad('hits', 7)}  same bits as scalar`);
  for (const f of hitTests) {
    console.log(
      `${f.shape.padEnd(10)}${f.variant.padEnd(18)}${pad(f.nsPerTest.toFixed(2), 9)}${pad(f.bestNsPerTest.toFixed(2), 7)}` +
        `${pad(f.speedupOverScalar.toFixed(2), 9)}${pad(f.hitFraction, 7)}  ${f.identical ? 'yes' : 'NO'}`,
    );
  }
}

const baselineAt = only === 'hits' ? null : await baselineAtRevision(baseline);
if (only !== 'hits' && !baselineAt) console.log(`\n(no kernel at git revision ${baseline}: its column is left out)`);
const tiles = only === 'hits' ? [] : await benchTiles(baselineAt);
if (only !== 'hits' && tiles.length === 0) console.log(`\n(no corpus at ${corpus}: no tile figures)`);
if (tiles.length > 0) {
  console.log(`\ntiles: passes 0–${TILE_PASSES - 1} of the heaviest corpus scenes, warm; × ${baseline}: paired per run`);
  console.log(`${'scene'.padEnd(30)}${'variant'.padEnd(16)}${pad('samples', 9)}${pad('Mrays', 8)}${pad('ns/sample', 11)}${pad('best', 7)}${pad('Mrays/s', 9)}${pad(`× ${baseline}`, 9)}  same bytes`);
  for (const f of tiles) {
    console.log(
      `${f.scene.padEnd(30)}${f.variant.padEnd(16)}${pad(f.samples, 9)}${pad((f.rays / 1e6).toFixed(2), 8)}${pad(f.nsPerSample, 11)}${pad(f.bestNsPerSample, 7)}` +
        `${pad(f.mraysPerSecond.toFixed(2), 9)}${pad(f.speedupOverBaseline?.toFixed(2) ?? '', 9)}  ${f.identical ? 'yes' : 'NO'}`,
    );
  }
}
console.log(JSON.stringify({ bench: 'kernel', cpu: cpus()[0]?.model, node: process.version, runs, rays: RAY_COUNT, baseline, hitTests, tiles }, null, 1));
if (hitTests.some((f) => !f.identical) || tiles.some((f) => !f.identical)) process.exitCode = 1;
