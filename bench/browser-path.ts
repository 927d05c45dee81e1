/**
 * `npm run bench:browser -- --path`: a path traced scene in the page against the issue's two
 * targets. (a) From the Ray Trace click (the event's own time stamp) to the first full frame,
 * every pixel's first sample on the canvas (`data-spp` reaching 1), beside the same scene's 32→1
 * time with `integrator whitted` (today's passes, `data-ms-total`). (b) The page's accumulation
 * rate, pixels × (spp − 1) over the time from the first full frame to `data-spp` reaching spp
 * (the first sample is the full frame's, before that interval), against the CLI engine's on the
 * same scene, spp and worker count in this process (`renderOnPool`, pixels × spp over a warm
 * render's whole time, as `npm run bench -- --path` counts it); page and CLI alternate run by run.
 * The page sets `data-spp` when it paints (every fourth animation frame), so both page times are
 * those of a frame on the canvas, up to about 70 ms late.
 */

import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import type { Page } from 'playwright';
import { button, rayTrace, waitForState } from '../scripts/support/app-page.ts';
import { loadSceneFile } from '../src/node/load-scene.ts';
import { createNodePool } from '../src/node/node-pool.ts';
import { renderOnPool } from '../src/node/render-file.ts';
import { isPathTraced, setSamplesPerPixel } from '../src/tracer/index.ts';
import { pathFacts } from '../scripts/reference/path-facts.ts';
import { median } from './median.ts';

export const PATH_SCENES = ['cornell-box'];

/** The line that makes a scene path traced, in its global block. */
const PATH_INTEGRATOR = /^(\s*integrator\s+)path\b/m;
const SPP_LINE = /^(\s*spp\s+)\d+/m;

export interface PathResult {
  readonly name: string;
  readonly width: number;
  readonly height: number;
  readonly spp: number;
  readonly workers: number;
  /** Click → every pixel's first sample on the canvas, per run (ms). */
  readonly msFirstFrame: number[];
  /** The same scene with `integrator whitted`: click → its 1-pass done (32→1), per run (ms). */
  readonly msWhitted: number[];
  readonly samplesPerSecondPage: number[];
  readonly samplesPerSecondCli: number[];
}

/**
 * The scene `text` with `spp` samples per pixel, and its `integrator whitted` twin; throws when
 * the text has no `integrator path` line to change.
 */
function variants(name: string, text: string, spp: number): { path: string; whitted: string } {
  if (!PATH_INTEGRATOR.test(text)) throw new Error(`${name}: no \`integrator path\` line: --path measures path traced scenes`);
  const path = SPP_LINE.test(text) ? text.replace(SPP_LINE, `$1${spp}`) : text.replace(PATH_INTEGRATOR, `$1path\n  spp ${spp}`);
  return { path, whitted: path.replace(PATH_INTEGRATOR, '$1whitted') };
}

/** Opens the scene at `url` in the page and waits for the render the opening starts. */
async function open(page: Page, url: string): Promise<void> {
  await page.evaluate((value) => {
    document.querySelector<HTMLElement>('#render-status')!.dataset.state = 'opening';
    location.hash = `url=${value}`;
  }, url);
  await page.waitForFunction(
    (value) => decodeURIComponent(location.hash.slice(1)).endsWith(value) && document.querySelector('#render-status')?.getAttribute('data-state') === 'done',
    url,
    { timeout: 300_000 },
  );
}

/** One render of the open path traced scene: click → first full frame, and first full frame → `spp` (ms). */
async function pageRender(page: Page, spp: number): Promise<{ msFirstFrame: number; msAccumulate: number }> {
  await page.evaluate((target) => {
    const probe: { clicked?: number; first?: number; last?: number } = {};
    (window as unknown as { pathProbe: typeof probe }).pathProbe = probe;
    const status = document.querySelector<HTMLElement>('#render-status')!;
    addEventListener('click', (event) => (probe.clicked = event.timeStamp), { once: true, capture: true });
    const observer = new MutationObserver(() => {
      const everyPixel = Number(status.dataset.spp ?? 0);
      if (probe.clicked === undefined) return;
      if (everyPixel >= 1) probe.first ??= performance.now();
      if (everyPixel >= target) {
        probe.last = performance.now();
        observer.disconnect();
      }
    });
    observer.observe(status, { attributes: true, attributeFilter: ['data-spp'] });
  }, spp);
  await button(page, 'Ray Trace').click();
  await waitForState(page, 'done', 300_000);
  const probe = await page.evaluate(() => (window as unknown as { pathProbe: { clicked?: number; first?: number; last?: number } }).pathProbe);
  if (probe.clicked === undefined || probe.first === undefined || probe.last === undefined) {
    throw new Error(`the page's render ended without data-spp reaching 1 and ${spp}: ${JSON.stringify(probe)}`);
  }
  return { msFirstFrame: probe.first - probe.clicked, msAccumulate: probe.last - probe.first };
}

