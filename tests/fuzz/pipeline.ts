/**
 * The fuzzer's only contact with the product: one scene text through parse → compile → pack →
 * trace, at a small image size, checked for the faults the fuzzer looks for: through the hosts'
 * `buildScene`, traced by the kernel, whose colours are checked before they are clamped to bytes
 * (every camera ray of every tile, by the kernel's count `nonFiniteColours`; the probe then
 * names the sample, when it is a first ray); its three builds (simd, scalar, js)
 * must give one another's bytes and item ids, and every tile must be a function of the scene
 * alone: the same bytes from a tracer that traced every tile before it and from a fresh one.
 */

import { icosphere } from '../../src/meshes/generate.ts';
import { buildSceneWith, meshRequests, parse, textureRequests, type Diagnostic, type MeshLoad, type Scene, type TextureLoad } from '../../src/scene-lang/index.ts';
import { bufferSize } from '../../src/scene-lang/scene-graph.ts';
import { KernelProbe, SAMPLE_BYTES, TRACE_ENGINES, createTileTracer, forEachSample, packScene, planTiles, refinesEdges, sampleCount, type PackedScene, type Tile } from '../../src/tracer/index.ts';

/**
 * The largest traced buffer side of a fuzz case: big enough for every pass, small enough for
 * thousands of cases a second. 16, not 24: at 24 the regressions whose every ray splits in two up
 * to the ray-tree cap (`exponential-ray-tree.rt` and its mutants) took 2.0–2.6 s of CPU on the
 * 2-core machine, at the hang criterion's 2 s, before and after the path integrator alike; their
 * work is bounded, so fewer pixels keep them clear of the criterion, which stays as it is.
 */
const FUZZ_BUFFER_SIDE = 16;
/** Random rays per sample are capped too: they multiply the work without new code paths beyond the second. */
const FUZZ_RANDOM_RAYS = 2;

/** What went wrong with one case, or null when it passed. `kind` is what minimising keeps fixed. */
export interface CaseFault {
  readonly kind: 'throw' | 'range' | 'colour' | 'engines' | 'kernel' | 'slow' | 'hang';
  readonly detail: string;
}

/**
 * A texture for every path a scene names, so fuzzed scenes reach the texture code: a 3×2 image
 * with one transparent texel, or a load failure for paths containing "missing".
 */
function fuzzTextures(paths: readonly string[]): Map<string, TextureLoad> {
  const loads = new Map<string, TextureLoad>();
  for (const path of paths) {
    if (path.includes('missing')) {
      loads.set(path, { error: 'no such file (fuzz)' });
      continue;
    }
    const rgba = new Uint8Array(3 * 2 * 4);
    for (let i = 0; i < rgba.length; i++) rgba[i] = (i * 73 + path.length * 31) & 255;
    rgba[3] = 0;
    loads.set(path, { width: 3, height: 2, rgba });
  }
  return loads;
}

/** The mesh every fuzzed `mesh` path loads: a coarse sphere (80 triangles), one object for every case. */
const FUZZ_MESH = icosphere(1, 1);

/** A mesh for every path a scene names, so fuzzed scenes reach the mesh code, or a failure for paths containing "missing". */
function fuzzMeshes(paths: readonly string[]): Map<string, MeshLoad> {
  return new Map(paths.map((path): [string, MeshLoad] => [path, path.includes('missing') ? { error: 'no such file (fuzz)' } : { mesh: FUZZ_MESH, problems: [], unlisted: 0 }]));
}

/** The first way a diagnostic disagrees with its text, or null. */
export function diagnosticRangeFault(text: string, diagnostic: Diagnostic): string | null {
  const { from, to, line, column } = diagnostic;
  if (!(Number.isInteger(from) && Number.isInteger(to) && 0 <= from && from <= to && to <= text.length)) {
    return `range ${from}–${to} outside 0–${text.length}: ${diagnostic.message}`;
  }
  const before = text.slice(0, from);
  const expectedLine = before.split('\n').length;
  const expectedColumn = from - (before.lastIndexOf('\n') + 1) + 1;
  if (line !== expectedLine || column !== expectedColumn) {
    return `line:column ${line}:${column} for offset ${from}, expected ${expectedLine}:${expectedColumn}: ${diagnostic.message}`;
  }
  return null;
}

/**
 * The scene at a small size: the centre of its image (the eye and lens unchanged), fewer random
 * rays, and a supersampling of at most the buffer's side (at `highdef 65` even one pixel would be
 * 65×65 samples, each with a ray tree of up to MAX_TREE_RAYS: seconds of bounded work, not a hang).
 */
function shrink(scene: Scene): Scene {
  const u = Math.min(scene.supersample, FUZZ_BUFFER_SIDE);
  const side = (pixels: number) => Math.max(1, Math.min(pixels, Math.floor(FUZZ_BUFFER_SIDE / u)));
  return { ...scene, supersample: u, width: side(scene.width), height: side(scene.height), randomRays: Math.min(scene.randomRays, FUZZ_RANDOM_RAYS) };
}

/** Runs one case to its end; throws only when the product does. */
function runPipeline(text: string): CaseFault | null {
  // The hosts' pipeline (buildScene), with textures and meshes at hand: the requests come from a parse of its own.
  const { ast } = parse(text);
  const built = buildSceneWith(text, fuzzTextures(textureRequests(ast).map((r) => r.path)), fuzzMeshes(meshRequests(ast).map((r) => r.path)));
  for (const diagnostic of built.diagnostics) {
    const fault = diagnosticRangeFault(text, diagnostic);
    if (fault) return { kind: 'range', detail: fault };
  }
  // As in both hosts: any error, of either stage, and nothing is rendered.
  if (!built.scene) return null;
  const scene = shrink(built.scene);
  const packed = packScene(scene);
  const buffer = bufferSize(scene);
  return traceFaults(packed, buffer);
}

