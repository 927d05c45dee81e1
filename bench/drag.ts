/**
 * How closely the image follows a camera drag (`npm run bench:browser -- --drag`): on each light
 * gallery scene, a mouse drag across the image (a move every 16 ms for 3 s, as a hand moves a
 * mouse), and in the page a MutationObserver on `#render-status` counting the views whose 32-pass
 * reached the canvas while `data-drag` was set. Frames per second = those views / the drag's
 * time; the lag is from a pointer move to the first 32-pass painted after it (the median).
 */

import type { Page } from 'playwright';
import { median } from './median.ts';

/** The light gallery scenes: those whose whole render takes well under a second here. */
export const DRAG_SCENES = ['welcome', 'ambient', 'draft', 'bowls', 'columns', 'glass', 'pokeballs', 'unlit'];
const DRAG_MS = 3000;
const MOVE_EVERY_MS = 16;

export interface DragResult {
  readonly name: string;
  readonly framesPerSecond: number;
  readonly views: number;
  readonly msLag: number;
}

interface DragProbe {
  views: number[];
  moves: number[];
}

/** Drags across the scene open in `page` and measures the views shown. */
export async function measureDrag(page: Page, name: string): Promise<DragResult> {
  await page.evaluate(() => {
    const probe: DragProbe = { views: [], moves: [] };
    (window as unknown as { dragProbe: DragProbe }).dragProbe = probe;
    const status = document.querySelector('#render-status') as HTMLElement;
    new MutationObserver(() => {
      if (status.dataset.drag !== undefined && status.dataset.msFirstPass !== undefined) probe.views.push(performance.now());
    }).observe(status, { attributes: true, attributeFilter: ['data-ms-first-pass'] });
    document.querySelector('canvas#render')!.addEventListener('pointermove', (event) => probe.moves.push((event as PointerEvent).timeStamp));
  });
  const box = (await page.locator('canvas#render').boundingBox())!;
  const start = { x: box.x + box.width * 0.3, y: box.y + box.height * 0.5 };
  await page.mouse.move(start.x, start.y);
  await page.mouse.down();
  const began = Date.now();
  let step = 0;
  while (Date.now() - began < DRAG_MS) {
    step++;
    const t = (Date.now() - began) / DRAG_MS;
    await page.mouse.move(start.x + box.width * 0.4 * t, start.y + Math.sin(t * Math.PI * 2) * box.height * 0.15);
    await page.waitForTimeout(MOVE_EVERY_MS);
  }
  const probe = await page.evaluate(() => (window as unknown as { dragProbe: DragProbe }).dragProbe);
  await page.mouse.up();
  await page.waitForSelector('#render-status[data-state="done"]:not([data-drag])', { state: 'attached', timeout: 60_000 });
  const first = probe.moves[0] ?? 0;
  const last = probe.moves[probe.moves.length - 1] ?? first;
  const views = probe.views.filter((t) => t >= first && t <= last + 1);
  const lags = probe.moves.map((move) => probe.views.find((view) => view >= move)).map((view, i) => (view === undefined ? NaN : view - probe.moves[i])).filter(Number.isFinite);
  return {
    name,
    views: views.length,
    framesPerSecond: +(views.length / ((last - first) / 1000)).toFixed(1),
    msLag: Math.round(median(lags)),
  };
}

/** Prints the drag results as a table. */
export function printDrag(results: readonly DragResult[]): void {
  console.log(`camera drag, ${DRAG_MS / 1000} s each (pointer moves every ${MOVE_EVERY_MS} ms):`);
  console.log(`${'scene'.padEnd(14)}${'views'.padStart(7)}${'views/s'.padStart(9)}${'lag ms'.padStart(8)}`);
  for (const r of results) console.log(`${r.name.padEnd(14)}${String(r.views).padStart(7)}${String(r.framesPerSecond).padStart(9)}${String(r.msLag).padStart(8)}`);
}
