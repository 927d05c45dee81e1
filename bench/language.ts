/**
 * `npm run bench -- --language [--runs N]`: the scene pipeline's stages on the sphere series, in
 * this one Node process and thread: parse, compile, pack with the hierarchy, cold (a fresh text
 * each time), and then for an edit of one character inside one item's block, the incremental
 * path the language worker takes (`SceneDocument`: apply the edit, parse, compile).
 * Prints medians of several runs; the machine's noise is ±20%, so compare figures of one run.
 */

import { compile, parse, SceneDocument } from '../src/scene-lang/index.ts';
import { packScene } from '../src/tracer/pack.ts';
import { sphereSeriesScene } from './sphere-series.ts';

const args = process.argv.slice(2);
const runsAt = args.indexOf('--runs');
const RUNS = runsAt >= 0 ? Number(args[runsAt + 1]) : 5;
const COUNTS = args.includes('--quick') ? [10_000] : [10_000, 100_000, 1_000_000];

const median = (values: number[]) => [...values].sort((a, b) => a - b)[values.length >> 1];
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
  edit: { applyAndParseMs: number; compileMs: number };
}

const results: StageTimes[] = [];
const pad = (text: string | number, width: number) => String(text).padStart(width);
console.log(`scene pipeline stages, one thread, Node ${process.version}, median of ${RUNS} runs (ms)`);
console.log(`${'scene'.padEnd(16)}${pad('MB', 6)}${pad('parse', 8)}${pad('MB/s', 7)}${pad('compile', 9)}${pad('pack+BVH', 10)}${pad('edit: parse', 13)}${pad('compile', 9)}`);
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

  // One character typed at the end of the first sphere's radius, as in the browser benchmark.
  const document = new SceneDocument(text, 'spheres.rt');
  document.parse();
  const radiusAt = text.indexOf('\n', text.indexOf('  radius ', text.indexOf('type sphere')));
  const editParseMs: number[] = [];
  const editCompileMs: number[] = [];
  for (let run = 0; run < runs; run++) {
    const at = radiusAt + run;
    const [parsed, msParse] = timed(() => {
      document.edit([{ from: at, to: at, insert: '1' }]);
      return document.parse();
    });
    const [, msCompile] = timed(() => compile(parsed.ast, document.text));
    editParseMs.push(msParse);
    editCompileMs.push(msCompile);
  }

  const megabytes = text.length / 1e6;
  const result: StageTimes = {
    count,
    megabytes: +megabytes.toFixed(1),
    parseMs: Math.round(median(parseMs)),
    parseMBps: Math.round(megabytes / (median(parseMs) / 1000)),
    compileMs: Math.round(median(compileMs)),
    packMs: Math.round(median(packMs)),
    edit: { applyAndParseMs: +median(editParseMs).toFixed(1), compileMs: Math.round(median(editCompileMs)) },
  };
  results.push(result);
  console.log(
    `${`spheres-${count}`.padEnd(16)}${pad(result.megabytes, 6)}${pad(result.parseMs, 8)}${pad(result.parseMBps, 7)}${pad(result.compileMs, 9)}` +
      `${pad(result.packMs, 10)}${pad(result.edit.applyAndParseMs, 13)}${pad(result.edit.compileMs, 9)}`,
  );
}
console.log(JSON.stringify({ bench: 'language', node: process.version, runs: RUNS, results }, null, 1));
