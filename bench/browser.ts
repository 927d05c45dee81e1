/**
 * `npm run bench:browser [-- --quick] [-- --million] [-- --runs N] [-- --only NAME,NAME] [-- --frame-messages]` (or
 * `-- --stop` for the Stop measurement alone, `-- --interactive` for the big-scene one alone, `-- --drag` for the
 * camera drag's frames per second on the light gallery scenes alone, bench/drag.ts; `-- --critical-path`
 * for a render's fixed cost alone, split from the click to "done"; `-- --path [--spp N]` for the path
 * traced scenes alone, bench/browser-path.ts: the first full frame against the whitted 32→1 time, and the
 * accumulation rate against the CLI's, paired in one run): the same scenes as `npm run bench`, through the real app in
 * headless Chromium: opens each scene, renders it once to warm the workers and the texture cache,
 * then presses Ray Trace and reads `data-ms-first-pass` and `data-ms-total` of `#render-status`
 * (the median of three runs). Corpus and generated scenes are served to the page by request
 * interception, so nothing is copied into the project. Then it measures how fast Stop answers
 * in the middle of the last pass (the heaviest tiles) of the heaviest corpus scene, and last how
 * the page answers while the 100,000-sphere scene (with `--million` also the 1,000,000 one) is
 * opened and typed into (bench/interactive.ts). The million-triangle terrain (bench/terrain.ts) is
 * among the scenes, unless `--quick`: its first opening (fetch, OBJ read, hierarchy build in the
 * language worker, render) is timed too.
 */

import { existsSync, mkdirSync, readFileSync, readdirSync, rmSync, writeFileSync } from 'node:fs';
import { loadavg } from 'node:os';
import { join, resolve } from 'node:path';
import type { Page } from 'playwright';
import { launchChromium } from '../scripts/support/chromium.ts';
import { openApp, rayTrace, type StatusData } from '../scripts/support/app-page.ts';
import { startPreview } from '../scripts/support/preview-server.ts';
import { measureInteractive, printInteractive, typeAndAwaitResults, type InteractiveResult } from './interactive.ts';
import { SPHERE_SERIES, sphereSeriesScene } from './sphere-series.ts';
import { BENCH_MODELS, terrainObj, terrainScene } from './terrain.ts';
import { median } from './median.ts';
import { DRAG_SCENES, measureDrag, printDrag } from './drag.ts';
import { PATH_SCENES, measurePath, printPath } from './browser-path.ts';

const root = resolve(import.meta.dirname, '..');
const corpus = process.env.RT_CONFORMANCE_DIR ?? resolve(root, '../shared/conformance');
const quick = process.argv.includes('--quick');
/** The value after `flag` on the command line, if any. */
const option = (flag: string) => {
  const at = process.argv.indexOf(flag);
  return at >= 0 ? process.argv[at + 1] : undefined;
};
// `--runs N` and `--only a,b` measure a few scenes more often: timings vary by ±20% here.
const RUNS = Number(option('--runs') ?? (quick ? 1 : 3));
const only = option('--only')?.split(',');
const stopOnly = process.argv.includes('--stop');
const interactiveOnly = process.argv.includes('--interactive');
/**
 * `--critical-path`: a render's fixed cost alone, on the small corpus scenes it dominates (or the
 * `--only` ones): where the time from the click to "done" goes outside the workers' tiles.
 */
const criticalPathOnly = process.argv.includes('--critical-path');
/** `--path`: the path traced scenes alone (bench/browser-path.ts), without writing the generated scenes the others need. */
const pathOnly = process.argv.includes('--path');
/**
 * `--frame-messages`: the page paints the tiles on its own thread, as where it is not
 * cross-origin isolated (`?frame=messages`), instead of its workers into a shared frame; for a
 * paired comparison of the two in one build.
 */
const appUrl = (url: string) => (process.argv.includes('--frame-messages') ? `${url}?frame=messages` : url);
const CRITICAL_PATH_SCENES = ['ball', 'sphere_checkerboard', 'perlin', 'texturing_cut'];
const CRITICAL_PATH_RUNS = 9;
/** The corpus scene with the most work per tile (the slowest of the corpus). */
const STOP_SCENE = 'cylinders_3-spheres_reflect';
const STOP_RUNS = 5;
/** Scenes whose render takes less than this are timed as Live re-renders too, from a keystroke. */
const LIVE_SCENE_MS = 1000;
const LIVE_RUNS = 5;

interface Case {
  readonly group: string;
  readonly name: string;
  /** The URL fragment that opens it. */
  readonly fragment: string;
  readonly ms2012?: { total: number; firstPass: number };
}

