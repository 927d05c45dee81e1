/**
 * `npm run bench [-- --quick] [-- --workers N]`: the CLI engine over the 2012 corpus (when
 * ../shared/conformance is present), the project's scenes, the optics scenes with and without their
 * keys (what refraction and soft shadows cost), the growing sphere series and one 4096×4096 render.
 * Prints a table, then one JSON document with every figure. The benches of their own (`-- --kernel`,
 * `-- --mesh [--embree]`, `-- --language`, the paired `-- --…-against DIR` and the rest) are the
 * table `BENCHES` below; `npm run bench -- --list` prints it.
 */

import { execFile } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, readdirSync, writeFileSync } from 'node:fs';
import { availableParallelism, cpus, tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { promisify } from 'node:util';
import { SPHERE_SERIES, sphereSeriesScene } from './sphere-series.ts';

const run = promisify(execFile);
const root = resolve(import.meta.dirname, '..');
const corpus = process.env.RT_CONFORMANCE_DIR ?? resolve(root, '../shared/conformance');
const args = process.argv.slice(2);
/**
 * The benches of their own: the first of these options given runs its module instead of the corpus
 * table below, and exits. `npm run bench -- --list` prints them.
 */
const BENCHES: readonly (readonly [option: string, module: string, what: string])[] = [
  ['--kernel', './kernel.ts', "the tracing kernel's own: hit tests and single-thread tiles"],
  ['--engines', './engines.ts', 'the trace engines against one another over the corpus, paired'],
  ['--against-base', './against-base.ts', "the `js` engine against an older checkout's hand-written JavaScript tracer"],
  ['--batch', './batch.ts', 'the whole `rt-render --out-dir` and `check` commands over the corpus against the sum of warm renders'],
  ['--path', './path.ts', "the path integrator's samples per second on the Cornell box, against Mitsuba 3's (`--mitsuba`)"],
  ['--parse-against', './parse-pair.ts', "the sphere series' parse by this tree's parser and DIR's, paired"],
  ['--mesh-against', './mesh-pair.ts', "the terrain's cast through this tree's kernel and DIR's, paired"],
  ['--mesh', './mesh.ts', "triangle meshes: the terrain's hierarchy build, packing and a frame (`--embree`: against Embree 4)"],
  ['--mesh-build-against', './mesh-build-pair.ts', "the terrain's hierarchy build against DIR's, alternating"],
  ['--pack-against', './pack-pair.ts', "the sphere series' pack and repacks against DIR's, alternating"],
  ['--sampling', './sampling.ts', 'the cost of each sampling strategy on one scene (scenes/sampling.rt)'],
  ['--obj', './obj.ts', 'the OBJ reader on the million-triangle terrain'],
  ['--path-kernel', './path-kernel.ts', "the path integrator's single-thread samples per second, per engine"],
  ['--scaling', './scaling.ts', 'the corpus on 1 worker thread against 2, interleaved'],
  ['--language', './language.ts', "the scene pipeline's stages (parse, compile, pack, an edit) on the sphere series"],
];
if (args.includes('--list')) {
  for (const [option, module, what] of BENCHES) console.log(`${option.padEnd(22)} ${what} (bench/${module.slice(2)})`);
  process.exit(0);
}
const chosen = BENCHES.find(([option]) => args.includes(option));
if (chosen) {
  await import(chosen[1]);
  process.exit(process.exitCode ?? 0);
}
const quick = args.includes('--quick');
const workersArg = args.indexOf('--workers');
const workers = workersArg >= 0 ? Number(args[workersArg + 1]) : availableParallelism();
if (args.includes('--povray')) {
  // The POV-Ray comparison is a bench of its own (bench/povray.ts): run it alone and stop.
  await (await import('./povray.ts')).runPovrayBench(args);
  process.exit(0);
}

interface Case {
  readonly group: string;
  readonly name: string;
  readonly file: string;
  /** The 2012 program's time for the scene, where known. */
  readonly ms2012?: number;
}

const scratch = mkdtempSync(join(tmpdir(), 'rt-bench-'));
const cases: Case[] = [];
if (existsSync(join(corpus, 'scenes'))) {
  const timings = JSON.parse(readFileSync(join(corpus, 'timings.json'), 'utf8')) as { scenes: { name: string; ms_total: number }[] };
  for (const f of readdirSync(join(corpus, 'scenes')).filter((f) => f.endsWith('.rt')).sort()) {
    const name = f.slice(0, -3);
    cases.push({ group: 'corpus', name, file: join(corpus, 'scenes', f), ms2012: timings.scenes.find((s) => s.name === name)?.ms_total });
  }
} else {
  console.error(`(no corpus at ${corpus}: its scenes are left out)`);
}
for (const f of readdirSync(join(root, 'scenes')).filter((f) => f.endsWith('.rt')).sort()) {
  cases.push({ group: 'project', name: f.slice(0, -3), file: join(root, 'scenes', f) });
}
for (const count of quick ? SPHERE_SERIES.slice(0, 3) : SPHERE_SERIES) {
  const file = join(scratch, `spheres-${count}.rt`);
  writeFileSync(file, sphereSeriesScene(count));
  cases.push({ group: 'sphere series', name: `spheres-${count}`, file });
}
// The cost of the optics: each optics scene as written, and without its keys (straight-through
// transparency for refraction.rt, point lights for soft-shadows.rt), the same scene otherwise.
const OPTICS_KEYS: Record<string, RegExp> = { refraction: /^\s*refract_index\b.*$/gm, 'soft-shadows': /^\s*(size|samples)\b.*$/gm };
for (const [name, keys] of Object.entries(OPTICS_KEYS)) {
  const text = readFileSync(join(root, 'scenes', `${name}.rt`), 'utf8');
  const without = join(scratch, `${name}-without-keys.rt`);
  writeFileSync(without, text.replace(keys, ''));
  cases.push({ group: 'optics', name, file: join(root, 'scenes', `${name}.rt`) });
  cases.push({ group: 'optics', name: `${name}-without-keys`, file: without });
}
if (!quick) {
  // The welcome scene (which has no textures) at 4096×4096, for the peak-memory target.
  const file = join(scratch, 'welcome-4096.rt');
  const welcome = readFileSync(join(root, 'scenes', 'welcome.rt'), 'utf8');
  writeFileSync(file, welcome.replace(/width\s+\d+/, 'width 4096').replace(/height\s+\d+/, 'height 4096'));
  cases.push({ group: 'large', name: 'welcome-4096', file });
}

interface Measurement {
  file: string;
  width: number;
  height: number;
  samples: number;
  items: number;
  rays: { camera: number; shadow: number; reflected: number; transmitted: number; total: number };
  msFirstPass: number;
  msTotal: number;
  msTotalCold: number;
  mraysPerSecondPerWorker: number;
  peakMB: number;
  error?: string;
}

const results: (Case & Partial<Measurement>)[] = [];
const pad = (text: string | number, width: number) => String(text).padStart(width);
console.log(`CLI engine, ${workers} worker thread${workers === 1 ? '' : 's'}, ${cpus()[0]?.model ?? 'unknown CPU'}, Node ${process.version}`);
console.log('(first and total: the second render of each scene, as the app\'s warm runs; cold: the first)');
console.log(`${'group'.padEnd(14)}${'scene'.padEnd(30)}${pad('size', 11)}${pad('items', 7)}${pad('Mrays', 8)}${pad('first ms', 9)}${pad('total ms', 9)}${pad('cold ms', 8)}${pad('Mr/s/w', 8)}${pad('peak MB', 8)}${pad('2012 ms', 9)}${pad('×', 6)}`);
for (const c of cases) {
  let measurement: Measurement;
  try {
    const { stdout } = await run(join(root, 'node_modules/.bin/tsx'), [join(root, 'bench/measure.ts'), c.file, String(workers)], {
      cwd: root,
      maxBuffer: 1 << 20,
    });
    measurement = JSON.parse(stdout.trim().split('\n').pop()!);
  } catch (error) {
    const output = (error as { stdout?: string }).stdout ?? '';
    measurement = output ? JSON.parse(output.trim().split('\n').pop()!) : ({ error: String(error) } as Measurement);
  }
  results.push({ ...c, ...measurement });
  if (measurement.error) {
    console.log(`${c.group.padEnd(14)}${c.name.padEnd(30)} failed: ${measurement.error}`);
    continue;
  }
  const speedup = c.ms2012 ? (c.ms2012 / measurement.msTotal).toFixed(1) : '';
  console.log(
    `${c.group.padEnd(14)}${c.name.padEnd(30)}${pad(`${measurement.width}×${measurement.height}`, 11)}${pad(measurement.items, 7)}` +
      `${pad((measurement.rays.total / 1e6).toFixed(2), 8)}${pad(measurement.msFirstPass, 9)}${pad(measurement.msTotal, 9)}${pad(measurement.msTotalCold, 8)}` +
      `${pad(measurement.mraysPerSecondPerWorker.toFixed(2), 8)}${pad(measurement.peakMB, 8)}${pad(c.ms2012 ?? '', 9)}${pad(speedup, 6)}`,
  );
}

const optics: Record<string, { msWith: number; msWithout: number; raysWith: number; raysWithout: number }> = {};
for (const name of Object.keys(OPTICS_KEYS)) {
  const withKeys = results.find((r) => r.group === 'optics' && r.name === name);
  const withoutKeys = results.find((r) => r.group === 'optics' && r.name === `${name}-without-keys`);
  if (withKeys?.msTotal === undefined || withoutKeys?.msTotal === undefined) continue;
  optics[name] = { msWith: withKeys.msTotal, msWithout: withoutKeys.msTotal, raysWith: withKeys.rays!.total, raysWithout: withoutKeys.rays!.total };
  console.log(
    `optics: ${name} ${withKeys.msTotal} ms and ${(withKeys.rays!.total / 1e6).toFixed(2)} Mrays with its keys, ` +
      `${withoutKeys.msTotal} ms and ${(withoutKeys.rays!.total / 1e6).toFixed(2)} Mrays without ` +
      `(${(withKeys.msTotal / withoutKeys.msTotal).toFixed(1)}× the time, ${(withKeys.rays!.total / withoutKeys.rays!.total).toFixed(1)}× the rays)`,
  );
}

const corpusResults = results.filter((r) => r.group === 'corpus' && r.msTotal !== undefined);
const summary = corpusResults.length
  ? {
      corpusMsTotal: corpusResults.reduce((sum, r) => sum + r.msTotal!, 0),
      corpus2012MsTotal: corpusResults.reduce((sum, r) => sum + (r.ms2012 ?? 0), 0),
    }
  : {};
if (corpusResults.length) {
  console.log(`corpus: ${summary.corpusMsTotal} ms in all, against ${summary.corpus2012MsTotal} ms for the 2012 program (${(summary.corpus2012MsTotal! / summary.corpusMsTotal!).toFixed(1)}×)`);
}
console.log(JSON.stringify({ engine: 'cli', workers, cpu: cpus()[0]?.model, node: process.version, summary, optics, scenes: results }, null, 1));
