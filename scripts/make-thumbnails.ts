/**
 * `npm run thumbnails [-- NAME…]`: renders each gallery scene (scenes/*.rt) with the CLI's code
 * path (load-scene + render-file, the worker-thread pool) and writes a small PNG of it to
 * public/thumbnails/NAME.png, downscaled with an area-weighted box filter to fit 160×120.
 */

import { mkdir, readdir, writeFile } from 'node:fs/promises';
import { basename, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { formatDiagnostic } from '../src/scene-lang/index.ts';
import { loadSceneFile } from '../src/node/load-scene.ts';
import { defaultWorkerCount } from '../src/node/node-pool.ts';
import { encodePng, type RgbaImage } from '../src/node/png.ts';
import { renderWithWorkers } from '../src/node/render-file.ts';

const ROOT = fileURLToPath(new URL('..', import.meta.url));
const SCENES = join(ROOT, 'scenes');
const OUTPUT = join(ROOT, 'public', 'thumbnails');
/** Thumbnails fit in this box, keeping the image's aspect ratio. */
const MAX_WIDTH = 160;
const MAX_HEIGHT = 120;

/**
 * Box-filters an image down to `width × height`: each output pixel is the mean of the source
 * area it covers, partly covered source pixels weighted by their share. Separable: rows, then columns.
 */
function boxResize(image: RgbaImage, width: number, height: number): RgbaImage {
  const horizontal = new Float64Array(width * image.height * 4);
  const scaleX = image.width / width;
  for (let x = 0; x < width; x++) {
    const start = x * scaleX;
    const end = start + scaleX;
    for (let sx = Math.floor(start); sx < Math.min(Math.ceil(end), image.width); sx++) {
      const weight = (Math.min(end, sx + 1) - Math.max(start, sx)) / scaleX;
      for (let y = 0; y < image.height; y++) {
        for (let c = 0; c < 4; c++) horizontal[(y * width + x) * 4 + c] += weight * image.data[(y * image.width + sx) * 4 + c];
      }
    }
  }
  const data = new Uint8Array(width * height * 4);
  const scaleY = image.height / height;
  for (let y = 0; y < height; y++) {
    const start = y * scaleY;
    const end = start + scaleY;
    const sum = new Float64Array(width * 4);
    for (let sy = Math.floor(start); sy < Math.min(Math.ceil(end), image.height); sy++) {
      const weight = (Math.min(end, sy + 1) - Math.max(start, sy)) / scaleY;
      for (let i = 0; i < width * 4; i++) sum[i] += weight * horizontal[sy * width * 4 + i];
    }
    for (let i = 0; i < width * 4; i++) data[y * width * 4 + i] = Math.min(255, Math.round(sum[i]));
  }
  return { width, height, data };
}

function thumbnailSize(width: number, height: number): { width: number; height: number } {
  const scale = Math.min(1, MAX_WIDTH / width, MAX_HEIGHT / height);
  return { width: Math.max(1, Math.round(width * scale)), height: Math.max(1, Math.round(height * scale)) };
}

async function main(): Promise<number> {
  const wanted = process.argv.slice(2);
  const files = (await readdir(SCENES)).filter((file) => file.endsWith('.rt')).sort();
  const names = files.map((file) => basename(file, '.rt')).filter((name) => wanted.length === 0 || wanted.includes(name));
  for (const name of wanted) if (!names.includes(name)) process.stderr.write(`no scene scenes/${name}.rt\n`);
  await mkdir(OUTPUT, { recursive: true });
  let failures = 0;
  for (const name of names) {
    const file = join(SCENES, `${name}.rt`);
    const loaded = await loadSceneFile(file);
    for (const diagnostic of loaded.diagnostics) {
      if (diagnostic.severity === 'error') process.stderr.write(`${formatDiagnostic(file, diagnostic)}\n`);
    }
    if (!loaded.packed) {
      process.stderr.write(`scenes/${name}.rt has errors; no thumbnail\n`);
      failures++;
      continue;
    }
    const result = await renderWithWorkers(loaded.packed, defaultWorkerCount());
    const size = thumbnailSize(result.image.width, result.image.height);
    const png = encodePng(boxResize(result.image, size.width, size.height));
    await writeFile(join(OUTPUT, `${name}.png`), png);
    process.stdout.write(`public/thumbnails/${name}.png: ${size.width}×${size.height}, ${png.length} bytes (${result.msTotal.toFixed(0)} ms)\n`);
  }
  return failures === 0 ? 0 : 1;
}

process.exitCode = await main();
