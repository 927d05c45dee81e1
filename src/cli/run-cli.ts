/**
 * The CLI's logic as a function of its arguments and output streams (src/cli/render.ts is the
 * process around it; src/cli/arguments.ts its command line):
 *
 *   rt-render SCENE.rt -o OUT.png            one scene
 *   rt-render SCENE… --out-dir DIR           many scenes on one warm pool of worker threads
 *   rt-render check SCENE… --golden DIR      render and compare with golden PNGs, report, JUnit
 *   rt-render SCENE.rt --shard I/N -o P.bin  one shard of a render; `rt-render merge` joins them
 *
 * Diagnostics print as FILE:LINE:COL. A scene with errors is reported and the others still run;
 * nothing half-written is ever left: every file goes to a temporary file renamed when complete.
 */

import { mkdir, readFile, rm } from 'node:fs/promises';
import { basename, dirname, join, relative, resolve } from 'node:path';
import { formatDiagnostic, hasErrors, resizeScene } from '../scene-lang/index.ts';
import { compareImages, differenceImage, sameSize } from '../node/image-compare.ts';
import { loadSceneText, type LoadedScene } from '../node/load-scene.ts';
import { createNodePool } from '../node/node-pool.ts';
import { decodePng, encodePng, type RgbaImage } from '../node/png.ts';
import { PngEncoder } from '../node/png-encoder.ts';
import { renderOnPool, type RenderResult } from '../node/render-file.ts';
import { readSceneFile } from '../node/read-scene-file.ts';
import { mergeParts, renderShard } from '../node/shards.ts';
import { writeFileAtomically } from '../node/write-atomic.ts';
import { isPathTraced, repackForWorkers, setSamplesPerPixel } from '../tracer/index.ts';
import type { TilePool } from '../workers/tile-pool.ts';
import { parseArguments, usage, type Options } from './arguments.ts';
import { junitXml, reportHtml, reportImageName, type CheckResult } from './check-report.ts';
import { ProgressLine } from './progress.ts';
import { SCENE_EXTENSION, expandScenePaths } from './scene-paths.ts';

/** Where the CLI writes: the process's streams, or a test's buffers. */
export interface CliOutput {
  readonly stdout: { write(text: string): unknown };
  /** `isTTY` and `columns` as Node's streams have them: the progress line is for terminals only. */
  readonly stderr: { write(text: string): unknown; readonly isTTY?: boolean; readonly columns?: number };
}

/** Exit statuses: all done, a scene failed (had errors, or differs from its golden), bad arguments. */
export const EXIT_OK = 0;
export const EXIT_FAILED = 1;
export const EXIT_BAD_ARGUMENTS = 2;

/** Runs the CLI on `argv` (the arguments after the script); resolves to the exit code. Never throws. */
export async function runCli(argv: string[], io: CliOutput): Promise<number> {
  try {
    return await run(argv, io);
  } catch (error) {
    // A bug, not bad input; still a message and exit code 1 rather than a stack trace.
    io.stderr.write(`error: ${(error as Error)?.message ?? String(error)}\n`);
    return EXIT_FAILED;
  }
}

/** The CLI's printing: progress on stderr, erased before any other line. */
class Printer {
  readonly progress: ProgressLine | null;

  constructor(
    private readonly io: CliOutput,
    showProgress: boolean,
  ) {
    this.progress = showProgress ? new ProgressLine({ write: (text) => io.stderr.write(text), columns: () => io.stderr.columns }) : null;
  }

  out(line: string): void {
    this.progress?.clear();
    this.io.stdout.write(`${line}\n`);
  }

  err(line: string): void {
    this.progress?.clear();
    this.io.stderr.write(`${line}\n`);
  }
}

