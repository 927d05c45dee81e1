/**
 * `npm run bench -- --path-kernel [--quick]`: the path integrator's single-thread rate, samples
 * per second, of each engine on the Cornell-like box of the kernel's tests
 * (`tests/support/path-scenes.ts`: five walls, an emitting panel, two diffuse spheres), at 8
 * bounces, one sample of every pixel of its 64×64 tiles per call, as the accumulation passes ask
 * them. Median of several rounds, after a warm-up, by the wall clock and by the process's CPU
 * time (which a loaded machine distorts less); also prints the rays per sample.
 */

import { PATH_SUM_FIELDS } from '../src/tracer/layout.ts';
import { TRACE_ENGINES, createTileTracer, sampleBufferSize, type TraceEngine } from '../src/tracer/index.ts';
import { CORNELL_ITEMS, EVERY_PIXEL_PASS, cornellBox, pathScene } from '../tests/support/path-scenes.ts';
import { median } from './median.ts';
import { timed } from './timing.ts';

const quick = process.argv.includes('--quick');
const SIDE = 256;
const ROUNDS = quick ? 3 : 7;
const SAMPLES_PER_ROUND = quick ? 2 : 4;

function samplesPerSecond(engine: TraceEngine) {
  const packed = pathScene(cornellBox(SIDE), { items: CORNELL_ITEMS, bounces: 8 });
  const { width, height } = sampleBufferSize(packed);
  const tracer = createTileTracer(packed, engine);
  const sums = new Float64Array(64 * 64 * PATH_SUM_FIELDS);
  const ids = new Int32Array(64 * 64);
  let next = 0;
  const round = () => {
    const { wallMs, cpuMs } = timed(() => {
      for (let s = 0; s < SAMPLES_PER_ROUND; s++, next++) {
        for (let y0 = 0; y0 < height; y0 += 64) {
          for (let x0 = 0; x0 < width; x0 += 64) tracer.tracePathTile({ pass: EVERY_PIXEL_PASS, x0, y0, x1: Math.min(x0 + 64, width), y1: Math.min(y0 + 64, height) }, next, next + 1, sums, ids);
        }
      }
    });
    const samples = width * height * SAMPLES_PER_ROUND;
    return { wall: samples / (wallMs / 1000), cpu: samples / (cpuMs / 1000) };
  };
  round();
  const rates = Array.from({ length: ROUNDS }, round);
  const rays = tracer.rayCounts();
  return {
    engine,
    msamplesPerSecond: median(rates.map((r) => r.wall)) / 1e6,
    msamplesPerCpuSecond: median(rates.map((r) => r.cpu)) / 1e6,
    raysPerSample: (rays.camera + rays.shadow + rays.reflected + rays.transmitted) / rays.camera,
  };
}

const results = TRACE_ENGINES.map(samplesPerSecond);
for (const r of results) {
  console.log(`${r.engine.padEnd(6)} ${r.msamplesPerSecond.toFixed(3)} Msamples/s on one thread, ${r.msamplesPerCpuSecond.toFixed(3)} per CPU second (${r.raysPerSample.toFixed(2)} rays a sample)`);
}
console.log(JSON.stringify({ scene: `cornell-like ${SIDE}×${SIDE}, bounces 8`, results }));
