/**
 * The CLI's logic, `rt-render SCENE.rt -o OUT.png [--workers N] [--textures DIR]`, as a
 * function of its arguments and output streams (src/cli/render.ts is the process around it):
 * renders a scene headless to PNG with a pool of worker threads running the browser's tracer.
 * Diagnostics print as FILE:LINE:COL. Bad input of any kind ends in a message and exit code 1,
 * with nothing written: the PNG goes to a temporary file that is renamed only when complete.
 */

import { dirname, resolve } from 'node:path';
import { formatDiagnostic, hasErrors } from '../scene-lang/index.ts';
import { loadSceneText } from '../node/load-scene.ts';
import { createNodePool, defaultWorkerCount } from '../node/node-pool.ts';
import { encodePng } from '../node/png.ts';
import { renderOnPool } from '../node/render-file.ts';
import { readSceneFile } from '../node/scene-file.ts';
import { writeFileAtomically } from '../node/write-atomic.ts';
import { TRACE_ENGINES, defaultEngine, engineAvailable, isTraceEngine, type TraceEngine } from '../tracer/engine.ts';

const USAGE = `usage: rt-render SCENE.rt -o OUT.png [--workers N] [--textures DIR]… [--engine NAME]
       (in the rt-studio repository: npm run render -- SCENE.rt -o OUT.png …)

Renders SCENE.rt to a width × height PNG. Texture and mesh paths resolve relative to the scene
file, and are read only from inside the scene's folder or a folder named with --textures.
  -o, --output FILE   where to write the PNG (required)
  -w, --workers N     worker threads (default: one per core, here ${defaultWorkerCount()})
  -t, --textures DIR  also read textures and meshes from inside DIR (may be given more than once)
  -e, --engine NAME   ${TRACE_ENGINES.join(', ')}: the kernel's build the workers trace with, all
                      giving the same bytes (default: the fastest this host runs, here ${defaultEngine()})
  -q, --quiet         print diagnostics only, no summary line
  -h, --help          show this help`;

interface Options {
  scene: string;
  output: string;
  workers: number;
  textureFolders: string[];
  quiet: boolean;
  engine: TraceEngine;
}

/** Where the CLI writes: the process's streams, or a test's buffers. */
export interface CliOutput {
  readonly stdout: { write(text: string): unknown };
  readonly stderr: { write(text: string): unknown };
}

function parseArguments(argv: string[]): Options | string {
  let scene: string | undefined;
  let output: string | undefined;
  let workers = defaultWorkerCount();
  let quiet = false;
  let engine: TraceEngine = defaultEngine();
  const textureFolders: string[] = [];
  for (let i = 0; i < argv.length; i++) {
    const arg = argv[i];
    if (arg === '-h' || arg === '--help') return USAGE;
    if (arg === '-q' || arg === '--quiet') quiet = true;
    else if (arg === '-o' || arg === '--output') output = argv[++i];
    else if (arg === '-t' || arg === '--textures') {
      const folder = argv[++i];
      if (!folder) return `--textures expects a folder\n\n${USAGE}`;
      textureFolders.push(folder);
    }
    else if (arg === '-w' || arg === '--workers') {
      const value = argv[++i];
      workers = Number(value);
      if (!Number.isInteger(workers) || workers < 1 || workers > 256) return `--workers expects a whole number from 1 to 256, got ${JSON.stringify(value)}`;
    } else if (arg === '-e' || arg === '--engine') {
      const value = argv[++i];
      if (value === undefined || !isTraceEngine(value)) return `--engine expects one of ${TRACE_ENGINES.join(', ')}, got ${JSON.stringify(value ?? '')}`;
      if (!engineAvailable(value)) return `--engine ${value} cannot run here (this host's WebAssembly lacks what it needs); the fastest it runs is ${defaultEngine()}`;
      engine = value;
    } else if (arg.startsWith('-')) return `unknown option ${arg}\n\n${USAGE}`;
    else if (scene === undefined) scene = arg;
    else return `one scene at a time: got ${scene} and ${arg}`;
  }
  if (!scene) return `no scene given\n\n${USAGE}`;
  if (!output) return `no output given: add -o OUT.png\n\n${USAGE}`;
  return { scene, output, workers, textureFolders, quiet, engine };
}

/** Runs the CLI on `argv` (the arguments after the script); resolves to the exit code. Never throws. */
export async function runCli(argv: string[], io: CliOutput): Promise<number> {
  try {
    return await run(argv, io);
  } catch (error) {
    // A bug, not bad input; still a message and exit code 1 rather than a stack trace.
    io.stderr.write(`error: ${(error as Error)?.message ?? String(error)}\n`);
    return 1;
  }
}

async function run(argv: string[], io: CliOutput): Promise<number> {
  const options = parseArguments(argv);
  if (typeof options === 'string') {
    const isHelp = options === USAGE;
    (isHelp ? io.stdout : io.stderr).write(`${options}\n`);
    return isHelp ? 0 : 2;
  }
  // The workers start before the scene is read, so that they boot while this thread parses and
  // compiles it (a scene with errors ends them unused). The time printed counts from here.
  const started = performance.now();
  const pool = createNodePool(options.workers, { engine: options.engine });
  try {
    return await renderScene(options, io, pool, started);
  } finally {
    pool.close();
  }
}

async function renderScene(options: Options, io: CliOutput, pool: ReturnType<typeof createNodePool>, started: number): Promise<number> {
  const read = await readSceneFile(options.scene);
  if ('error' in read) {
    const place = read.line === undefined ? '' : `:${read.line}:${read.column}`;
    io.stderr.write(`${options.scene}${place}: error: ${read.error}\n${options.scene}: nothing rendered\n`);
    return 1;
  }
  const roots = [dirname(resolve(options.scene)), ...options.textureFolders.map((folder) => resolve(folder))];
  const loaded = await loadSceneText(read.text, options.scene, roots);
  for (const diagnostic of loaded.diagnostics) io.stderr.write(`${formatDiagnostic(options.scene, diagnostic)}\n`);
  if (hasErrors(loaded.diagnostics) || !loaded.packed || !loaded.scene) {
    const errors = loaded.diagnostics.filter((d) => d.severity === 'error').length;
    io.stderr.write(`${options.scene}: ${errors} error${errors === 1 ? '' : 's'}; nothing rendered\n`);
    return 1;
  }
  let result;
  try {
    result = await renderOnPool(pool, loaded.packed, started);
  } catch (error) {
    io.stderr.write(`${options.scene}: the render failed: ${(error as Error).message}; nothing written\n`);
    return 1;
  }
  try {
    await writeFileAtomically(options.output, encodePng(result.image));
  } catch (error) {
    io.stderr.write(`${options.output}: cannot write the PNG: ${(error as Error).message}\n`);
    return 1;
  }
  if (!options.quiet) {
    const { rays } = result;
    const total = rays.camera + rays.shadow + rays.reflected + rays.transmitted;
    const scene = loaded.scene;
    io.stdout.write(
      `${options.output}: ${scene.width}×${scene.height}, ${result.samples} samples, ${total} rays ` +
        `(camera ${rays.camera}, shadow ${rays.shadow}, reflected ${rays.reflected}, through ${rays.transmitted}), ` +
        `${result.msTotal.toFixed(0)} ms on ${options.workers} worker${options.workers === 1 ? '' : 's'} (${options.engine})\n`,
    );
  }
  return 0;
}