async function run(argv: string[], io: CliOutput): Promise<number> {
  const options = parseArguments(argv);
  if ('error' in options) {
    io.stderr.write(`${options.error}\n\n${usage(options.command)}\n`);
    return EXIT_BAD_ARGUMENTS;
  }
  if (options.help) {
    io.stdout.write(`${usage(options.command)}\n`);
    return EXIT_OK;
  }
  const printer = new Printer(io, options.progress || (!options.quiet && io.stderr.isTTY === true));
  if (options.command === 'merge') return merge(options, printer);
  const scenes = await expandScenePaths(options.inputs);
  if ('error' in scenes) {
    io.stderr.write(`${scenes.error}\n`);
    return EXIT_BAD_ARGUMENTS;
  }
  const problem = sceneListProblem(options, scenes);
  if (problem) {
    io.stderr.write(`${problem}\n`);
    return EXIT_BAD_ARGUMENTS;
  }
  // The workers start before the first scene is read, so that they boot while this thread parses
  // and compiles it. The time printed for one scene counts from here.
  const started = performance.now();
  const pool = createNodePool(options.workers, { engine: options.engine });
  try {
    if (options.command === 'check') return await check(options, scenes, pool, printer);
    if (options.shard) return await renderPart(options, scenes[0], pool, printer, started);
    return await renderScenes(options, scenes, pool, printer, started);
  } finally {
    pool.close();
  }
}

/** A scene's name: its file name without `.rt`, which names its PNG in --out-dir and --golden. */
const sceneName = (scene: string) => basename(scene, SCENE_EXTENSION);

/** Why these scenes cannot go with these options (one output file, clashing names), or null. */
function sceneListProblem(options: Options, scenes: readonly string[]): string | null {
  if (options.command === 'render' && options.output && scenes.length > 1) {
    return `${options.shard ? '--shard renders one scene' : '-o names one file'}, but ${scenes.length} scenes were given (${scenes.slice(0, 3).join(', ')}${scenes.length > 3 ? ', …' : ''})${options.shard ? '' : ': use --out-dir DIR'}`;
  }
  if (options.command === 'check' || options.outDir) {
    const byName = new Map<string, string>();
    for (const scene of scenes) {
      const other = byName.get(sceneName(scene));
      if (other) return `${other} and ${scene} have the same name, so both would be ${sceneName(scene)}.png; rename one or run them separately`;
      byName.set(sceneName(scene), scene);
    }
  }
  return null;
}

/** A scene that can be rendered: compiled and packed. */
type RenderableScene = LoadedScene & { packed: NonNullable<LoadedScene['packed']>; scene: NonNullable<LoadedScene['scene']> };

/** Reads, compiles and packs a scene, handing each diagnostic line to `report`; the reason when it cannot be rendered. */
async function loadScene(scene: string, options: Options, report: (line: string) => void): Promise<RenderableScene | { error: string }> {
  const read = await readSceneFile(scene);
  if ('error' in read) {
    const place = read.line === undefined ? '' : `:${read.line}:${read.column}`;
    report(`${scene}${place}: error: ${read.error}`);
    report(`${scene}: nothing rendered`);
    return { error: read.error };
  }
  const roots = [dirname(resolve(scene)), ...options.textureFolders.map((folder) => resolve(folder))];
  const loaded = await loadSceneText(read.text, scene, roots);
  for (const diagnostic of loaded.diagnostics) report(formatDiagnostic(scene, diagnostic));
  if (hasErrors(loaded.diagnostics) || !loaded.packed || !loaded.scene) {
    const errors = loaded.diagnostics.filter((d) => d.severity === 'error').length;
    const message = `${errors} error${errors === 1 ? '' : 's'}; nothing rendered`;
    report(`${scene}: ${message}`);
    return { error: `the scene has ${message}` };
  }
  let renderable = loaded as RenderableScene;
  if (options.size) {
    // --scale / --width: the page's Export… rule; the packing is copied and its header rewritten.
    const resized = resizeScene(loaded.scene, { size: options.size });
    if ('error' in resized) {
      report(`${scene}: error: ${resized.error}; nothing rendered`);
      return { error: resized.error };
    }
    renderable = { ...loaded, scene: resized, packed: repackForWorkers({ scene: loaded.scene, packed: loaded.packed }, resized) };
  }
  if (options.spp !== undefined) {
    // Before any worker holds the packing: the plan, the kernel and a part's digest all read it.
    if (isPathTraced(renderable.packed)) setSamplesPerPixel(renderable.packed, options.spp);
    else report(`${scene}: warning: --spp is for path traced scenes (global integrator path); this one is not, so it renders as it is`);
  }
  return renderable;
}

