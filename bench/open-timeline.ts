/**
 * `npx tsx bench/open-timeline.ts [--count N] [--rounds N] [--against DIR] [--idle MS]`, after `npx vite build`
 * (and the same in DIR): where the time of opening a big sphere-series scene goes in the page, from
 * setting `#url=` to the 32-pass painted. Each open is in a fresh page of the built app, opened from
 * the welcome scene; a script run before the app's own wraps `Worker`, so the timeline holds every
 * message to and from each worker as the page's thread sees it (with the language worker's stage
 * times, which its messages carry), the scene file's fetch and the render status. With `--against
 * DIR`, DIR's build (another checkout's `dist/`) is opened too, the two alternating in ABBA order
 * with a pause before each open, and the medians of both are printed: the machine's noise falls on
 * both alike. The app is not changed for this: nothing in it knows it is timed.
 */

import { mkdirSync, rmSync, writeFileSync } from 'node:fs';
import { loadavg } from 'node:os';
import { join, resolve } from 'node:path';
import { pathToFileURL } from 'node:url';
import { launchChromium } from '../scripts/support/chromium.ts';
import { argumentTaker } from './bench-args.ts';
import { median } from './median.ts';
import { sphereSeriesScene } from './sphere-series.ts';
import { roundOrder } from './timing.ts';

const args = process.argv.slice(2);
const { option } = argumentTaker(args);
const count = Number(option('--count') ?? 100_000);
const rounds = Number(option('--rounds') ?? 3);
const against = option('--against');
// How long the page is left alone after its first scene has rendered, before the open: 0 is an
// open at once, before the language worker's warm-up (src/workers/warm-up.ts) can run; a person
// opening a scene a few seconds after the page came up finds it warmed.
const idleMs = Number(option('--idle') ?? 0);
if (args.length > 0) throw new Error(`unknown arguments: ${args.join(' ')} (--count N, --rounds N, --against DIR, --idle MS)`);
const trees = [resolve(import.meta.dirname, '..'), ...(against ? [resolve(against)] : [])];

/** One event of an open: ms from setting the hash, and what happened. */
type Event = [number, string];

/** Runs in the page before the app: records worker messages (the first tile of each kind only). */
function recordWorkerMessages(): void {
  const log: Event[] = [];
  (window as unknown as { openTimeline: Event[] }).openTimeline = log;
  const Original = window.Worker;
  let made = 0;
  window.Worker = class extends Original {
    constructor(url: string | URL, options?: WorkerOptions) {
      super(url, options);
      const name = `${String(url).split('/').pop()!.split(/[-.?]/)[0]}#${made++}`;
      log.push([performance.now(), `${name} started`]);
      this.addEventListener('message', (event: MessageEvent) => {
        const type = String(event.data?.type);
        const seen = type.endsWith('tile-done') && log.some((entry) => entry[1].startsWith(`${name} ← ${type}`));
        if (!seen) log.push([performance.now(), `${name} ← ${type}${event.data?.ms ? ` ${JSON.stringify(event.data.ms)}` : ''}`]);
      });
      const post = this.postMessage.bind(this);
      this.postMessage = (message: unknown, transfer?: unknown) => {
        const type = String((message as { type?: string })?.type);
        if (type !== 'tile' || !log.some((entry) => entry[1] === `${name} → tile`)) log.push([performance.now(), `${name} → ${type}`]);
        post(message, transfer as Transferable[]);
      };
    }
  };
}

/** Opens `fragment` in `page`; returns its timeline, ms from setting the hash, once the 32-pass is painted. */
function openAndRecord(fragment: string): Promise<Event[]> {
  const log = (window as unknown as { openTimeline: Event[] }).openTimeline;
  log.length = 0;
  const status = document.querySelector<HTMLElement>('#render-status')!;
  status.dataset.state = 'opening';
  delete status.dataset.msFirstPass;
  const started = performance.now();
  return new Promise((resolve) => {
    const observer = new MutationObserver(() => {
      log.push([performance.now(), `status ${status.dataset.state}${status.dataset.msFirstPass !== undefined ? ', 32-pass painted' : ''}`]);
      if (status.dataset.msFirstPass === undefined) return;
      observer.disconnect();
      for (const fetched of performance.getEntriesByType('resource') as PerformanceResourceTiming[]) {
        if (!fetched.name.includes('/bench-scenes/')) continue;
        // The preview server gzips the file as it sends it (vite preview's compression, on this
        // machine's cores): the first byte to the last is mostly that, not the page's work.
        log.push(
          [fetched.startTime, 'scene fetch started'],
          [fetched.responseStart, 'scene response started'],
          [fetched.responseEnd, `scene fetched (${(fetched.transferSize / 1e6).toFixed(1)} MB sent, ${(fetched.decodedBodySize / 1e6).toFixed(1)} MB of text)`],
        );
      }
      resolve(log.map(([at, what]): Event => [Math.round(at - started), what]).sort((a, b) => a[0] - b[0]));
    });
    observer.observe(status, { attributes: true, attributeFilter: ['data-state', 'data-ms-first-pass'] });
    location.hash = fragment;
  });
}

const text = sphereSeriesScene(count);
const servers: { tree: string; url: string; close: () => Promise<void> }[] = [];
for (const tree of trees) {
  // Served from the build, as bench/browser.ts serves the series: a fetch like any static host's.
  mkdirSync(join(tree, 'dist', 'bench-scenes', 'series'), { recursive: true });
  writeFileSync(join(tree, 'dist', 'bench-scenes', 'series', `spheres-${count}.rt`), text);
  const { startPreview } = (await import(pathToFileURL(join(tree, 'scripts/support/preview-server.ts')).href)) as typeof import('../scripts/support/preview-server.ts');
  servers.push({ tree, ...(await startPreview()) });
}
const browser = await launchChromium();
const opens = new Map<string, number[]>(trees.map((tree) => [tree, []]));
try {
  for (let round = 0; round < rounds; round++) {
    for (const server of roundOrder(round, servers)) {
      // Let the last page's memory go before the next open.
      await new Promise((done) => setTimeout(done, 3000));
      const context = await browser.newContext({ viewport: { width: 1400, height: 860 } });
      await context.addInitScript(recordWorkerMessages);
      const page = await context.newPage();
      await page.goto(`${server.url}#welcome`);
      await page.waitForSelector('#render-status[data-state="done"]', { state: 'attached', timeout: 60_000 });
      await page.waitForTimeout(idleMs);
      const timeline = await page.evaluate(openAndRecord, `url=/bench-scenes/series/spheres-${count}.rt`);
      const painted = timeline.find(([, what]) => what.endsWith('32-pass painted'))![0];
      opens.get(server.tree)!.push(painted);
      console.log(`${server.tree}, round ${round + 1}: open → 32-pass ${painted} ms (load ${loadavg()[0].toFixed(1)})`);
      for (const [at, what] of timeline) if (at >= 0) console.log(`${String(at).padStart(8)}  ${what}`);
      await context.close();
    }
  }
} finally {
  await browser.close();
  for (const server of servers) {
    await server.close();
    rmSync(join(server.tree, 'dist', 'bench-scenes'), { recursive: true, force: true });
  }
}
for (const [tree, times] of opens) console.log(`${tree}: open → 32-pass ${[...times].sort((a, b) => a - b).join(', ')} ms, median ${median(times)}`);
