/**
 * `npm run bench -- --mesh [--quick] [--runs N] [--embree [--python PATH]]`: triangle meshes on one thread.
 *
 * 1. Build: the binned-SAH hierarchy of the generated terrain of a million triangles
 *    (`terrain(707)`, 999 698 triangles), built afresh each run: ms (wall, and the process's CPU
 *    time, which waits on a busy machine do not count), and ms per million triangles.
 * 2. Pack: the whole scene with that mesh (its hierarchy kept, as a repack finds it), and the
 *    bytes of the mesh sections per triangle, with and without the hierarchy.
 * 3. Trace: a full 640×480 frame of the terrain (one light, so one shadow ray per hit) through
 *    the kernel's tiles on this thread, every pass, with rays/s.
 *
 * 4. With `--embree`: the same camera rays (the frame's, one per buffer sample) and shadow rays (one
 *    per hit, as `lightShare` of the kernel's integrator.ts makes them) through Embree 4 on one
 *    thread, by bench/embree.py with Python's `embreex`: its build and rays/s against ours, both
 *    the frame's (shading included) and our kernel's cast of the very rays Embree is given
 *    (`KernelRayCaster`: nearest-hit and any-hit queries alone, as Embree's are). The
 *    interpreter is `--python PATH`, else `$RT_PYTHON`, else ../venv-ref/bin/python beside the
 *    checkout when there is one, else `python3`; when it lacks embreex the bench says so.
 *
 * Figures are medians of the runs (default 3), with the best beside them. Prints a table, then
 * one JSON document.
 */

import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { buildSceneWith, type TriangleMesh } from '../src/scene-lang/index.ts';
import { createTileTracer, packScene, planTiles, sampleBufferSize, sampleCount, SAMPLE_BYTES, type PackedScene, type TraceEngine } from '../src/tracer/index.ts';
import { CAST_RAY_FIELDS, Header } from '../src/tracer/layout.ts';
import { buildMeshHierarchy, meshHierarchy } from '../src/tracer/pack/mesh-bvh.ts';
import { sceneViews } from '../src/tracer/pack/packed-scene.ts';
import { median } from './median.ts';
import { timed } from './timing.ts';
import { castOnce, frameRays, rayCaster } from './mesh-rays.ts';
import { terrainMesh, terrainScene } from './terrain.ts';

const args = process.argv.slice(2);
const quick = args.includes('--quick');
const runs = Number(args.includes('--runs') ? args[args.indexOf('--runs') + 1] : quick ? 1 : 3);
const side = quick ? 224 : 707;

function traceFrame(packed: PackedScene, engine: TraceEngine) {
  const { width, height } = sampleBufferSize(packed);
  const tracer = createTileTracer(packed, engine);
  const tiles = planTiles(width, height);
  const largest = Math.max(...tiles.map(sampleCount));
  const bytes = new Uint8Array(largest * SAMPLE_BYTES);
  const ids = new Int32Array(largest);
  const { wallMs: ms, cpuMs } = timed(() => {
    for (const tile of tiles) tracer.traceTile(tile, bytes.subarray(0, sampleCount(tile) * SAMPLE_BYTES), ids.subarray(0, sampleCount(tile)));
  });
  const rays = tracer.rayCounts();
  const total = rays.camera + rays.shadow + rays.reflected + rays.transmitted;
  return { ms, cpuMs, rays: total, mraysPerSecond: total / ms / 1000 };
}

const mesh = terrainMesh(side);
const triangles = mesh.triangles.length / 3;
const buildMs: number[] = [];
// The process's CPU time too: on a machine shared with other work, wall time counts the waits.
const buildCpuMs: number[] = [];
for (let run = 0; run < runs; run++) {
  const build = timed(() => buildMeshHierarchy(mesh));
  buildMs.push(build.wallMs);
  buildCpuMs.push(build.cpuMs);
}
meshHierarchy(mesh);
// The scene `npm run bench:browser` opens, with the generated mesh handed over as a host's loader would.
const meshPath = 'models/terrain.obj';
const scene = buildSceneWith(terrainScene(), undefined, new Map([[meshPath, { mesh, problems: [], unlisted: 0 }]])).scene!;
const packStarted = performance.now();
const packed = packScene(scene);
const packMs = performance.now() - packStarted;
const header = sceneViews(packed).header;
const meshBytes = header[Header.MeshDataBytes];
const hierarchy = meshHierarchy(mesh);
const hierarchyBytes = hierarchy.nodes.byteLength;