/** A scene loaded ahead of its turn, and the lines (its diagnostics) it prints when its turn comes. */
interface PreparedScene {
  readonly lines: readonly string[];
  readonly loaded: RenderableScene | { error: string };
}

async function prepareScene(scene: string, options: Options): Promise<PreparedScene> {
  const lines: string[] = [];
  const loaded = await loadScene(scene, options, (line) => lines.push(line));
  return { lines, loaded };
}

/**
 * The scenes in order with what `prepare` made of each, the next one prepared while the caller
 * handles this one: a batch reads, compiles and packs scene k + 1 (and decodes its textures)
 * while scene k traces, instead of leaving the workers idle meanwhile.
 */
async function* preparedInTurn<T>(scenes: readonly string[], prepare: (scene: string) => Promise<T>): AsyncGenerator<[number, string, T]> {
  const start = (scene: string) => {
    const promise = prepare(scene);
    // Awaited at its turn, which rethrows; until then a failure must not count as unhandled.
    promise.catch(() => undefined);
    return promise;
  };
  let next = scenes.length > 0 ? start(scenes[0]) : null;
  for (const [i, scene] of scenes.entries()) {
    const current = await next!;
    next = i + 1 < scenes.length ? start(scenes[i + 1]) : null;
    yield [i, scene, current];
  }
}

/** What a batch's progress line calls a scene: `[3/24] name.rt`, or the file alone. */
const progressLabel = (scene: string, index: number, count: number) => (count > 1 ? `[${index + 1}/${count}] ${basename(scene)}` : basename(scene));

/** Renders one prepared scene with the progress line, printing its diagnostics first; the error's text when it has errors or the render fails. */
async function renderOne(scene: string, prepared: PreparedScene, label: string, pool: TilePool, printer: Printer, started = performance.now()) {
  for (const line of prepared.lines) printer.err(line);
  const loaded = prepared.loaded;
  if ('error' in loaded) return loaded;
  printer.progress?.begin(label);
  try {
    const result = await renderOnPool(pool, loaded.packed, started, {
      onProgress: (progress) => printer.progress?.update(progress),
      onWorkerError: (message) => printer.err(`warning: ${message}`),
    });
    printer.progress?.clear();
    return { loaded, result };
  } catch (error) {
    printer.err(`${scene}: the render failed: ${(error as Error).message}; nothing written`);
    return { error: `the render failed: ${(error as Error).message}` };
  }
}

const plural = (count: number, noun: string) => `${count} ${noun}${count === 1 ? '' : 's'}`;

/** A noise estimate as the summary says it: the mean relative standard error as a percentage, or why there is none. */
export function noiseText(noise: number | null): string {
  return noise === null ? 'not measurable (under 2 samples per pixel, or too dark)' : `${(noise * 100).toFixed(2)}%`;
}

/** The one-line summary of a written render. */
function renderSummary(output: string, result: RenderResult, loaded: LoadedScene, { workers, engine }: Options): string {
  const { rays } = result;
  const total = rays.camera + rays.shadow + rays.reflected + rays.transmitted;
  const path = result.path ? `${result.path.samplesPerPixel} samples per pixel, noise ${noiseText(result.path.noise)}, ` : '';
  return (
    `${output}: ${loaded.scene!.width}×${loaded.scene!.height}, ${path}${result.samples} samples, ${total} rays ` +
    `(camera ${rays.camera}, shadow ${rays.shadow}, reflected ${rays.reflected}, through ${rays.transmitted}), ` +
    `${result.msTotal.toFixed(0)} ms on ${plural(workers, 'worker')} (${engine})`
  );
}

/** Rendered images a batch holds while their PNGs are encoded and written, besides the one rendering. */
const MAX_IMAGES_WAITING = 2;

