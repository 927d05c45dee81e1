/**
 * Pointing at the rendered image in e2e tests: where an item is drawn (found with the tracer in
 * the test process), a click on one image pixel through the canvas's display scaling, and the
 * editor line the cursor is on.
 */

import type { Page } from 'playwright';
import { probeItem, type PackedScene } from '../../../src/tracer/index.ts';

/** The mean of the image pixels of a 480×360 scene that show `item` (every second pixel probed). */
export function centreOf(packed: PackedScene, item: number): { x: number; y: number } {
  let sumX = 0, sumY = 0, count = 0;
  for (let y = 0; y < 360; y += 2) {
    for (let x = 0; x < 480; x += 2) {
      if (probeItem(packed, x, y) !== item) continue;
      sumX += x;
      sumY += y;
      count++;
    }
  }
  return { x: Math.round(sumX / count), y: Math.round(sumY / count) };
}

/** Clicks image pixel (x, y) of the canvas, through its display scaling. */
export async function clickPixel(page: Page, x: number, y: number): Promise<void> {
  const { left, top, scaleX, scaleY } = await page.$eval('canvas#render', (element) => {
    const canvas = element as HTMLCanvasElement;
    const rect = canvas.getBoundingClientRect();
    return { left: rect.left, top: rect.top, scaleX: rect.width / canvas.width, scaleY: rect.height / canvas.height };
  });
  await page.mouse.click(left + (x + 0.5) * scaleX, top + (y + 0.5) * scaleY);
}

/**
 * The 1-based line the editor's cursor is on, from the active line's gutter number (which
 * CodeMirror settles in its measure phase: read after two frames, not while a scroll is redrawn).
 */
export async function cursorLine(page: Page): Promise<number> {
  await page.evaluate(() => new Promise((resolve) => requestAnimationFrame(() => requestAnimationFrame(resolve))));
  return page.$eval('.cm-lineNumbers .cm-activeLineGutter', (element) => Number(element.textContent));
}