const cases: Case[] = [];
if (existsSync(join(corpus, 'scenes'))) {
  const timings = JSON.parse(readFileSync(join(corpus, 'timings.json'), 'utf8')) as {
    scenes: { name: string; ms_total: number; ms_first_pass32: number }[];
  };
  for (const f of readdirSync(join(corpus, 'scenes')).filter((f) => f.endsWith('.rt')).sort()) {
    const name = f.slice(0, -3);
    const known = timings.scenes.find((s) => s.name === name);
    cases.push({
      group: 'corpus',
      name,
      fragment: `url=/bench-scenes/corpus/${f}`,
      ms2012: known && { total: known.ms_total, firstPass: known.ms_first_pass32 },
    });
  }
} else {
  console.error(`(no corpus at ${corpus}: its scenes are left out)`);
}
for (const f of readdirSync(join(root, 'scenes')).filter((f) => f.endsWith('.rt')).sort()) {
  cases.push({ group: 'project', name: f.slice(0, -3), fragment: f.slice(0, -3) });
}
// A million spheres is 84 MB of text, which the page holds in its editor and parses and compiles in its language worker:
// it runs only when asked for (`-- --million`).
const million = process.argv.includes('--million');
const series = quick ? SPHERE_SERIES.slice(0, 3) : SPHERE_SERIES.filter((count) => million || count < 1_000_000);
for (const count of series) {
  cases.push({ group: 'sphere series', name: `spheres-${count}`, fragment: `url=/bench-scenes/series/spheres-${count}.rt` });
}
// The terrain's OBJ file (written after the build, which empties dist/) beside a scene that draws it.
const TERRAIN_CASE = 'terrain-1M';
if (!quick && !pathOnly) {
  terrainObj();
  // Beside the models folder, which its `mesh models/terrain.obj` names.
  writeFileSync(join(BENCH_MODELS, '..', 'terrain.rt'), terrainScene());
  cases.push({ group: 'meshes', name: TERRAIN_CASE, fragment: 'url=/bench-scenes/terrain.rt' });
}
if (only) cases.splice(0, cases.length, ...cases.filter((c) => only.includes(c.name)));
/** The big scenes the page must stay interactive with, by sphere count. */
const INTERACTIVE_SERIES = million ? [100_000, 1_000_000] : [100_000];

/** Generated sphere-series texts by count (the million-sphere one takes seconds to make). */
const seriesTexts = new Map<number, string>();
const seriesText = (count: number) => seriesTexts.get(count) ?? seriesTexts.set(count, sphereSeriesScene(count)).get(count)!;

/**
 * The generated scenes are written into the build the preview server serves (dist/, made for
 * this run), so the page fetches them as from any static host: answering 84 MB through the
 * browser's request interception would measure that instead.
 */
const servedSeries = join(root, 'dist', 'bench-scenes', 'series');
mkdirSync(servedSeries, { recursive: true });
for (const count of pathOnly ? [] : new Set([...series, ...(stopOnly ? [] : INTERACTIVE_SERIES)])) {
  writeFileSync(join(servedSeries, `spheres-${count}.rt`), seriesText(count));
}

/** Answers the page's requests for /bench-scenes/corpus/… from the corpus folder. */
async function serveBenchScenes(page: Page): Promise<void> {
  await page.route('**/bench-scenes/corpus/**', async (route) => {
    const path = decodeURIComponent(new URL(route.request().url()).pathname);
    const headers = { 'Cross-Origin-Resource-Policy': 'same-origin' };
    const file = path.startsWith('/bench-scenes/corpus/') ? join(corpus, 'scenes', path.slice('/bench-scenes/corpus/'.length)) : '';
    if (file && existsSync(file)) return route.fulfill({ status: 200, path: file, headers });
    return route.fulfill({ status: 404, body: 'not found' });
  });
}

/** Opens a scene by its fragment and waits for the render that opening starts. */
async function openScene(page: Page, fragment: string): Promise<void> {
  await page.evaluate((value) => {
    // Forget the last scene's "done", so that only the new scene's opening render can end the wait.
    const status = document.querySelector<HTMLElement>('#render-status');
    if (status) status.dataset.state = 'opening';
    location.hash = value;
  }, fragment);
  await page.waitForFunction(
    (value) => decodeURIComponent(location.hash.slice(1)).endsWith(value.replace(/^url=/, '')) &&
      document.querySelector('#render-status')?.getAttribute('data-state') === 'done',
    fragment,
    { timeout: 300_000 },
  );
}

