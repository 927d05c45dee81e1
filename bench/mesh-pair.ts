/**
 * `npm run bench -- --mesh-against DIR [--rounds N] [--quick]`: the terrain's cast of camera and
 * shadow rays (bench/mesh.ts's intersection-only figure, the one set against Embree) through this
 * tree's kernel and through an older checkout's at DIR (its node_modules installed and its kernel
 * built), paired: each tree builds and packs the terrain with its own code (the packed layouts may
 * differ), both cast the very same rays, alternating within each round so that a shared machine's
 * load falls on both alike, and their answers must be the same numbers. Prints the medians of
 * each tree's Mrays/s (by the clock and by CPU time) and their ratio, with the load average, then
 * one JSON document.
 *
 * `--chunks N` also casts each batch in N parts, the two trees alternating part by part (a part
 * is a few milliseconds, so a swing in the load of a shared machine falls on both alike), and
 * prints the median of the parts' base ÷ new times for the camera and the shadow rays: steadier
 * than whole casts when other work shares the machine (the parts' answers are held equal too),
 * but each part starts in caches the other tree has just filled, so its ratio is not the whole
 * cast's (1.15 and 1.19 against 1.09 at load 3): it tells which way a change goes on a loaded
 * machine; the whole casts give the figure.
 */

import { loadavg } from 'node:os';
import { buildSceneWith } from '../src/scene-lang/index.ts';
import { packScene } from '../src/tracer/index.ts';
import { CAST_RAY_FIELDS } from '../src/tracer/layout.ts';
import { median } from './median.ts';
import { roundOrder, timed } from './timing.ts';
import { castOnce, frameRays, rayCaster, type RayCaster } from './mesh-rays.ts';
import { terrainMesh, terrainScene } from './terrain.ts';
import { argumentTaker } from './bench-args.ts';
import { baseCheckout } from './base-checkout.ts';

const args = process.argv.slice(2);
const { option } = argumentTaker(args);
const checkout = await baseCheckout('--mesh-against', option('--mesh-against'), ['src/scene-lang/index.ts', 'src/tracer/index.ts', 'bench/terrain.ts']);
const baseDir = checkout.dir;
const rounds = Number(option('--rounds') ?? 9);
const chunks = Number(option('--chunks') ?? 0);
const side = args.includes('--quick') ? 224 : undefined;
/** What this bench takes from the older tree's scene language, tracer and terrain. */
type BaseModules = [
  { buildSceneWith: typeof buildSceneWith },
  { packScene(scene: unknown): unknown; KernelRayCaster: new (packed: unknown, rays: number, engine: 'simd') => RayCaster },
  { terrainMesh: typeof terrainMesh; terrainScene: typeof terrainScene },
];
const [baseLanguage, baseTracer, baseTerrain] = checkout.modules as BaseModules;

/** A tree's terrain scene, packed by that tree. */
function packTerrain(
  language: { buildSceneWith: typeof buildSceneWith },
  pack: (scene: unknown) => unknown,
  terrain: { terrainMesh: typeof terrainMesh; terrainScene: typeof terrainScene },
) {
  const mesh = terrain.terrainMesh(side);
  const scene = language.buildSceneWith(terrain.terrainScene(), undefined, new Map([['models/terrain.obj', { mesh, problems: [], unlisted: 0 }]])).scene!;
  return pack(scene);
}
const packed = packTerrain({ buildSceneWith }, packScene as (scene: unknown) => unknown, { terrainMesh, terrainScene }) as ReturnType<typeof packScene>;
const basePacked = packTerrain(baseLanguage, baseTracer.packScene, baseTerrain);
const { camera, shadow } = frameRays(packed);
const rays = (camera.length + shadow.length) / CAST_RAY_FIELDS;
const casters: Record<'new' | 'base', RayCaster> = {
  new: rayCaster(packed, camera, shadow),
  base: new baseTracer.KernelRayCaster(basePacked, Math.max(camera.length, shadow.length) / CAST_RAY_FIELDS, 'simd'),
};
const same = (a: Float64Array, b: Float64Array) => a.length === b.length && a.every((x, i) => Object.is(x, b[i]));
const load = [loadavg()[0]];
const times = { new: { wall: [] as number[], cpu: [] as number[] }, base: { wall: [] as number[], cpu: [] as number[] } };
const partRatios = { camera: [] as number[], shadow: [] as number[] };

