/**
 * `npm run bench -- --sampling [SCENE.rt] [--workers N] [--figure OUT.png]`: the cost of each
 * sampling strategy on one scene (by default `scenes/sampling.rt`), rendered with the CLI engine
 * with the scene's `sampling` set to each strategy in turn (its `highdef` and threshold as
 * written). For each: camera and all rays, the warm render's milliseconds (median of three), and
 * how far its image is from a reference (jittered 8×8, 64 rays a pixel) as the mean absolute
 * difference per channel in 1/255 steps; for adaptive, the share of pixels the refine pass
 * refined. `--figure` writes the strategies' images side by side, in the table's order, as the
 * 2012 report's figure did.
 */

import { readFileSync, writeFileSync } from 'node:fs';
import { availableParallelism } from 'node:os';
import { resolve } from 'node:path';
import { loadSceneText } from '../src/node/load-scene.ts';
import { createNodePool } from '../src/node/node-pool.ts';
import { encodePng, type RgbaImage } from '../src/node/png.ts';
import { renderOnPool, type RenderResult } from '../src/node/render-file.ts';
import { SAMPLING_STRATEGIES } from '../src/scene-lang/index.ts';
import { REFINE_PASS, planTiles, sampleBufferSize, samplingSetup, type PackedScene } from '../src/tracer/index.ts';
import { HEADER_FIELDS } from '../src/tracer/layout.ts';
import { argumentTaker } from './bench-args.ts';
import { median } from './median.ts';

const args = process.argv.slice(2).filter((arg) => arg !== '--sampling');
const { option } = argumentTaker(args);
const workers = Number(option('--workers') ?? availableParallelism());
const figure = option('--figure');
const file = resolve(args[0] ?? resolve(import.meta.dirname, '../scenes/sampling.rt'));
const source = readFileSync(file, 'utf8');
const RUNS = 3;

/** The scene's text with its `global` block's `sampling` line set to `strategy` (added if absent). */
function withSampling(text: string, strategy: string, highdef?: string): string {
  let out = /^\s*sampling\s+\w+/m.test(text) ? text.replace(/^(\s*)sampling\s+\w+/m, `$1sampling ${strategy}`) : text.replace(/global\s*\{/, `global\n{\n  sampling ${strategy}`);
  if (highdef) out = out.replace(/^(\s*)highdef\s+[^\n#]+/m, `$1highdef ${highdef}`);
  return out;
}

async function load(text: string): Promise<PackedScene> {
  const loaded = await loadSceneText(text, file);
  if (!loaded.packed) throw new Error(`${file}: ${loaded.diagnostics.map((d) => `${d.line}:${d.column} ${d.message}`).join('; ')}`);
  return loaded.packed;
}

/** Mean |a − b| over the RGB channels, in 1/255 steps. */
function meanDifference(a: RgbaImage, b: RgbaImage): number {
  let sum = 0;
  for (let i = 0; i < a.data.length; i += 4) sum += Math.abs(a.data[i] - b.data[i]) + Math.abs(a.data[i + 1] - b.data[i + 1]) + Math.abs(a.data[i + 2] - b.data[i + 2]);
  return sum / ((a.data.length / 4) * 3);
}

/** The share of pixels an adaptive render refined, from its camera rays (see the sampling tests' count). */
function refinedShare(packed: PackedScene, cameraRays: number): number {
  const { width, height } = sampleBufferSize(packed);
  const k = samplingSetup(new Float64Array(packed.buffer, packed.byteOffset, HEADER_FIELDS)).grid;
  const bordered = planTiles(width, height, true)
    .filter((tile) => tile.pass === REFINE_PASS)
    .reduce((sum, t) => sum + (Math.min(width, t.x1 + 1) - Math.max(0, t.x0 - 1)) * (Math.min(height, t.y1 + 1) - Math.max(0, t.y0 - 1)), 0);
  return (cameraRays - width * height - bordered) / (k * k) / (width * height);
}

const pool = createNodePool(workers);
try {
  const reference = (await renderOnPool(pool, await load(withSampling(source, 'jittered', '8')))).image;
  console.log(`sampling strategies on ${file}, CLI engine, ${workers} worker thread${workers === 1 ? '' : 's'} (median of ${RUNS} warm renders)`);
  console.log(`${'sampling'.padEnd(10)}${'camera rays'.padStart(13)}${'all rays'.padStart(11)}${'ms'.padStart(7)}${'vs 8×8'.padStart(8)}  notes`);
  const rows = [];
  const images: RgbaImage[] = [];
  for (const strategy of SAMPLING_STRATEGIES) {
    const packed = await load(withSampling(source, strategy));
    await renderOnPool(pool, packed);
    const runs: RenderResult[] = [];
    for (let i = 0; i < RUNS; i++) runs.push(await renderOnPool(pool, packed));
    const last = runs[runs.length - 1];
    const rays = last.rays;
    const all = rays.camera + rays.shadow + rays.reflected + rays.transmitted;
    const ms = median(runs.map((run) => run.msTotal));
    const difference = meanDifference(last.image, reference);
    const setup = samplingSetup(new Float64Array(packed.buffer, packed.byteOffset, HEADER_FIELDS));
    const notes = setup.refines ? `refined ${(100 * refinedShare(packed, rays.camera)).toFixed(1)}% of pixels` : '';
    rows.push({ strategy, cameraRays: rays.camera, rays: all, ms: Math.round(ms), meanDifference: +difference.toFixed(2), notes });
    images.push(last.image);
    console.log(`${strategy.padEnd(10)}${String(rays.camera).padStart(13)}${String(all).padStart(11)}${String(Math.round(ms)).padStart(7)}${difference.toFixed(2).padStart(8)}  ${notes}`);
  }
  if (figure) {
    writeFileSync(figure, encodePng(sideBySide(images, 4)));
    console.log(`(the strategies side by side, ${SAMPLING_STRATEGIES.join(', ')}: ${figure})`);
  }
  console.log(JSON.stringify({ bench: 'sampling', file, workers, runs: RUNS, strategies: rows }));
} finally {
  pool.close();
}

/** The images in a row, `gap` white pixels apart. */
function sideBySide(row: readonly RgbaImage[], gap: number): RgbaImage {
  const height = Math.max(...row.map((image) => image.height));
  const width = row.reduce((sum, image) => sum + image.width, 0) + gap * (row.length - 1);
  const data = new Uint8Array(width * height * 4).fill(255);
  let left = 0;
  for (const image of row) {
    for (let y = 0; y < image.height; y++) data.set(image.data.subarray(y * image.width * 4, (y + 1) * image.width * 4), (y * width + left) * 4);
    left += image.width + gap;
  }
  return { width, height, data };
}