/**
 * Ms from a click on Stop (the event's own time stamp, so time the click waited for a busy main
 * thread counts) to `data-state="stopped"`, each taken while the last pass is being traced.
 */
async function measureStop(page: Page): Promise<number[]> {
  const times: number[] = [];
  for (let run = 0; run < STOP_RUNS; run++) {
    await page.getByRole('button', { name: 'Ray Trace', exact: true }).click();
    await page.waitForSelector('#render-status[data-pass="1"][data-state="rendering"]', { state: 'attached', timeout: 60_000 });
    await page.evaluate(() => {
      const probe: { clicked?: number; stopped?: number } = {};
      (window as unknown as { stopProbe: typeof probe }).stopProbe = probe;
      document.querySelector('#stop')!.addEventListener('click', (event) => (probe.clicked = event.timeStamp), { once: true, capture: true });
      const status = document.querySelector('#render-status')!;
      const observer = new MutationObserver(() => {
        if (status.getAttribute('data-state') === 'stopped') {
          probe.stopped = performance.now();
          observer.disconnect();
        }
      });
      observer.observe(status, { attributes: true, attributeFilter: ['data-state'] });
    });
    await page.getByRole('button', { name: 'Stop', exact: true }).click();
    await page.waitForSelector('#render-status[data-state="stopped"]', { state: 'attached' });
    times.push(Math.round(await page.evaluate(() => {
      const probe = (window as unknown as { stopProbe: { clicked: number; stopped: number } }).stopProbe;
      return probe.stopped - probe.clicked;
    })));
  }
  return times;
}

/** A scene's render from a Ray Trace click to "done", in steps (medians over the runs, ms). */
interface CriticalPath {
  readonly name: string;
  /** Click → the packed scene in hand and the first tiles posted (`data-ms-compile` + `data-ms-pack`). */
  readonly toDispatch: number;
  /** The first tiles posted → the first tile back. */
  readonly toFirstTile: number;
  /** The first tile back → the last one back. */
  readonly tiles: number;
  /** The last tile back → "done" (its painting, the canvas, the status). */
  readonly lastTileToDone: number;
  readonly total: number;
  /** The workers' tracers (mean per worker) and this thread's painting, inside the above. */
  readonly trace: number;
  readonly paint: number;
}

/** Renders each scene `CRITICAL_PATH_RUNS` times after its opening render and splits the time (see `CriticalPath`). */
async function measureCriticalPaths(page: Page, scenes: readonly Case[]): Promise<CriticalPath[]> {
  const paths: CriticalPath[] = [];
  for (const c of scenes) {
    await openScene(page, c.fragment);
    const runs: Record<keyof Omit<CriticalPath, 'name'>, number[]> = { toDispatch: [], toFirstTile: [], tiles: [], lastTileToDone: [], total: [], trace: [], paint: [] };
    for (let run = 0; run < CRITICAL_PATH_RUNS; run++) {
      const status = await rayTrace(page);
      const dispatch = Number(status.msCompile) + Number(status.msPack);
      runs.toDispatch.push(dispatch);
      runs.toFirstTile.push(Number(status.msFirstTile) - dispatch);
      runs.tiles.push(Number(status.msLastTile) - Number(status.msFirstTile));
      runs.lastTileToDone.push(Number(status.msTotal) - Number(status.msLastTile));
      runs.total.push(Number(status.msTotal));
      runs.trace.push(Number(status.msTrace));
      runs.paint.push(Number(status.msPaint));
    }
    paths.push({ name: c.name, ...(Object.fromEntries(Object.entries(runs).map(([step, values]) => [step, median(values)])) as Omit<CriticalPath, 'name'>) });
  }
  return paths;
}

function printCriticalPaths(paths: readonly CriticalPath[]): void {
  const pad = (text: string | number, width: number) => String(text).padStart(width);
  console.log(`a render's critical path, Ray Trace clicked on an open scene (ms, medians of ${CRITICAL_PATH_RUNS}):`);
  console.log(`${'scene'.padEnd(22)}${pad('→posted', 9)}${pad('→tile 1', 9)}${pad('tiles', 7)}${pad('→done', 7)}${pad('total', 7)}${pad('trace', 7)}${pad('paint', 7)}`);
  for (const p of paths) {
    console.log(`${p.name.padEnd(22)}${pad(p.toDispatch, 9)}${pad(p.toFirstTile, 9)}${pad(p.tiles, 7)}${pad(p.lastTileToDone, 7)}${pad(p.total, 7)}${pad(p.trace, 7)}${pad(p.paint, 7)}`);
  }
}

