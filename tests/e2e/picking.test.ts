/**
 * The image points into the text, and back: a click on an item of the canvas puts the editor's
 * cursor on the first line of its block, whatever the canvas's display scaling, a click on the
 * background says so, and the cursor in an item block outlines that item over the image (a
 * contour around it, nothing over it) without touching the render's pixels.
 */

import { readFileSync } from 'node:fs';
import type { Browser, Page } from 'playwright';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { loadSceneFile } from '../../src/node/load-scene.ts';
import { parse } from '../../src/scene-lang/index.ts';
import { probeItem, type PackedScene } from '../../src/tracer/index.ts';
import { launchChromium } from '../../scripts/support/chromium.ts';
import { sceneFile } from './support/cli-reference.ts';
import { centreOf, clickPixel, cursorLine } from './support/canvas-pointer.ts';
import { canvasPixels, differingBytes, openApp } from '../../scripts/support/app-page.ts';
import { startPreview, type PreviewServer } from '../../scripts/support/preview-server.ts';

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

  it('a click on a group copy picks its template’s item block and names the group block', async () => {
    const page = await openApp(browser, server.url, 'pokeballs');
    try {
      const { packed, scene } = await loadSceneFile(sceneFile('pokeballs'));
      const text = readFileSync(sceneFile('pokeballs'), 'utf8');
      const lineOf = (block: number) => text.slice(0, blockStart(text, block)).split('\n').length;
      const size = await page.$eval('canvas#render', (element) => [(element as HTMLCanvasElement).width, (element as HTMLCanvasElement).height]);
      const copy = [...scene!.items.groupBlock].findIndex((group, item) => group >= 0 && firstPixelOf(packed!, item, size[0], size[1]) !== null);
      const at = firstPixelOf(packed!, copy, size[0], size[1])!;
      await clickPixel(page, at.x, at.y);
      const templateLine = lineOf(scene!.items.sourceBlock[copy]);
      await page.waitForSelector(`#render-status[data-picked-line="${templateLine}"]`, { state: 'attached' });
      expect(await cursorLine(page)).toBe(templateLine);
      expect(await page.textContent('#render-status .pick-line')).toContain(`group at line ${lineOf(scene!.items.groupBlock[copy])}`);
    } finally {
      await page.context().close();
    }
  });

  it('a click on the background says so', async () => {
    const page = await openApp(browser, server.url, 'welcome');
    try {
      expect(probeItem(welcome, 240, 10)).toBe(-1);
      await clickPixel(page, 240, 10);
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

/** The RGBA of pixel (x, y) of the outline overlay. */
const overlayPixel = (page: Page, x: number, y: number) =>
  page.$eval(
    'canvas#pick-overlay',
    (element, [x, y]) => [...(element as HTMLCanvasElement).getContext('2d')!.getImageData(x, y, 1, 1).data],
    [x, y] as const,
  );

/** Puts the editor's cursor at the start of 1-based line `line`, with the keyboard. */
async function cursorToLine(page: Page, line: number): Promise<void> {
  await page.locator('.cm-content').click();
  await page.keyboard.press('ControlOrMeta+Home');
  // Lines wrap, so ArrowDown moves by lines on screen: press it until the cursor is on the line.
  for (let presses = 0; presses < 1000 && (await cursorLine(page)) < line; presses++) await page.keyboard.press('ArrowDown');
  expect(await cursorLine(page)).toBe(line);
}

describe('outlining the item at the cursor', () => {
  it('the cursor in an item block outlines that item over the image, and the render’s pixels stay as they were', async () => {
    const page = await openApp(browser, server.url, 'welcome');
    try {
      const before = await canvasPixels(page);
      expect(await page.$eval('canvas#pick-overlay', (element) => (element as HTMLCanvasElement).hidden)).toBe(true);
      // Inside the red ball's block, on its `type` line.
      await cursorToLine(page, redBallLine + 2);
      await page.waitForSelector('canvas#pick-overlay:not([hidden])', { state: 'attached' });
      // A contour around the ball, never over it (issue 20, defect 2): its centre is the render's own.
      const red = centreOf(welcome, RED_BALL);
      expect((await overlayPixel(page, red.x, red.y))[3]).toBe(0);
      // The outline is the item's: the background and the other balls stay clear.
      const green = centreOf(welcome, 3);
      expect((await overlayPixel(page, green.x, green.y))[3]).toBe(0);
      expect((await overlayPixel(page, 240, 10))[3]).toBe(0);
      // Every pixel of the overlay that is not clear lies off the red ball, within 3 pixels of it.
      const overlay = await page.$eval('canvas#pick-overlay', (element) => {
        const canvas = element as HTMLCanvasElement;
        return [...canvas.getContext('2d')!.getImageData(0, 0, canvas.width, canvas.height).data].filter((_, i) => i % 4 === 3);
      });
      expect(overlay.length).toBe(480 * 360);
      const nearRedBall = (x: number, y: number) => {
        for (let dy = -3; dy <= 3; dy++) for (let dx = -3; dx <= 3; dx++) if (probeItem(welcome, x + dx, y + dy) === RED_BALL) return true;
        return false;
      };
      let outlined = 0;
      for (let y = 0; y < 360; y += 5) {
        for (let x = 0; x < 480; x += 5) {
          if (overlay[y * 480 + x] === 0) continue;
          outlined++;
          expect(probeItem(welcome, x, y)).not.toBe(RED_BALL);
          expect(nearRedBall(x, y)).toBe(true);
        }
      }
      expect(outlined).toBeGreaterThan(0);
      expect(differingBytes(await canvasPixels(page), before)).toBe(0);
      // Out of every block: no outline.
      await cursorToLine(page, 1);
      await page.waitForSelector('canvas#pick-overlay[hidden]', { state: 'attached' });
    } finally {
      await page.context().close();
    }
  });

  it('the cursor in a group template outlines every copy of it', async () => {
    const page = await openApp(browser, server.url, 'pokeballs');
    try {
      const { packed, scene } = await loadSceneFile(sceneFile('pokeballs'));
      const items = scene!.items;
      // The first template item that is drawn more than once.
      const copies = [...items.sourceBlock].map((block, item) => ({ block, item })).filter(({ block }) => block === items.sourceBlock[items.count - 1]);
      expect(copies.length).toBeGreaterThan(1);
      const text = readFileSync(sceneFile('pokeballs'), 'utf8');
      const blockLine = text.slice(0, blockStart(text, copies[0].block)).split('\n').length;
      await cursorToLine(page, blockLine + 2);
      await page.waitForSelector('canvas#pick-overlay:not([hidden])', { state: 'attached' });
      const size = await page.$eval('canvas#pick-overlay', (element) => [(element as HTMLCanvasElement).width, (element as HTMLCanvasElement).height]);
      // Each copy that is seen somewhere is outlined there.
      let outlinedCopies = 0;
      for (const { item } of copies) {
        const at = firstPixelOf(packed!, item, size[0], size[1]);
        if (!at) continue;
        // Inside the copy the render shows through; just off its edge (to the right) is the contour.
        expect((await overlayPixel(page, at.x, at.y))[3]).toBe(0);
        let x = at.x;
        while (x < size[0] - 1 && probeItem(packed!, x, at.y) === item) x++;
        if (copies.some((copy) => copy.item === probeItem(packed!, x, at.y))) continue; // another copy, outlined itself
        expect((await overlayPixel(page, x, at.y))[3]).toBeGreaterThan(0);
        outlinedCopies++;
      }
      expect(outlinedCopies).toBeGreaterThan(1);
    } finally {
      await page.context().close();
    }
  });
});

/** The offset where block `index` of `text` starts (its name), read with the parser. */
function blockStart(text: string, index: number): number {
  return parse(text).ast.blocks[index].span.from;
}

/** A pixel (on a grid of 4) that shows `item`, or null. */
/**
 * The first pixel (on a grid of 4) that shows `item` with all eight neighbours showing it too: a
 * click lands on whole CSS pixels (the browser rounds the event's position), which at a
 * fitted canvas's scale may fall in the pixel beside the one aimed at.
 */
function firstPixelOf(packed: PackedScene, item: number, width: number, height: number): { x: number; y: number } | null {
  const shows = (x: number, y: number) => x >= 0 && y >= 0 && x < width && y < height && probeItem(packed, x, y) === item;
  for (let y = 0; y < height; y += 4) {
    for (let x = 0; x < width; x += 4) {
      if (!shows(x, y)) continue;
      let inside = true;
      for (let dy = -1; dy <= 1 && inside; dy++) for (let dx = -1; dx <= 1 && inside; dx++) inside = shows(x + dx, y + dy);
      if (inside) return { x, y };
    }
  }
  return null;
}