console.log(`Meshes, one thread, terrain of ${triangles} triangles (${mesh.positions.length / 3} vertices), Node ${process.version}`);
const buildMedian = median(buildMs);
const buildCpuMedian = median(buildCpuMs);
console.log(
  `hierarchy build: ${buildMedian.toFixed(0)} ms (best ${Math.min(...buildMs).toFixed(0)}; CPU ${buildCpuMedian.toFixed(0)} ms), ` +
    `${(buildMedian / (triangles / 1e6)).toFixed(0)} ms per million triangles, ${hierarchy.nodeCount} nodes`,
);
console.log(`pack (hierarchy kept): ${packMs.toFixed(0)} ms`);
console.log(
  `mesh sections: ${(meshBytes / triangles).toFixed(1)} bytes per triangle, ${((meshBytes - hierarchyBytes) / triangles).toFixed(1)} without the hierarchy (${(hierarchyBytes / triangles).toFixed(1)})`,
);
const engines: TraceEngine[] = args.includes('--engines') ? ['simd', 'scalar', 'js'] : ['simd'];
const traces: Record<string, { ms: number; best: number; cpuMs: number; rays: number; mraysPerSecond: number }> = {};
for (const engine of engines) {
  const frames = Array.from({ length: runs }, () => traceFrame(packed, engine));
  const ms = median(frames.map((f) => f.ms));
  const cpuMs = median(frames.map((f) => f.cpuMs));
  traces[engine] = { ms, best: Math.min(...frames.map((f) => f.ms)), cpuMs, rays: frames[0].rays, mraysPerSecond: frames[0].rays / ms / 1000 };
  console.log(
    `${engine}: 640×480 frame, every pass: ${ms.toFixed(0)} ms (best ${traces[engine].best.toFixed(0)}; CPU ${cpuMs.toFixed(0)} ms), ` +
      `${frames[0].rays} rays, ${traces[engine].mraysPerSecond.toFixed(2)} Mrays/s`,
  );
}
const embree = args.includes('--embree') ? compareWithEmbree(packed, mesh, traces.simd) : undefined;
console.log(
  JSON.stringify({
    triangles,
    buildMs: buildMedian,
    buildMsPerMillion: buildMedian / (triangles / 1e6),
    buildCpuMs: buildCpuMedian,
    packMs,
    bytesPerTriangle: meshBytes / triangles,
    bytesPerTriangleWithoutHierarchy: (meshBytes - hierarchyBytes) / triangles,
    hierarchyBytesPerTriangle: hierarchyBytes / triangles,
    traces,
    embree,
  }),
);

/** The interpreter to run bench/embree.py with (see the header). */
function python(): string {
  const named = args.includes('--python') ? args[args.indexOf('--python') + 1] : process.env.RT_PYTHON;
  if (named) return named;
  const beside = resolve(import.meta.dirname, '../../venv-ref/bin/python');
  return existsSync(beside) ? beside : 'python3';
}

/**
 * Writes the mesh and the frame's camera and shadow rays for bench/embree.py, runs it, and prints
 * its figures against ours (`ours`: the simd engine's frame).
 */