const server = await startPreview();
const browser = await launchChromium();

if (process.argv.includes('--drag')) {
  // The camera drag alone: each light gallery scene in a fresh page, warmed by its opening render.
  const dragged = [];
  try {
    for (const name of only ?? DRAG_SCENES) {
      const page = await openApp(browser, server.url, name);
      try {
        dragged.push(await measureDrag(page, name));
      } finally {
        await page.context().close();
      }
    }
  } finally {
    await browser.close();
    await server.close();
  }
  printDrag(dragged);
  console.log(JSON.stringify({ engine: 'browser', drag: dragged }, null, 1));
  process.exit(0);
}
if (pathOnly) {
  // The path traced scenes alone (`--only` picks among scenes/), in a page of their own.
  const load = () => loadavg()[0].toFixed(2);
  console.log(`the app in headless Chromium ${browser.version()}, ${RUNS} run${RUNS === 1 ? '' : 's'}; load ${load()}`);
  const spp = option('--spp');
  let measured;
  try {
    const page = await openApp(browser, server.url, 'welcome');
    measured = await measurePath(page, root, only ?? PATH_SCENES, RUNS, spp === undefined ? undefined : Number(spp), join(root, 'dist', 'bench-scenes', 'path'), '/bench-scenes/path');
  } finally {
    await browser.close();
    await server.close();
    rmSync(join(root, 'dist', 'bench-scenes'), { recursive: true, force: true });
  }
  printPath(measured, load);
  console.log(JSON.stringify({ engine: 'browser', runs: RUNS, path: measured }, null, 1));
  process.exit(0);
}
const results: Record<string, unknown>[] = [];
const pad = (text: string | number, width: number) => String(text).padStart(width);
console.log(`the app in headless Chromium ${browser.version()}, median of ${RUNS} warm run${RUNS === 1 ? '' : 's'}`);
console.log(`${'group'.padEnd(14)}${'scene'.padEnd(30)}${pad('first ms', 9)}${pad('total ms', 9)}${pad('2012 first', 11)}${pad('2012 total', 11)}${pad('×', 7)}${pad('est. ms', 9)}${pad('key→32', 8)}  compile/pack/trace/paint/workers' paint ms`);
let stopMs: number[] = [];
const criticalPaths: CriticalPath[] = [];
const interactive: InteractiveResult[] = [];
let pageLost = false;
try {
  const page = await openApp(browser, appUrl(server.url), 'welcome');
  await serveBenchScenes(page);
  if (criticalPathOnly) {
    const names = only ?? CRITICAL_PATH_SCENES;
    criticalPaths.push(...(await measureCriticalPaths(page, cases.filter((c) => names.includes(c.name)))));
  }
  for (const c of stopOnly || interactiveOnly || criticalPathOnly ? [] : cases) {
    // Opening a scene renders it: that first render warms the texture cache and the workers.
    const openStarted = performance.now();
    try {
      await openScene(page, c.fragment);
    } catch (error) {
      // The million-sphere scene can take the tab down (out of memory): say so, and end there.
      const message = String((error as Error)?.message ?? error).split('\n')[0];
      results.push({ group: c.group, name: c.name, error: message });
      console.log(`${c.group.padEnd(14)}${c.name.padEnd(30)} failed to open: ${message}`);
      pageLost = true;
      break;
    }
    // From the hash change to "done", as this process sees it (it polls): files, build, first render.
    const msOpen = Math.round(performance.now() - openStarted);
    // A scene whose files did not load renders, with warnings: a figure of it would measure nothing.
    const problems = await page.locator('#problems .problem').allTextContents();
    if (problems.length) console.log(`${c.group.padEnd(14)}${c.name.padEnd(30)} has problems: ${problems.join(' | ')}`);
    if (c.name === TERRAIN_CASE) console.log(`${c.group.padEnd(14)}${c.name.padEnd(30)} opened and rendered in ${msOpen} ms (fetch, OBJ read, hierarchy build, render)`);
    const firstPass: number[] = [];
    const total: number[] = [];
    const statuses: StatusData[] = [];
    for (let run = 0; run < RUNS; run++) {
      const status = await rayTrace(page);
      statuses.push(status);
      firstPass.push(Number(status.msFirstPass));
      total.push(Number(status.msTotal));
    }
    // With Live on, a keystroke renders: the time from the key event to that edit's 32-pass, for
    // the scenes light enough to re-render as one types (spaces typed at the end of the first
    // line, which leave every scene as valid as it was).
    const keyToFirstPass: number[] = [];
    if (median(total) < LIVE_SCENE_MS) {
      await page.locator('.cm-content .cm-line').first().click();
      await page.keyboard.press('End');
      for (let run = 0; run < LIVE_RUNS; run++) {
        const { firstPass } = await typeAndAwaitResults(page, ' ', 10_000);
        if (firstPass !== null) keyToFirstPass.push(firstPass);
        await page.waitForSelector('#render-status[data-state="done"]', { state: 'attached', timeout: 60_000 });
      }
    }
    // Where the time of the median run went, as the page measured it.
    const typical = statuses[total.indexOf(median(total))];
    const stages = Object.fromEntries(
      (['msCompile', 'msPack', 'msTrace', 'msPaint', 'msPaintWorkers'] as const).map((stage) => [stage, Number(typical[stage])]),
    );
    const result = {
      group: c.group,
      name: c.name,
      msFirstPass: median(firstPass),
      msTotal: median(total),
      msOpen,
      runs: total,
      stages,
      engine: typical.engine,
      sceneMemory: typical.sceneMemory,
      msEstimate: Number(typical.msEstimate),
      msKeyToFirstPass: keyToFirstPass.length ? median(keyToFirstPass) : null,
      ms2012: c.ms2012,
    };
    results.push(result);
    const speedup = c.ms2012 ? (c.ms2012.total / result.msTotal).toFixed(1) : '';
    console.log(
      `${c.group.padEnd(14)}${c.name.padEnd(30)}${pad(result.msFirstPass, 9)}${pad(result.msTotal, 9)}` +
        `${pad(c.ms2012?.firstPass ?? '', 11)}${pad(c.ms2012?.total ?? '', 11)}${pad(speedup, 7)}` +
        `${pad(result.msEstimate, 9)}${pad(result.msKeyToFirstPass ?? '', 8)}  ` +
        Object.values(stages).join('/'),
    );
  }
  const stopCase = cases.find((c) => c.name === STOP_SCENE);
  if (stopCase && !pageLost && !interactiveOnly && !criticalPathOnly) {
    await openScene(page, stopCase.fragment);
    stopMs = await measureStop(page);
    console.log(`Stop during the last pass of ${STOP_SCENE}: ${stopMs.join(', ')} ms from the click to "stopped"`);
  }
  await page.context().close();
  if (!stopOnly && !quick && !criticalPathOnly) {
    // Each big scene in a fresh page of its own, so the measurements are not those of a page
    // that has held the scenes above.
    // The welcome scene (65 lines) first: what "as smooth as a small scene" means on this machine.
    const interactiveCases = [
      { name: 'welcome', fragment: 'welcome', megabytes: +(readFileSync(join(root, 'scenes', 'welcome.rt'), 'utf8').length / 1e6).toFixed(3) },
      ...INTERACTIVE_SERIES.map((count) => ({
        name: `spheres-${count}`,
        fragment: `url=/bench-scenes/series/spheres-${count}.rt`,
        megabytes: +(seriesText(count).length / 1e6).toFixed(1),
      })),
    ];
    for (const { name, fragment, megabytes } of interactiveCases) {
      // Opened from another scene, so that opening this one is a change of scene.
      const big = await openApp(browser, server.url, name === 'welcome' ? 'ambient' : 'welcome');
      await serveBenchScenes(big);
      try {
        interactive.push(await measureInteractive(big, name, fragment, megabytes));
      } catch (error) {
        interactive.push({ name, megabytes, error: String((error as Error)?.message ?? error).split('\n')[0] } as InteractiveResult);
      } finally {
        await big.context().close().catch(() => {});
      }
    }
    printInteractive(interactive);
  }
} finally {
  await browser.close();
  await server.close();
  rmSync(join(root, 'dist', 'bench-scenes'), { recursive: true, force: true });
}
const corpusResults = results.filter((r) => r.group === 'corpus') as { msTotal: number; msFirstPass: number; ms2012?: { total: number } }[];
if (corpusResults.length) {
  const ours = corpusResults.reduce((sum, r) => sum + r.msTotal, 0);
  const theirs = corpusResults.reduce((sum, r) => sum + (r.ms2012?.total ?? 0), 0);
  console.log(`corpus: ${ours} ms in all, against ${theirs} ms for the 2012 program (${(theirs / ours).toFixed(1)}×); slowest first pass ${Math.max(...corpusResults.map((r) => r.msFirstPass))} ms`);
}
if (criticalPaths.length) printCriticalPaths(criticalPaths);
console.log(JSON.stringify({ engine: 'browser', runs: RUNS, scenes: results, stopMs, interactive, criticalPaths }, null, 1));