async function renderScenes(options: Options, scenes: readonly string[], pool: TilePool, printer: Printer, started: number): Promise<number> {
  if (options.outDir) await mkdir(options.outDir, { recursive: true });
  const failed: string[] = [];
  // In a batch a scene's PNG is encoded (on a thread of its own) and written while the next
  // scenes render; the next render waits only when MAX_IMAGES_WAITING images are still to be
  // written (a run of small scenes renders faster than its PNGs encode). One scene is encoded
  // here, which spares starting the thread.
  const encoder = new PngEncoder();
  const encode = scenes.length > 1 ? (image: RgbaImage) => encoder.encode(image) : async (image: RgbaImage) => encodePng(image);
  const writing: Promise<void>[] = [];
  try {
    for await (const [i, scene, prepared] of preparedInTurn(scenes, (next) => prepareScene(next, options))) {
      const output = options.output ?? join(options.outDir!, `${sceneName(scene)}.png`);
      const rendered = await renderOne(scene, prepared, progressLabel(scene, i, scenes.length), pool, printer, i === 0 ? started : performance.now());
      if ('error' in rendered) {
        failed.push(scene);
        continue;
      }
      if (!options.quiet) printer.out(renderSummary(output, rendered.result, rendered.loaded, options));
      while (writing.length >= MAX_IMAGES_WAITING) await writing.shift();
      writing.push(
        encode(rendered.result.image)
          .then((png) => writeFileAtomically(output, png))
          .catch((error) => {
            printer.err(`${output}: cannot write the PNG: ${(error as Error).message}`);
            failed.push(scene);
          }),
      );
    }
  } finally {
    // Also when the loop throws (preparing a scene failed unexpectedly): the PNG thread is
    // unref'd, so the process could exit with the rendered scenes' files half-written.
    await Promise.allSettled(writing);
    encoder.close();
  }
  // A PNG that could not be written is named in the scenes' order, with those that did not render.
  failed.sort((a, b) => scenes.indexOf(a) - scenes.indexOf(b));
  if (options.outDir && !options.quiet) {
    const seconds = ((performance.now() - started) / 1000).toFixed(2);
    const failures = failed.length > 0 ? `, ${failed.length} not (${failed.join(', ')})` : '';
    printer.out(`${plural(scenes.length, 'scene')} in ${seconds} s: ${scenes.length - failed.length} written to ${options.outDir}${failures}`);
  }
  return failed.length > 0 ? EXIT_FAILED : EXIT_OK;
}

async function renderPart(options: Options, scene: string, pool: TilePool, printer: Printer, started: number): Promise<number> {
  const shard = options.shard!;
  const loaded = await loadScene(scene, options, (line) => printer.err(line));
  if ('error' in loaded) return EXIT_FAILED;
  printer.progress?.begin(`${basename(scene)} shard ${shard.index}/${shard.count}`);
  let part;
  try {
    part = await renderShard(pool, loaded.packed, shard, {
      onProgress: (progress) => printer.progress?.update(progress),
      onWorkerError: (message) => printer.err(`warning: ${message}`),
    });
  } catch (error) {
    printer.err(`${scene}: the render failed: ${(error as Error).message}; nothing written`);
    return EXIT_FAILED;
  }
  try {
    await writeFileAtomically(options.output!, part.bytes);
  } catch (error) {
    printer.err(`${options.output}: cannot write the part: ${(error as Error).message}`);
    return EXIT_FAILED;
  }
  if (!options.quiet) {
    const { rays } = part.stats;
    const total = rays.camera + rays.shadow + rays.reflected + rays.transmitted;
    const ms = (performance.now() - started).toFixed(0);
    const share = part.sampleRange ? `samples ${part.sampleRange[0]} to ${part.sampleRange[1]} of every pixel's` : `${part.tiles} of ${part.planTiles} tiles`;
    printer.out(`${options.output}: shard ${shard.index}/${shard.count} of ${scene}, ${share}, ${total} rays, ${ms} ms on ${plural(options.workers, 'worker')} (${options.engine})`);
  }
  return EXIT_OK;
}