function compareWithEmbree(packed: PackedScene, mesh: TriangleMesh, ours: { ms: number; cpuMs: number; rays: number; mraysPerSecond: number }) {
  const rays = frameRays(packed);
  const camera = new Float32Array(rays.camera);
  const shadow = new Float32Array(rays.shadow);
  const cast = castOurs(packed, rays.camera, rays.shadow);
  const scratch = mkdtempSync(join(tmpdir(), 'rt-embree-'));
  const interpreter = python();
  try {
    writeFileSync(join(scratch, 'vertices.f32'), new Float32Array(mesh.positions));
    writeFileSync(join(scratch, 'triangles.u32'), new Uint32Array(mesh.triangles));
    writeFileSync(join(scratch, 'camera.f32'), camera);
    writeFileSync(join(scratch, 'shadow.f32'), shadow);
    let output: string;
    try {
      output = execFileSync(interpreter, [resolve(import.meta.dirname, 'embree.py'), scratch, String(Math.max(3, runs))], { encoding: 'utf8' });
    } catch (error) {
      const failed = error as { stdout?: string; message: string };
      output = failed.stdout || JSON.stringify({ error: `${interpreter} could not run bench/embree.py: ${failed.message.split('\n')[0]}` });
    }
    const result = JSON.parse(output.trim().split('\n').pop()!) as {
      error?: string; buildMs: number; mraysPerSecond: number; ms: number; bestMs: number; cameraMs: number; shadowMs: number; cpuMs: number; cameraRays: number; shadowRays: number; cameraHits: number; shadowBlocked: number;
    };
    if (result.error) {
      console.log(`embree: not compared: ${result.error} (interpreter ${interpreter}; name another with --python PATH or RT_PYTHON)`);
      return { ...result, cast };
    }
    console.log(
      `embree (${interpreter}, one thread): build ${result.buildMs.toFixed(0)} ms against our ${buildMedian.toFixed(0)}; ` +
        `${result.cameraRays} camera and ${result.shadowRays} shadow rays (the frame traced ${ours.rays}) in ${result.ms.toFixed(0)} ms (best ${result.bestMs.toFixed(0)}; camera ${result.cameraMs.toFixed(0)}, shadow ${result.shadowMs.toFixed(0)}), ` +
        `${result.cameraHits} hits, ${result.shadowBlocked} blocked: ${result.mraysPerSecond.toFixed(2)} Mrays/s`,
    );
    console.log(
      `  against our frame (shading included): ${ours.mraysPerSecond.toFixed(2)} Mrays/s, ${(result.mraysPerSecond / ours.mraysPerSecond).toFixed(2)}× slower ` +
        `(by CPU time, ${result.cpuMs.toFixed(0)} ms against our ${ours.cpuMs.toFixed(0)}: ${(ours.cpuMs / result.cpuMs).toFixed(2)}×)`,
    );
    console.log(
      `  against our cast of the same rays (intersection only, simd): ${cast.ms.toFixed(0)} ms (best ${cast.bestMs.toFixed(0)}; camera ${cast.cameraMs.toFixed(0)}, shadow ${cast.shadowMs.toFixed(0)}), ` +
        `${cast.cameraHits} hits, ${cast.shadowBlocked} blocked: ${cast.mraysPerSecond.toFixed(2)} Mrays/s, ${(result.mraysPerSecond / cast.mraysPerSecond).toFixed(2)}× slower ` +
        `(by CPU time, ${result.cpuMs.toFixed(0)} ms against our ${cast.cpuMs.toFixed(0)}: ${(cast.cpuMs / result.cpuMs).toFixed(2)}×)`,
    );
    return { ...result, interpreter, cast, ratio: result.mraysPerSecond / ours.mraysPerSecond, cpuRatio: ours.cpuMs / result.cpuMs, castRatio: result.mraysPerSecond / cast.mraysPerSecond, castCpuRatio: cast.cpuMs / result.cpuMs };
  } finally {
    rmSync(scratch, { recursive: true, force: true });
  }
}

/**
 * Our kernel on the rays Embree is given, with no shading (`KernelRayCaster`, simd): the camera
 * rays as nearest-hit queries and the shadow rays as any-hit ones, as Embree's are; medians of
 * the runs (at least 3, as bench/embree.py's), with how many hit and were blocked.
 */
function castOurs(packed: PackedScene, camera: Float64Array, shadow: Float64Array) {
  const caster = rayCaster(packed, camera, shadow);
  const casts = Array.from({ length: Math.max(3, runs) }, () => castOnce(caster, camera, shadow));
  const cameraMs = casts.map((c) => c.cameraMs);
  const shadowMs = casts.map((c) => c.shadowMs);
  const cpuMs = casts.map((c) => c.cpuMs);
  const cameraHits = casts[0].cameraAnswers.filter((t) => t >= 0).length;
  const shadowBlocked = casts[0].shadowAnswers.filter((b) => b > 0).length;
  const totals = cameraMs.map((c, k) => c + shadowMs[k]);
  const ms = median(totals);
  const rays = (camera.length + shadow.length) / CAST_RAY_FIELDS;
  return { ms, bestMs: Math.min(...totals), cameraMs: median(cameraMs), shadowMs: median(shadowMs), cpuMs: median(cpuMs), cameraHits, shadowBlocked, rays, mraysPerSecond: rays / ms / 1000 };
}
