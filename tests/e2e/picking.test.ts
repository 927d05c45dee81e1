/**
 * The image points into the text: a click on an item of the canvas puts the editor's cursor on
 * the first line of its block, whatever the canvas's display scaling, and a click on the
 * background says so.
 */

import { readFileSync } from 'node:fs';
import type { Browser, Page } from 'playwright';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { loadSceneFile } from '../../src/node/load-scene.ts';
import { probeItem, type PackedScene } from '../../src/tracer/index.ts';
import { launchChromium } from './support/chromium.ts';
import { sceneFile } from './support/cli-reference.ts';
import { openApp } from './support/app-page.ts';
import { startPreview, type PreviewServer } from './support/preview-server.ts';

let server: PreviewServer;
let browser: Browser;
let welcome: PackedScene;
const welcomeText = readFileSync(sceneFile('welcome'), 'utf8');

/** welcome.rt draws the floor, then the red, mirror and green balls, in text order. */
const RED_BALL = 1;
/** The 1-based line where the red ball's item block starts. */
const redBallLine = welcomeText.split('\n').findIndex((line) => line.includes('# red ball')) + 1;

beforeAll(async () => {
  server = await startPreview();
  browser = await launchChromium();
  welcome = (await loadSceneFile(sceneFile('welcome'))).packed!;
});

afterAll(async () => {
  await browser?.close();
  await server?.close();
});

/** The mean of the image pixels that show `item`, found with the tracer in this process. */
function centreOf(packed: PackedScene, item: number): { x: number; y: number } {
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
async function clickPixel(page: Page, x: number, y: number): Promise<void> {
  const { left, top, scaleX, scaleY } = await page.$eval('canvas#render', (element) => {
    const canvas = element as HTMLCanvasElement;
    const rect = canvas.getBoundingClientRect();
    return { left: rect.left, top: rect.top, scaleX: rect.width / canvas.width, scaleY: rect.height / canvas.height };
  });
  await page.mouse.click(left + (x + 0.5) * scaleX, top + (y + 0.5) * scaleY);
}

/** The line number of the editor's cursor (CodeMirror marks its line in the line-number gutter). */
const cursorLine = (page: Page) => page.$eval('.cm-lineNumbers .cm-activeLineGutter', (element) => Number(element.textContent));

const pickedLine = (page: Page) => page.$eval('#render-status', (element) => (element as HTMLElement).dataset.pickedLine);

describe('picking items on the canvas', () => {
  it.each([800, 1900])('a click on the red ball at %i px wide puts the cursor on the first line of its block', async (width) => {
    const page = await openApp(browser, server.url, 'welcome', { width, height: 860 });
    try {
      const shownWidth = await page.$eval('canvas#render', (element) => element.getBoundingClientRect().width);
      // Each size scales the canvas differently (neither shows it pixel for pixel).
      expect(shownWidth).not.toBe(480);
      const red = centreOf(welcome, RED_BALL);
      await clickPixel(page, red.x, red.y);
      await page.waitForSelector('#render-status[data-picked-line]', { state: 'attached' });
      expect(await pickedLine(page)).toBe(String(redBallLine));
      expect(await cursorLine(page)).toBe(redBallLine);
      expect(await page.textContent('#render-status .pick-line')).toContain(`line ${redBallLine}`);
    } finally {
      await page.context().close();
    }
  });

  it('a click on the background says so', async () => {
    const page = await openApp(browser, server.url, 'welcome');
    try {
      expect(probeItem(welcome, 240, 0)).toBe(-1);
      await clickPixel(page, 240, 0);
      await page.waitForSelector('#render-status[data-picked-line="none"]', { state: 'attached' });
      expect(await page.textContent('#render-status .pick-line')).toContain('Background');
    } finally {
      await page.context().close();
    }
  });

  it('hovering the canvas names the item under the pointer', async () => {
    const page = await openApp(browser, server.url, 'welcome');
    try {
      const red = centreOf(welcome, RED_BALL);
      const { left, top, scale } = await page.$eval('canvas#render', (element) => {
        const rect = element.getBoundingClientRect();
        return { left: rect.left, top: rect.top, scale: rect.width / (element as HTMLCanvasElement).width };
      });
      await page.mouse.move(left + (red.x + 0.5) * scale, top + (red.y + 0.5) * scale);
      await page.waitForFunction((line) => document.querySelector('#render-status .pick-line')?.textContent?.includes(`sphere · item at line ${line}`), redBallLine);
    } finally {
      await page.context().close();
    }
  });
});