async function merge(options: Options, printer: Printer): Promise<number> {
  const started = performance.now();
  const inputs = [];
  for (const name of options.inputs) {
    try {
      inputs.push({ name, bytes: new Uint8Array(await readFile(name)) });
    } catch (error) {
      printer.err(`${name}: error: cannot read the part: ${(error as Error).message}`);
      return EXIT_FAILED;
    }
  }
  const merged = mergeParts(inputs);
  if ('error' in merged) {
    printer.err(`error: ${merged.error}; nothing written`);
    return EXIT_FAILED;
  }
  try {
    await writeFileAtomically(options.output!, encodePng(merged.image));
  } catch (error) {
    printer.err(`${options.output}: cannot write the PNG: ${(error as Error).message}`);
    return EXIT_FAILED;
  }
  if (!options.quiet) printer.out(`${options.output}: ${merged.image.width}×${merged.image.height}, merged from ${plural(merged.shards, 'shard')} in ${(performance.now() - started).toFixed(0)} ms`);
  return EXIT_OK;
}

/** How many differing pixels `check` allows in an image of `total` pixels, and how to say so. */
function allowance(options: Options): { allows: (differing: number, total: number) => boolean; text: string } {
  if (options.maxDiffRatio !== undefined) {
    const ratio = options.maxDiffRatio;
    return { allows: (differing, total) => differing / total <= ratio, text: `at most ${ratio} of the pixels (--max-diff-ratio)` };
  }
  const pixels = options.maxDiffPixels ?? 0;
  return { allows: (differing) => differing <= pixels, text: `at most ${plural(pixels, 'pixel')}` };
}

/** The golden of a scene: its image, or that there is none, or why it cannot be read. */
async function readGolden(path: string): Promise<RgbaImage | 'missing' | { error: string }> {
  let bytes;
  try {
    bytes = await readFile(path);
  } catch (error) {
    if ((error as NodeJS.ErrnoException).code === 'ENOENT') return 'missing';
    return { error: `cannot read the golden ${path}: ${(error as Error).message}` };
  }
  try {
    return decodePng(bytes);
  } catch (error) {
    return { error: `the golden ${path} is not a PNG that can be read (${(error as Error).message})` };
  }
}

