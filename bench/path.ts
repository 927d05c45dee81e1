/**
 * `npm run bench -- --path [--mitsuba] [--spp N] [--runs N] [--workers N] [SCENE.rt]`: the path
 * integrator's speed on the Cornell box (`scenes/cornell-box.rt`, or SCENE): the CLI engine's
 * samples per second (pixels × spp over a warm render's whole time, its first-sample passes
 * included) with `--workers` threads (2 by default). With `--mitsuba`, Mitsuba 3 `scalar_rgb`
 * renders the same scene, converted by scripts/reference/mitsuba-scene.ts, on as many threads, at
 * the same spp and path depth (`max_depth` = bounces + 1); its figure is its `render` call's
 * time (loading the scene left out, as ours leaves out loading and starting workers). The two
 * are run `--runs` times (3 by default), interleaved so that a change of load hits both; the
 * medians and their ratio are printed, then one JSON line. Python is the venv beside the
 * checkout (`../venv-ref`, as the README says) or MITSUBA_PYTHON; when it or mitsuba is missing,
 * the bench says so and measures the CLI alone.
 */

import { execFile } from 'node:child_process';
import { existsSync, mkdtempSync, writeFileSync } from 'node:fs';
import { cpus, loadavg, tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { promisify } from 'node:util';
import { loadSceneFile } from '../src/node/load-scene.ts';
import { createNodePool } from '../src/node/node-pool.ts';
import { renderOnPool } from '../src/node/render-file.ts';
import { mitsubaScene } from '../scripts/reference/mitsuba-scene.ts';
import { pathFacts } from '../scripts/reference/path-facts.ts';
import { isPathTraced, setSamplesPerPixel } from '../src/tracer/index.ts';
import { argumentTaker } from './bench-args.ts';
import { median } from './median.ts';

const run = promisify(execFile);
const root = resolve(import.meta.dirname, '..');
const args = process.argv.slice(2).filter((arg) => arg !== '--path');
const { option, flag } = argumentTaker(args);
const withMitsuba = flag('--mitsuba');
const workers = Number(option('--workers') ?? 2);
const runs = Number(option('--runs') ?? 3);
const sppOption = option('--spp');
const file = resolve(args[0] ?? join(root, 'scenes/cornell-box.rt'));
const python = process.env.MITSUBA_PYTHON ?? (existsSync(resolve(root, '../venv-ref/bin/python')) ? resolve(root, '../venv-ref/bin/python') : 'python3');

const loaded = await loadSceneFile(file);
if (!loaded.scene || !loaded.packed) {
  console.error(`${file}: ${loaded.diagnostics.map((d) => `${d.line}:${d.column} ${d.message}`).join('; ')}`);
  process.exit(1);
}
if (!isPathTraced(loaded.packed)) {
  console.error(`${file}: not path traced (it has no \`integrator path\`): this bench measures the path integrator`);
  process.exit(1);
}
const facts = pathFacts(loaded.packed)!;
const spp = sppOption ? Number(sppOption) : facts.samplesPerPixel;
const pixels = loaded.scene.width * loaded.scene.height;

/** Why Mitsuba cannot be measured here, or null when it can. */
async function mitsubaMissing(): Promise<string | null> {
  try {
    await run(python, ['-c', 'import mitsuba, drjit, numpy; mitsuba.set_variant("scalar_rgb")']);
    return null;
  } catch (error) {
    const text = String((error as { stderr?: string }).stderr || error).trim().split('\n').pop();
    return `no Mitsuba 3 scalar_rgb through ${python} (${text}); set MITSUBA_PYTHON to a Python that has mitsuba, drjit and numpy`;
  }
}

let xml: string | null = null;
let missing: string | null = null;
if (withMitsuba) {
  missing = await mitsubaMissing();
  if (!missing) {
    const scratch = mkdtempSync(join(tmpdir(), 'rt-bench-path-'));
    const converted = mitsubaScene(loaded.scene, loaded.packed, loaded.source, { spp }, 'scene');
    xml = join(scratch, 'scene.xml');
    writeFileSync(xml, converted.xml);
    for (const [name, bytes] of converted.files) writeFileSync(join(scratch, name), bytes);
  }
}

async function mitsubaSeconds(): Promise<number> {
  const { stdout } = await run(python, [join(root, 'scripts/reference/render_mitsuba.py'), xml!, '--bench', '--spp', String(spp), '--threads', String(workers)], {
    cwd: root,
  });
  return (JSON.parse(stdout.trim().split('\n').pop()!) as { seconds_render: number }).seconds_render;
}

console.log(
  `path tracing ${file}: ${loaded.scene.width}×${loaded.scene.height}, ${spp} spp, ${facts.bounces} bounces; ${workers} thread${workers === 1 ? '' : 's'} each side; ` +
    `${cpus()[0]?.model ?? 'unknown CPU'}, Node ${process.version}; load ${loadavg()[0].toFixed(2)}`,
);
if (withMitsuba && missing) console.log(`Mitsuba: not measured: ${missing}`);
const pool = createNodePool(workers);
const ours: number[] = [];
const theirs: number[] = [];
try {
  // A first render warms the workers and their code paths; it is not counted. The samples per
  // pixel are set once, before any worker holds the scene.
  setSamplesPerPixel(loaded.packed, spp);
  await renderOnPool(pool, loaded.packed);
  for (let i = 0; i < runs; i++) {
    const started = performance.now();
    await renderOnPool(pool, loaded.packed);
    ours.push((performance.now() - started) / 1000);
    if (xml) theirs.push(await mitsubaSeconds());
  }
} finally {
  pool.close();
}
const rate = (seconds: number) => (pixels * spp) / seconds;
const ourRate = rate(median(ours));
console.log(`CLI engine: ${(ourRate / 1e6).toFixed(3)} M samples/s (median of ${runs}: ${ours.map((s) => s.toFixed(2)).join(', ')} s)`);
let mitsubaRate: number | null = null;
if (theirs.length) {
  mitsubaRate = rate(median(theirs));
  console.log(`Mitsuba 3 scalar_rgb: ${(mitsubaRate / 1e6).toFixed(3)} M samples/s (median of ${runs}: ${theirs.map((s) => s.toFixed(2)).join(', ')} s)`);
  console.log(`CLI / Mitsuba: ${(ourRate / mitsubaRate).toFixed(2)}× Mitsuba's rate (target: at least 1)`);
}
console.log(`load at end ${loadavg()[0].toFixed(2)}`);
console.log(
  JSON.stringify({
    scene: file, width: loaded.scene.width, height: loaded.scene.height, spp, bounces: facts.bounces, workers, runs,
    secondsCli: ours, samplesPerSecondCli: ourRate,
    secondsMitsuba: theirs, samplesPerSecondMitsuba: mitsubaRate, ratio: mitsubaRate ? ourRate / mitsubaRate : null,
    mitsubaMissing: withMitsuba ? missing : undefined,
  }),
);