/**
 * Where a tile's non-finite colours are, for the fault's text: the first of its samples whose
 * first camera ray (through the probe) returns one, or that only later rays of its samples do.
 */
function nonFiniteWhere(probe: KernelProbe, tile: Tile): string {
  let found = '';
  forEachSample(tile, (x, y) => {
    if (found) return;
    const [r, g, b] = probe.trace(...probe.firstRay(x, y)).colour;
    if (!(Number.isFinite(r) && Number.isFinite(g) && Number.isFinite(b))) found = `: the first camera ray of sample (${x}, ${y}) returned (${r}, ${g}, ${b})`;
  });
  return found || ': not the first camera ray of a sample (the k×k, random or refine rays)';
}

/**
 * The faults of tracing a packed scene of `buffer`'s size: every tile traced by each build, whose
 * camera rays' colours must all be finite before they are clamped to bytes (the kernel's
 * `nonFiniteColours`); whose bytes and item ids must agree; and the same from a fresh tracer.
 */
export function traceFaults(packed: PackedScene, buffer: { readonly width: number; readonly height: number }): CaseFault | null {
  // The kernel's builds (every host traces with one of them) must agree, tile by tile.
  const [reference, ...others] = TRACE_ENGINES.map((engine) => ({ engine, tracer: createTileTracer(packed, engine) }));
  for (const tile of planTiles(buffer.width, buffer.height, refinesEdges(packed))) {
    const bytes = new Uint8Array(sampleCount(tile) * SAMPLE_BYTES);
    const ids = new Int32Array(sampleCount(tile));
    reference.tracer.traceTile(tile, bytes, ids);
    // Counted since the tracer was made: the first tile with any is the one returned.
    const nonFinite = reference.tracer.nonFiniteColours();
    if (nonFinite > 0) {
      const where = nonFiniteWhere(new KernelProbe(packed), tile);
      return { kind: 'colour', detail: `${nonFinite} camera ray${nonFinite === 1 ? '' : 's'} of the tile (${tile.x0}, ${tile.y0})–(${tile.x1}, ${tile.y1}) of pass ${tile.pass} had a colour that is not finite before clamping${where}` };
    }
    for (const { engine, tracer: other } of others) {
      const otherBytes = new Uint8Array(bytes.length);
      const otherIds = new Int32Array(ids.length);
      other.traceTile(tile, otherBytes, otherIds);
      if (other.nonFiniteColours() > 0) {
        return { kind: 'engines', detail: `${engine} traced ${other.nonFiniteColours()} non-finite colours in a tile of pass ${tile.pass}, ${reference.engine} none` };
      }
      const differs = otherBytes.findIndex((byte, i) => byte !== bytes[i]);
      if (differs >= 0) {
        return { kind: 'engines', detail: `${engine} traced byte ${differs} of a tile of pass ${tile.pass} as ${otherBytes[differs]}, ${reference.engine} as ${bytes[differs]}` };
      }
      const idDiffers = otherIds.findIndex((id, i) => id !== ids[i]);
      if (idDiffers >= 0) {
        return { kind: 'engines', detail: `${engine} gave sample ${idDiffers} of a tile of pass ${tile.pass} item ${otherIds[idDiffers]}, ${reference.engine} item ${ids[idDiffers]}` };
      }
    }
    const alone = new Uint8Array(bytes.length);
    createTileTracer(packed, reference.engine).traceTile(tile, alone);
    const differs = alone.findIndex((byte, i) => byte !== bytes[i]);
    if (differs >= 0) {
      return { kind: 'kernel', detail: `a fresh kernel traced byte ${differs} of a tile of pass ${tile.pass} as ${alone[differs]}, the one that traced the tiles before it as ${bytes[differs]}` };
    }
  }
  return null;
}

/** The longest a case may take before it counts as a hang (the criterion). */
export const CASE_TIME_LIMIT_MS = 2000;

/** A clock in milliseconds, to time a case by. */
export type CaseClock = () => number;

/**
 * CPU milliseconds this process has used, user and system: the clock of a case run on a
 * process's only JavaScript thread (the unit tests). Wall time would count whatever else the
 * machine runs (CI's other jobs, the test runner's other files), and a case that truly blows up
 * spends the CPU itself. Threads of one process share it, so they time cases by the wall.
 */
export const processCpuClock: CaseClock = () => {
  const { user, system } = process.cpuUsage();
  return (user + system) / 1000;
};

/**
 * Runs one case and reports its fault, if any: a throw, a bad range, a non-finite colour, or over
 * the time limit by `clock`.
 */
export function checkCase(text: string, clock: CaseClock = processCpuClock): CaseFault | null {
  const started = clock();
  let fault: CaseFault | null;
  try {
    fault = runPipeline(text);
  } catch (error) {
    fault = { kind: 'throw', detail: String((error as Error)?.stack ?? error) };
  }
  const ms = clock() - started;
  if (!fault && ms > CASE_TIME_LIMIT_MS) fault = { kind: 'slow', detail: `took ${ms.toFixed(0)} ms` };
  return fault;
}
