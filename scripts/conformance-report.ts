/**
 * Renders every corpus scene on one thread, compares it with the 2012 render and prints a table.
 * `npx tsx scripts/conformance-report.ts [NAME…] [--out DIR]` (DIR gets our PNGs and diff maps).
 */

import { mkdir, readFile, readdir, writeFile } from 'node:fs/promises';
import { join, resolve } from 'node:path';
import { loadSceneFile } from '../src/node/load-scene.ts';
import { decodePng, encodePng } from '../src/node/png.ts';
import { shownImage } from '../src/node/render-image.ts';
import { renderSamples } from '../src/tracer/index.ts';
import { agreement, differenceImage } from './support/image-compare.ts';

const corpus = resolve(import.meta.dirname, '../../shared/conformance');
const args = process.argv.slice(2);
const outIndex = args.indexOf('--out');
const outDir = outIndex >= 0 ? args.splice(outIndex, 2)[1] : null;
const names = args.length ? args : (await readdir(join(corpus, 'scenes'))).filter((f) => f.endsWith('.rt')).map((f) => f.slice(0, -3)).sort();
if (outDir) await mkdir(outDir, { recursive: true });
for (const name of names) {
  const started = performance.now();
  const loaded = await loadSceneFile(join(corpus, 'scenes', `${name}.rt`));
  if (!loaded.packed) {
    console.log(name, 'FAILED', loaded.diagnostics.map((d) => d.message).join('; '));
    continue;
  }
  const { image } = renderSamples(loaded.packed);
  const ours = shownImage(loaded.packed, image);
  const ms = performance.now() - started;
  const reference = decodePng(await readFile(join(corpus, 'ref', `${name}.png`)));
  const result = agreement(ours, reference);
  console.log(`${name.padEnd(30)} ${(result.share * 100).toFixed(3).padStart(8)}%  differing ${String(result.differing).padStart(7)}  max ${String(result.maxDelta).padStart(3)}  ${ms.toFixed(0)} ms`);
  if (outDir) {
    await writeFile(join(outDir, `${name}.png`), encodePng(ours));
    await writeFile(join(outDir, `${name}.diff.png`), encodePng(differenceImage(ours, reference)));
  }
}
