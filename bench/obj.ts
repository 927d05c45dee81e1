/**
 * `npm run bench -- --obj [--runs N]`: the OBJ reader on the benchmark's million-triangle terrain
 * (bench/terrain.ts), in this one Node process and thread: the whole load of a host (bytes →
 * text → mesh, `readObjFile`) and the parse of the text alone, for the file with `v/vt/vn`
 * corners and for one with plain `v` corners, whose normals the reader computes (angle-weighted).
 * Prints medians of several runs and the time per million triangles (the target is ≤ 1.0 s), as
 * wall time and as this process's CPU time (less moved by other work on a shared machine).
 */

import { readFileSync, statSync } from 'node:fs';
import { parseObj, readObjFile } from '../src/meshes/obj.ts';
import { median } from './median.ts';
import { timed } from './timing.ts';
import { terrainObj } from './terrain.ts';

const args = process.argv.slice(2);
const runsAt = args.indexOf('--runs');
const RUNS = runsAt >= 0 ? Number(args[runsAt + 1]) : 5;

const variants = [
  { name: 'v/vt/vn corners', file: terrainObj('terrain.obj') },
  { name: 'v corners (normals computed)', file: terrainObj('terrain-plain.obj', { normals: false, uvs: false }) },
];

console.log(`OBJ reader, one thread, Node ${process.version}, median of ${RUNS} runs`);
const results = [];
for (const { name, file } of variants) {
  const bytes = readFileSync(file);
  const text = bytes.toString('latin1');
  const load: number[] = [];
  const loadCpu: number[] = [];
  const parse: number[] = [];
  let triangles = 0;
  for (let run = 0; run < RUNS; run++) {
    const { value: loaded, wallMs, cpuMs } = timed(() => readObjFile(bytes));
    load.push(wallMs);
    loadCpu.push(cpuMs);
    const started = performance.now();
    parseObj(text);
    parse.push(performance.now() - started);
    triangles = loaded.mesh!.triangles.length / 3;
  }
  const perMillion = (ms: number) => (ms / (triangles / 1e6)).toFixed(0);
  const result = { name, file, megabytes: statSync(file).size / 1e6, triangles, loadMs: median(load), loadCpuMs: median(loadCpu), parseMs: median(parse) };
  results.push(result);
  console.log(
    `${name.padEnd(30)} ${result.megabytes.toFixed(1)} MB, ${triangles} triangles: load ${result.loadMs.toFixed(0)} ms ` +
      `(${perMillion(result.loadMs)} ms per million triangles; CPU ${perMillion(result.loadCpuMs)} ms), parse of the text ${result.parseMs.toFixed(0)} ms`,
  );
}
console.log(JSON.stringify({ bench: 'obj', runs: RUNS, node: process.version, results }, null, 1));
