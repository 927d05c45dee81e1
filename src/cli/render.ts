/**
 * `rt-render SCENE.rt -o OUT.png [--workers N]` (in this repository `npm run render -- …`):
 * renders a scene headless to PNG with a pool of worker threads running the browser's tracer.
 * Diagnostics print as FILE:LINE:COL. Exits 0 when rendered, 1 on scene errors, 2 on bad usage.
 * It runs as the bundle scripts/node-build.js makes of it (package.json's `bin`).
 */

import { writeFile } from 'node:fs/promises';
import { formatDiagnostic, hasErrors } from '../scene-lang/index.ts';
import { loadSceneFile } from '../node/load-scene.ts';
import { createNodePool, defaultWorkerCount } from '../node/node-pool.ts';
import { encodePng } from '../node/png.ts';
import { renderOnPool } from '../node/render-file.ts';
import type { TilePool } from '../workers/tile-pool.ts';

const USAGE = `usage: rt-render SCENE.rt -o OUT.png [--workers N]
       (in the rt-studio repository: npm run render -- SCENE.rt -o OUT.png [--workers N])

Renders SCENE.rt to a width × height PNG. Texture paths resolve relative to the scene file.
  -o, --output FILE   where to write the PNG (required)
  -w, --workers N     worker threads (default: one per core, here ${defaultWorkerCount()})
  -q, --quiet         print diagnostics only, no summary line
  -h, --help          show this help`;

interface Options {
  scene: string;
  output: string;
  workers: number;
  quiet: boolean;
}

function parseArguments(argv: string[]): Options | string {
  let scene: string | undefined;
  let output: string | undefined;
  let workers = defaultWorkerCount();
  let quiet = false;
  for (let i = 0; i < argv.length; i++) {
    const arg = argv[i];
    if (arg === '-h' || arg === '--help') return USAGE;
    if (arg === '-q' || arg === '--quiet') quiet = true;
    else if (arg === '-o' || arg === '--output') output = argv[++i];
    else if (arg === '-w' || arg === '--workers') {
      const value = argv[++i];
      workers = Number(value);
      if (!Number.isInteger(workers) || workers < 1 || workers > 256) return `--workers expects a whole number from 1 to 256, got ${JSON.stringify(value)}`;
    } else if (arg.startsWith('-')) return `unknown option ${arg}\n\n${USAGE}`;
    else if (scene === undefined) scene = arg;
    else return `one scene at a time: got ${scene} and ${arg}`;
  }
  if (!scene) return `no scene given\n\n${USAGE}`;
  if (!output) return `no output given: add -o OUT.png\n\n${USAGE}`;
  return { scene, output, workers, quiet };
}

async function main(): Promise<number> {
  const options = parseArguments(process.argv.slice(2));
  if (typeof options === 'string') {
    const isHelp = options === USAGE;
    (isHelp ? process.stdout : process.stderr).write(`${options}\n`);
    return isHelp ? 0 : 2;
  }
  // The workers start before the scene is read, so that they boot while this thread parses and
  // compiles it (a scene with errors ends them unused). The time printed counts from here.
  const started = performance.now();
  const pool = createNodePool(options.workers);
  try {
    return await renderScene(options, pool, started);
  } finally {
    pool.close();
  }
}

async function renderScene(options: Options, pool: TilePool, started: number): Promise<number> {
  let loaded;
  try {
    loaded = await loadSceneFile(options.scene);
  } catch (error) {
    process.stderr.write(`${options.scene}: cannot read the scene: ${(error as Error).message}\n`);
    return 1;
  }
  for (const diagnostic of loaded.diagnostics) process.stderr.write(`${formatDiagnostic(options.scene, diagnostic)}\n`);
  if (hasErrors(loaded.diagnostics) || !loaded.packed || !loaded.scene) {
    const errors = loaded.diagnostics.filter((d) => d.severity === 'error').length;
    process.stderr.write(`${options.scene}: ${errors} error${errors === 1 ? '' : 's'}; nothing rendered\n`);
    return 1;
  }
  let result;
  try {
    result = await renderOnPool(pool, loaded.packed, started);
  } catch (error) {
    process.stderr.write(`${options.scene}: the render failed: ${(error as Error).message}\n`);
    return 1;
  }
  await writeFile(options.output, encodePng(result.image));
  if (!options.quiet) {
    const { rays } = result;
    const total = rays.camera + rays.shadow + rays.reflected + rays.transmitted;
    const scene = loaded.scene;
    process.stdout.write(
      `${options.output}: ${scene.width}×${scene.height}, ${result.samples} samples, ${total} rays ` +
        `(camera ${rays.camera}, shadow ${rays.shadow}, reflected ${rays.reflected}, through ${rays.transmitted}), ` +
        `${result.msTotal.toFixed(0)} ms on ${options.workers} worker${options.workers === 1 ? '' : 's'}\n`,
    );
  }
  return 0;
}

process.exitCode = await main();
