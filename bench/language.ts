/**
 * `npm run bench -- --language [--runs N]`: the scene pipeline's stages on the sphere series, in
 * this one Node process and thread: parse, compile, pack with the hierarchy, cold (a fresh text
 * each time), and then for an edit of one character inside one item's block, the incremental
 * path the language worker takes (`SceneDocument`: apply the edit, parse, compile with the
 * document's `CompileCache`, re-pack from the last revision's packing with `repackScene`).
 * Prints medians of several runs; the machine's noise is ±20%, so compare figures of one run.
 */

import { CompileCache, compile, parse, SceneDocument, type TextChange } from '../src/scene-lang/index.ts';
import { packScene } from '../src/tracer/pack/pack.ts';
import { repackScene, type PackedRevision } from '../src/tracer/pack/repack.ts';
import { sphereSeriesScene } from './sphere-series.ts';
import { median } from './median.ts';

const args = process.argv.slice(2);
const runsAt = args.indexOf('--runs');
const RUNS = runsAt >= 0 ? Number(args[runsAt + 1]) : 5;
const COUNTS = args.includes('--quick') ? [10_000] : [10_000, 100_000, 1_000_000];

const timed = <T>(work: () => T): [T, number] => {
  const started = performance.now();
  const result = work();
  return [result, performance.now() - started];
};

interface StageTimes {
  count: number;
  megabytes: number;
  parseMs: number;
  parseMBps: number;
  compileMs: number;
  packMs: number;
  /** Per kind of edit: applying it and parsing, compiling with the cache, re-packing. */
  edits: Record<'colour' | 'radius', { parseMs: number; compileMs: number; repackMs: number }>;
}

const results: StageTimes[] = [];
const pad = (text: string | number, width: number) => String(text).padStart(width);
console.log(`scene pipeline stages, one thread, Node ${process.version}, median of ${RUNS} runs (ms)`);
console.log(`${'scene'.padEnd(16)}${pad('MB', 6)}${pad('parse', 8)}${pad('MB/s', 7)}${pad('compile', 9)}${pad('pack+BVH', 10)}  edits (parse/compile/repack):`);
for (const count of COUNTS) {
  const text = sphereSeriesScene(count);
  const runs = count >= 1_000_000 ? Math.min(RUNS, 3) : RUNS;
  const parseMs: number[] = [];
  const compileMs: number[] = [];
  const packMs: number[] = [];
  for (let run = 0; run < runs; run++) {
    // A copy of the text per run, so no run reads a string an earlier one flattened or cached.
    const source = (' ' + text).slice(1);
    const [parsed, msParse] = timed(() => parse(source));
    const [compiled, msCompile] = timed(() => compile(parsed.ast, source));
    if (!compiled.scene) throw new Error(`the ${count}-sphere scene did not compile`);
    const scene = compiled.scene;
    const [, msPack] = timed(() => packScene(scene, {}));
    parseMs.push(msParse);
    compileMs.push(msCompile);
    packMs.push(msPack);
  }

  // Edits of the first sphere's block, as the language worker sees them: a colour digit changed
  // (the packing is copied and one record rewritten) and a digit typed at the end of its radius
  // (its box moves, so the hierarchy is built again), each parsed, compiled and re-packed.
  const edits = {
    colour: (document: SceneDocument, run: number) => {
      const at = document.text.indexOf('  color ', document.text.indexOf('type sphere')) + '  color '.length;
      return { from: at, to: at + 1, insert: run % 2 ? 'a' : 'b' };
    },
    radius: (document: SceneDocument) => {
      const at = document.text.indexOf('\n', document.text.indexOf('  radius ', document.text.indexOf('type sphere')));
      return { from: at, to: at, insert: '1' };
    },
  };
  const editTimes = {} as StageTimes['edits'];
  for (const [kind, change] of Object.entries(edits) as [keyof typeof edits, (document: SceneDocument, run: number) => TextChange][]) {
    const document = new SceneDocument(text, 'spheres.rt');
    const cache = new CompileCache();
    const first = compile(document.parse().ast, document.text, { cache }).scene!;
    let revision: PackedRevision = { scene: first, packed: packScene(first, {}) };
    const parse: number[] = [];
    const compileTimes: number[] = [];
    const repack: number[] = [];
    for (let run = 0; run < runs; run++) {
      const [parsed, msParse] = timed(() => {
        document.edit([change(document, run)]);
        return document.parse();
      });
      const [compiled, msCompile] = timed(() => compile(parsed.ast, document.text, { cache }));
      const scene = compiled.scene!;
      const [packed, msRepack] = timed(() => repackScene(revision, scene, {}));
      revision = { scene, packed };
      parse.push(msParse);
      compileTimes.push(msCompile);
      repack.push(msRepack);
    }
    editTimes[kind] = { parseMs: +median(parse).toFixed(1), compileMs: +median(compileTimes).toFixed(1), repackMs: +median(repack).toFixed(1) };
  }

  const megabytes = text.length / 1e6;
  const result: StageTimes = {
    count,
    megabytes: +megabytes.toFixed(1),
    parseMs: Math.round(median(parseMs)),
    parseMBps: Math.round(megabytes / (median(parseMs) / 1000)),
    compileMs: Math.round(median(compileMs)),
    packMs: Math.round(median(packMs)),
    edits: editTimes,
  };
  results.push(result);
  console.log(
    `${`spheres-${count}`.padEnd(16)}${pad(result.megabytes, 6)}${pad(result.parseMs, 8)}${pad(result.parseMBps, 7)}${pad(result.compileMs, 9)}` +
      `${pad(result.packMs, 10)}  colour ${Object.values(result.edits.colour).join('/')}, radius ${Object.values(result.edits.radius).join('/')}`,
  );
}
console.log(JSON.stringify({ bench: 'language', node: process.version, runs: RUNS, results }, null, 1));