/**
 * Measures each of `names` (scenes/NAME.rt) `runs` times at `sppOption` (or the scene's own spp);
 * the variants are written into `served` (a folder of the build the preview server serves, as `urlBase`).
 */
export async function measurePath(
  page: Page,
  root: string,
  names: readonly string[],
  runs: number,
  sppOption: number | undefined,
  served: string,
  urlBase: string,
): Promise<PathResult[]> {
  mkdirSync(served, { recursive: true });
  const workers = await page.evaluate(() => Math.max(1, navigator.hardwareConcurrency || 1));
  const results: PathResult[] = [];
  for (const name of names) {
    const file = join(root, 'scenes', `${name}.rt`);
    const loaded = await loadSceneFile(file);
    if (!loaded.scene || !loaded.packed || !isPathTraced(loaded.packed)) {
      throw new Error(`${file}: not a path traced scene that compiles (${loaded.diagnostics.map((d) => `${d.line}:${d.column} ${d.message}`).join('; ')})`);
    }
    const spp = sppOption ?? pathFacts(loaded.packed)!.samplesPerPixel;
    if (spp < 2) throw new Error(`--path needs at least 2 samples per pixel: the rate is taken after the first`);
    const texts = variants(name, readFileSync(file, 'utf8'), spp);
    writeFileSync(join(served, `${name}.rt`), texts.path);
    writeFileSync(join(served, `${name}-whitted.rt`), texts.whitted);
    const pixels = loaded.scene.width * loaded.scene.height;
    setSamplesPerPixel(loaded.packed, spp);

    // Today's passes first: the whitted twin, warmed by its opening render.
    await open(page, `${urlBase}/${name}-whitted.rt`);
    const msWhitted: number[] = [];
    for (let run = 0; run < runs; run++) msWhitted.push(Number((await rayTrace(page)).msTotal));

    await open(page, `${urlBase}/${name}.rt`);
    const pool = createNodePool(workers);
    const msFirstFrame: number[] = [];
    const samplesPerSecondPage: number[] = [];
    const samplesPerSecondCli: number[] = [];
    try {
      await renderOnPool(pool, loaded.packed); // warms the CLI's workers, not counted
      for (let run = 0; run < runs; run++) {
        const inPage = await pageRender(page, spp);
        msFirstFrame.push(Math.round(inPage.msFirstFrame));
        samplesPerSecondPage.push((pixels * (spp - 1) * 1000) / inPage.msAccumulate);
        const started = performance.now();
        await renderOnPool(pool, loaded.packed);
        samplesPerSecondCli.push((pixels * spp * 1000) / (performance.now() - started));
      }
    } finally {
      pool.close();
    }
    results.push({ name, width: loaded.scene.width, height: loaded.scene.height, spp, workers, msFirstFrame, msWhitted, samplesPerSecondPage, samplesPerSecondCli });
  }
  return results;
}

export function printPath(results: readonly PathResult[], load: () => string): void {
  const pad = (text: string | number, width: number) => String(text).padStart(width);
  const mega = (rate: number) => (rate / 1e6).toFixed(3);
  console.log(`path traced scenes in the page (medians; page and CLI alternate; load ${load()}):`);
  console.log(`${'scene'.padEnd(16)}${pad('size', 9)}${pad('spp', 5)}${pad('wk', 4)}${pad('→1st frame', 12)}${pad('whitted 32→1', 14)}${pad('page Ms/s', 11)}${pad('CLI Ms/s', 10)}${pad('page÷CLI', 10)}`);
  for (const r of results) {
    const page = median(r.samplesPerSecondPage);
    const cli = median(r.samplesPerSecondCli);
    console.log(
      `${r.name.padEnd(16)}${pad(`${r.width}×${r.height}`, 9)}${pad(r.spp, 5)}${pad(r.workers, 4)}${pad(`${median(r.msFirstFrame)} ms`, 12)}` +
        `${pad(`${median(r.msWhitted)} ms`, 14)}${pad(mega(page), 11)}${pad(mega(cli), 10)}${pad((page / cli).toFixed(2), 10)}`,
    );
  }
  console.log('targets: first frame within the whitted 32→1 time; page÷CLI at least 0.85');
}
