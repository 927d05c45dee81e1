/**
 * `npx tsx bench/interactive-pair.ts OLD_DIR [--bursts N] [--scenes welcome,spheres-100000]`: the
 * keystroke → frame figures of bench/interactive.ts (`KeyTiming`) for two builds of the app,
 * paired: this tree's `dist/` and that of another checkout at OLD_DIR (each built with
 * `npx vite build` first), each served by its own `vite preview`. Each scene is opened in one page
 * of each build, held open, and the two take turns typing bursts of 10 characters at 10 a second
 * (the order flipped every burst, each burst's last render finished before the other page types),
 * so that a shared machine's load falls on both alike within seconds; then as many single
 * keystrokes each, taking turns, each timed to its diagnostics shown and its 32-pass painted
 * (`typeAndAwaitResults`). Prints each burst's medians, then the medians of every keystroke, with
 * the load average at the start and the end.
 */

import { existsSync, mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { loadavg } from 'node:os';
import { join, resolve } from 'node:path';
import type { AddressInfo } from 'node:net';
import { preview } from 'vite';
import { launchChromium } from '../scripts/support/chromium.ts';
import { openApp } from '../scripts/support/app-page.ts';
import type { Page } from 'playwright';
import { openForTyping, typeAndAwaitResults, typeBurst, type KeyTiming } from './interactive.ts';
import { sphereSeriesScene } from './sphere-series.ts';
import { median } from './median.ts';
import { roundOrder } from './timing.ts';

const args = process.argv.slice(2);
const option = (flag: string) => (args.includes(flag) ? args[args.indexOf(flag) + 1] : undefined);
const trees = { new: resolve(import.meta.dirname, '..'), old: resolve(args[0] ?? '') };
const bursts = Number(option('--bursts') ?? 6);
const scenes = (option('--scenes') ?? 'welcome,spheres-100000').split(',');
for (const dir of Object.values(trees)) {
  if (!existsSync(join(dir, 'dist', 'index.html'))) {
    console.error(`no build at ${dir}/dist: run \`npx vite build\` there first (usage: npx tsx bench/interactive-pair.ts OLD_DIR)`);
    process.exit(1);
  }
}

const SPHERES = 100_000;
const seriesText = sphereSeriesScene(SPHERES);
const cases = [
  { name: 'welcome', fragment: 'welcome', from: 'ambient', megabytes: +(readFileSync(join(trees.new, 'scenes', 'welcome.rt'), 'utf8').length / 1e6).toFixed(3) },
  { name: `spheres-${SPHERES}`, fragment: `url=/bench-scenes/series/spheres-${SPHERES}.rt`, from: 'welcome', megabytes: +(seriesText.length / 1e6).toFixed(1) },
].filter((c) => scenes.includes(c.name));

/** Serves `dir`'s build with its own vite config (so the isolation headers are sent); returns its URL. */
async function serve(dir: string) {
  const served = join(dir, 'dist', 'bench-scenes', 'series');
  mkdirSync(served, { recursive: true });
  writeFileSync(join(served, `spheres-${SPHERES}.rt`), seriesText);
  const server = await preview({ root: dir, configFile: join(dir, 'vite.config.ts'), logLevel: 'warn', preview: { host: '127.0.0.1', port: 0, open: false } });
  const address = server.httpServer.address() as AddressInfo;
  return { url: `http://127.0.0.1:${address.port}/`, close: () => server.close() };
}

const servers = { new: await serve(trees.new), old: await serve(trees.old) };
const browser = await launchChromium();
const loadAtStart = loadavg().map((l) => l.toFixed(2)).join(' ');
const pad = (text: string | number | null, width: number) => String(text ?? '–').padStart(width);
const known = (values: readonly (number | null)[]) => values.filter((v): v is number => v !== null);
const med = (values: readonly (number | null)[]) => (known(values).length ? median(known(values)) : null);
/** The medians of some keystrokes' figures. */
const summary = (keys: readonly KeyTiming[]) =>
  `shown ${pad(med(keys.map((k) => k.shown)), 4)}  paint ${pad(med(keys.map((k) => k.paint)), 4)}  after type ${pad(med(keys.map((k) => k.afterType)), 4)}`;
const keys: Record<string, Record<'new' | 'old', KeyTiming[]>> = {};
/** Single keystrokes' times to their diagnostics shown and (Live) their 32-pass painted. */
const results: Record<string, Record<'new' | 'old', { diagnostics: number | null; firstPass: number | null }[]>> = {};

/** A page of `build` with the case's scene open, idle, and the cursor in its first item's radius. */
async function openCase(build: 'new' | 'old', c: (typeof cases)[number]): Promise<Page> {
  const page = await openApp(browser, servers[build].url, c.from);
  await openForTyping(page, c.fragment);
  // A whole radius ("40") gets a decimal point, so the digits typed after it keep the sphere's size.
  if (c.name === 'welcome') await page.keyboard.type('.');
  await page.waitForSelector('#render-status[data-state="done"]', { state: 'attached', timeout: 60_000 });
  return page;
}

try {
  for (const c of cases) {
    keys[c.name] = { new: [], old: [] };
    const pages = { old: await openCase('old', c), new: await openCase('new', c) };
    try {
      for (let burst = 0; burst < bursts; burst++) {
        for (const build of roundOrder(burst, ['old', 'new'] as const)) {
          const typed = await typeBurst(pages[build]);
          // The burst's last render ends before the other page types.
          await pages[build].waitForSelector('#render-status[data-state="done"]', { state: 'attached', timeout: 60_000 });
          keys[c.name][build].push(...typed);
          console.log(`${c.name.padEnd(16)}burst ${String(burst + 1).padStart(2)} ${build.padEnd(4)}${summary(typed)}  (load ${loadavg()[0].toFixed(2)})`);
        }
      }
      // Then single keystrokes, each left to settle, the builds taking turns.
      results[c.name] = { new: [], old: [] };
      for (let key = 0; key < bursts; key++) {
        for (const build of roundOrder(key, ['old', 'new'] as const)) {
          results[c.name][build].push(await typeAndAwaitResults(pages[build], '1', 15_000));
          await pages[build].waitForSelector('#render-status[data-state="done"]', { state: 'attached', timeout: 60_000 });
          await pages[build].waitForTimeout(500);
        }
      }
    } finally {
      await pages.old.context().close();
      await pages.new.context().close();
    }
  }
} finally {
  await browser.close();
  await servers.new.close();
  await servers.old.close();
}

console.log(`\nmedians of every keystroke, ${bursts} bursts of 10 each (ms; old = ${trees.old}, new = ${trees.new}); load at the start ${loadAtStart}, at the end ${loadavg().map((l) => l.toFixed(2)).join(' ')}`);
for (const c of cases) {
  for (const build of ['old', 'new'] as const) {
    const single = results[c.name]?.[build] ?? [];
    console.log(
      `${build.padEnd(4)}${c.name.padEnd(16)}${summary(keys[c.name][build])}` +
        `  key→lint ${pad(med(single.map((r) => r.diagnostics)), 4)}  key→32 ${pad(med(single.map((r) => r.firstPass)), 4)}`,
    );
  }
}
console.log(JSON.stringify({ bench: 'interactive-pair', trees, bursts, keys, results }));