/** Casts `rays` in `chunks` parts through both trees, alternating part by part, keeping each part's base ÷ new time. */
function castInParts(round: number, rays: Float64Array, isShadow: boolean, ratios: number[]): void {
  const count = rays.length / CAST_RAY_FIELDS;
  const step = Math.ceil(count / chunks);
  for (let part = 0; part * step < count; part++) {
    const partRays = rays.subarray(part * step * CAST_RAY_FIELDS, Math.min(count, (part + 1) * step) * CAST_RAY_FIELDS);
    const ms = { new: 0, base: 0 };
    const answers: Partial<Record<'new' | 'base', Float64Array>> = {};
    for (const tree of roundOrder(round + part, ['new', 'base'] as const)) {
      const n = casters[tree].load(partRays);
      ms[tree] = timed(() => casters[tree].cast(n, isShadow)).wallMs;
      answers[tree] = casters[tree].answers(n);
    }
    if (!same(answers.new!, answers.base!)) throw new Error('the two trees answer the same rays differently');
    if (round >= 0) ratios.push(ms.base / ms.new);
  }
}

console.log(`terrain cast, this tree against ${baseDir}: ${camera.length / CAST_RAY_FIELDS} camera and ${shadow.length / CAST_RAY_FIELDS} shadow rays, simd, one thread, ${rounds} rounds, Node ${process.version}`);
for (let round = -1; round < rounds; round++) {
  const casts = roundOrder(round, ['new', 'base'] as const).map((tree) => ({ tree, ...castOnce(casters[tree], camera, shadow) }));
  if (!same(casts[0].cameraAnswers, casts[1].cameraAnswers) || !same(casts[0].shadowAnswers, casts[1].shadowAnswers)) throw new Error('the two trees answer the same rays differently');
  // Round −1 warms both up and is not counted.
  if (round < 0) continue;
  for (const cast of casts) {
    times[cast.tree].wall.push(cast.cameraMs + cast.shadowMs);
    times[cast.tree].cpu.push(cast.cpuMs);
  }
  if (chunks > 0) {
    castInParts(round, camera, false, partRatios.camera);
    castInParts(round, shadow, true, partRatios.shadow);
  }
  load.push(loadavg()[0]);
}
const mrays = (ms: number) => rays / ms / 1000;
const figures = Object.fromEntries(
  (['new', 'base'] as const).map((tree) => [tree, { ms: median(times[tree].wall), cpuMs: median(times[tree].cpu), mraysPerSecond: mrays(median(times[tree].wall)), cpuMraysPerSecond: mrays(median(times[tree].cpu)) }]),
) as Record<'new' | 'base', { ms: number; cpuMs: number; mraysPerSecond: number; cpuMraysPerSecond: number }>;
const pairedRatios = times.new.wall.map((ms, k) => times.base.wall[k] / ms);
for (const tree of ['new', 'base'] as const) {
  const f = figures[tree];
  console.log(`${tree.padEnd(5)} ${f.ms.toFixed(0)} ms (CPU ${f.cpuMs.toFixed(0)}): ${f.mraysPerSecond.toFixed(2)} Mrays/s (by CPU time ${f.cpuMraysPerSecond.toFixed(2)})`);
}
console.log(
  `new ÷ base speed: ${(figures.new.mraysPerSecond / figures.base.mraysPerSecond).toFixed(3)} (CPU ${(figures.new.cpuMraysPerSecond / figures.base.cpuMraysPerSecond).toFixed(3)}; ` +
    `median of the rounds' ratios ${median(pairedRatios).toFixed(3)}); load ${Math.min(...load).toFixed(2)}–${Math.max(...load).toFixed(2)}`,
);
if (chunks > 0) {
  console.log(
    `part by part (${chunks} parts a batch, ${partRatios.camera.length + partRatios.shadow.length} pairs): base ÷ new time, median: ` +
      `camera ${median(partRatios.camera).toFixed(3)}, shadow ${median(partRatios.shadow).toFixed(3)}`,
  );
}
console.log(JSON.stringify({ bench: 'mesh-against', base: baseDir, rounds, rays, figures, times, pairedRatios, load, ...(chunks > 0 ? { chunks, partRatios } : {}) }));