async function check(options: Options, scenes: readonly string[], pool: TilePool, printer: Printer): Promise<number> {
  const started = performance.now();
  const golden = options.golden!;
  const { allows, text: allowedText } = allowance(options);
  if (options.report) {
    await mkdir(options.report, { recursive: true });
    // A scene's images from an earlier run would be taken for this run's.
    const stale = scenes.flatMap((scene) => (['actual', 'expected', 'diff'] as const).map((which) => join(options.report!, reportImageName(sceneName(scene), which))));
    await Promise.all(stale.map((file) => rm(file, { force: true })));
  }
  if (options.update) await mkdir(golden, { recursive: true });
  const results: CheckResult[] = [];
  const goldenOf = (scene: string) => join(golden, `${sceneName(scene)}.png`);
  // A scene's golden is read and decoded with the scene, while the scene before it renders.
  const prepare = async (scene: string) => {
    const [prepared, expected] = await Promise.all([prepareScene(scene, options), readGolden(goldenOf(scene))]);
    return { prepared, expected };
  };
  for await (const [i, scene, { prepared, expected }] of preparedInTurn(scenes, prepare)) {
    const sceneStarted = performance.now();
    const name = sceneName(scene);
    const goldenPath = goldenOf(scene);
    const base = { scene, name, figures: [] as [string, string][], images: {} as CheckResult['images'] };
    const finish = (result: Omit<CheckResult, 'seconds'>) => {
      results.push({ ...result, seconds: (performance.now() - sceneStarted) / 1000 });
      const mark = { passed: 'pass', failed: 'FAIL', error: 'FAIL', updated: 'updated' }[result.status];
      if (result.status === 'failed' || result.status === 'error') printer.err(`${mark} ${scene}: ${result.message}`);
      else if (!options.quiet) printer.out(`${mark} ${scene}: ${result.message}`);
    };
    const rendered = await renderOne(scene, prepared, progressLabel(scene, i, scenes.length), pool, printer);
    if ('error' in rendered) {
      finish({ ...base, status: 'error', message: rendered.error, figures: [['scene', scene]] });
      continue;
    }
    const actual = rendered.result.image;
    const size = (image: RgbaImage) => `${image.width}×${image.height}`;
    let failure: { message: string; figures: [string, string][]; diff?: RgbaImage } | null = null;
    let passMessage = '';
    if (expected === 'missing') {
      failure = { message: `no golden image at ${goldenPath}; run with --update to write it`, figures: [['golden', `${goldenPath} (missing)`]] };
    } else if ('error' in expected) {
      failure = { message: expected.error, figures: [['golden', goldenPath]] };
    } else if (!sameSize(actual, expected)) {
      failure = { message: `the image is ${size(actual)}, but its golden ${goldenPath} is ${size(expected)}`, figures: [['actual size', size(actual)], ['golden size', size(expected)], ['golden', goldenPath]] };
    } else {
      const difference = compareImages(actual, expected, options.threshold);
      const share = `${difference.differing} of ${difference.total} (${((100 * difference.differing) / difference.total).toPrecision(3)}%)`;
      const figures: [string, string][] = [
        ['differing pixels', share],
        ['threshold', `a channel differs by more than ${options.threshold}`],
        ['allowed', allowedText],
        ['largest channel difference', String(difference.maxDelta)],
        ...(difference.first ? [['first differing pixel', `x ${difference.first.x}, y ${difference.first.y} (from the top left)`] as [string, string]] : []),
        ['golden', goldenPath],
      ];
      if (allows(difference.differing, difference.total)) {
        passMessage = `${plural(difference.differing, 'pixel')} of ${difference.total} over the threshold (${allowedText})`;
      } else {
        failure = {
          message: `${plural(difference.differing, 'pixel')} differ${difference.differing === 1 ? 's' : ''} by more than ${options.threshold} (up to ${difference.maxDelta}); ${allowedText} may`,
          figures,
          diff: differenceImage(actual, expected, options.threshold),
        };
      }
    }
    if (!failure) {
      finish({ ...base, status: 'passed', message: passMessage });
      continue;
    }
    if (options.update) {
      await writeFileAtomically(goldenPath, encodePng(actual));
      finish({ ...base, status: 'updated', message: `golden written to ${goldenPath} (${failure.message})` });
      continue;
    }
    const images: { actual?: string; expected?: string; diff?: string } = {};
    if (options.report) {
      const save = async (which: 'actual' | 'expected' | 'diff', image: RgbaImage) => {
        images[which] = reportImageName(name, which);
        await writeFileAtomically(join(options.report!, images[which]!), encodePng(image));
      };
      await save('actual', actual);
      if (typeof expected === 'object' && !('error' in expected)) await save('expected', expected);
      if (failure.diff) await save('diff', failure.diff);
      failure.figures.push(...Object.entries(images).map(([which, file]) => [which, join(options.report!, file)] as [string, string]));
    }
    finish({ ...base, status: 'failed', message: failure.message, figures: failure.figures, images });
  }
  const seconds = (performance.now() - started) / 1000;
  const count = (status: CheckResult['status']) => results.filter((r) => r.status === status).length;
  const failed = count('failed') + count('error');
  if (options.report) {
    const index = join(options.report, 'index.html');
    await writeFileAtomically(index, new TextEncoder().encode(reportHtml(results, { golden: relative(options.report, golden) || '.', threshold: options.threshold, allowed: allowedText })));
  }
  if (options.junit) {
    await mkdir(dirname(resolve(options.junit)), { recursive: true });
    await writeFileAtomically(options.junit, new TextEncoder().encode(junitXml(results, seconds, new Date())));
  }
  const updated = count('updated') > 0 ? `, ${count('updated')} golden${count('updated') === 1 ? '' : 's'} written` : '';
  const failedNames = results.filter((r) => r.status === 'failed' || r.status === 'error').map((r) => r.name);
  const named = failedNames.length > 10 ? `${failedNames.slice(0, 10).join(', ')} and ${failedNames.length - 10} more` : failedNames.join(', ');
  const summary = `${plural(results.length, 'scene')} checked in ${seconds.toFixed(2)} s: ${count('passed')} passed, ${failed} failed${failed > 0 ? ` (${named})` : ''}${updated}`;
  if (failed > 0) printer.err(`${summary}${options.report ? `; report: ${join(options.report, 'index.html')}` : ''}`);
  else if (!options.quiet) printer.out(summary);
  return failed > 0 ? EXIT_FAILED : EXIT_OK;
}
