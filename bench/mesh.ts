/**
 * `npm run bench -- --mesh [--quick] [--runs N]`: triangle meshes on one thread.
 *
 * 1. Build: the binned-SAH hierarchy of the generated terrain of a million triangles
 *    (`terrain(707)`, 999 698 triangles), built afresh each run: ms (wall, and the process's CPU
 *    time, which waits on a busy machine do not count), and ms per million triangles.
 * 2. Pack: the whole scene with that mesh (its hierarchy kept, as a repack finds it), and the
 *    bytes of the mesh sections per triangle, with and without the hierarchy.
 * 3. Trace: a full 640×480 frame of the terrain (one light, so one shadow ray per hit) through
 *    the kernel's tiles on this thread, every pass, with rays/s.
 *
 * Figures are medians of the runs (default 3), with the best beside them. Prints a table, then
 * one JSON document.
 */

import { buildSceneWith } from '../src/scene-lang/index.ts';
import { createTileTracer, packScene, planTiles, sampleBufferSize, sampleCount, SAMPLE_BYTES, type PackedScene, type TraceEngine } from '../src/tracer/index.ts';
import { Header } from '../src/tracer/layout.ts';
import { buildMeshHierarchy, meshHierarchy } from '../src/tracer/pack/mesh-bvh.ts';
import { sceneViews } from '../src/tracer/pack/packed-scene.ts';
import { median } from './median.ts';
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
  const started = performance.now();
  for (const tile of tiles) tracer.traceTile(tile, bytes.subarray(0, sampleCount(tile) * SAMPLE_BYTES), ids.subarray(0, sampleCount(tile)));
  const ms = performance.now() - started;
  const rays = tracer.rayCounts();
  const total = rays.camera + rays.shadow + rays.reflected + rays.transmitted;
  return { ms, rays: total, mraysPerSecond: total / ms / 1000 };
}

const mesh = terrainMesh(side);
const triangles = mesh.triangles.length / 3;
const buildMs: number[] = [];
// The process's CPU time too: on a machine shared with other work, wall time counts the waits.
const buildCpuMs: number[] = [];
for (let run = 0; run < runs; run++) {
  const cpu = process.cpuUsage();
  const started = performance.now();
  buildMeshHierarchy(mesh);
  buildMs.push(performance.now() - started);
  const used = process.cpuUsage(cpu);
  buildCpuMs.push((used.user + used.system) / 1000);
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
const traces: Record<string, { ms: number; best: number; rays: number; mraysPerSecond: number }> = {};
for (const engine of engines) {
  const frames = Array.from({ length: runs }, () => traceFrame(packed, engine));
  const ms = median(frames.map((f) => f.ms));
  traces[engine] = { ms, best: Math.min(...frames.map((f) => f.ms)), rays: frames[0].rays, mraysPerSecond: frames[0].rays / ms / 1000 };
  console.log(`${engine}: 640×480 frame, every pass: ${ms.toFixed(0)} ms (best ${traces[engine].best.toFixed(0)}), ${frames[0].rays} rays, ${traces[engine].mraysPerSecond.toFixed(2)} Mrays/s`);
}
console.log(
  JSON.stringify({
    triangles,
    buildMs: buildMedian,
    buildMsPerMillion: buildMedian / (triangles / 1e6),
    buildCpuMs: buildCpuMedian,
    packMs,
    bytesPerTriangle: meshBytes / triangles,
    bytesPerTriangleWithoutHierarchy: (meshBytes - hierarchyBytes) / triangles,
    traces,
  }),
);
