/**
 * The page fits its window: the canvas is scaled to fit its pane (or shown 1:1 on request) and
 * never clipped, long status and message lines wrap inside the pane instead of widening it, the
 * status names passes by their squares, and the editor and the gallery have accessible names.
 */

import type { Page } from 'playwright';
import { describe, expect, it } from 'vitest';
import { openApp, setEditorText, waitForState } from '../../scripts/support/app-page.ts';
import { sceneFile } from './support/cli-reference.ts';
import { readFileSync } from 'node:fs';
import { servedApp } from './support/served-app.ts';

const app = servedApp();

/**
 * Where the canvas, its pane and its frame are on screen, and the canvas's own size, once layout
 * has settled: the canvas is refitted by a ResizeObserver, which runs after the layout that
 * resized its pane, so the fitted size is on screen a frame later.
 */
async function geometry(page: Page) {
  await page.evaluate(() => new Promise((resolve) => requestAnimationFrame(() => requestAnimationFrame(resolve))));
  return page.evaluate(() => {
    const box = (selector: string) => {
      const r = document.querySelector(selector)!.getBoundingClientRect();
      return { left: r.left, right: r.right, top: r.top, bottom: r.bottom, width: r.width, height: r.height };
    };
    const canvas = document.querySelector<HTMLCanvasElement>('canvas#render')!;
    const pane = document.querySelector<HTMLElement>('.view-pane')!;
    return {
      canvas: box('canvas#render'),
      frame: box('.canvas-frame'),
      pane: box('.view-pane'),
      window: { width: window.innerWidth, height: window.innerHeight },
      bitmap: { width: canvas.width, height: canvas.height },
      paneOverflows: pane.scrollWidth > pane.clientWidth + 1,
    };
  });
}

type Geometry = Awaited<ReturnType<typeof geometry>>;

function expectFittedInFrame(g: Geometry): void {
  expect(g.canvas.left).toBeGreaterThanOrEqual(g.frame.left - 0.5);
  expect(g.canvas.right).toBeLessThanOrEqual(g.frame.right + 0.5);
  expect(g.canvas.top).toBeGreaterThanOrEqual(g.frame.top - 0.5);
  expect(g.canvas.bottom).toBeLessThanOrEqual(g.frame.bottom + 0.5);
  expect(g.pane.right).toBeLessThanOrEqual(g.window.width + 0.5);
  // The aspect ratio of the image, to within the rounding to whole CSS pixels.
  expect(Math.abs(g.canvas.width / g.canvas.height - g.bitmap.width / g.bitmap.height)).toBeLessThan(0.01);
  // It fills the frame in one direction.
  expect(Math.max(g.canvas.width / g.frame.width, g.canvas.height / g.frame.height)).toBeGreaterThan(0.97);
}

describe('the canvas in its pane', () => {
  for (const [width, height] of [
    [800, 700],
    [1900, 1000],
  ]) {
    it(`is scaled to fit at ${width} px wide, never clipped`, async () => {
      const page = await openApp(app.browser, app.server.url, 'welcome', { width, height });
      const g = await geometry(page);
      expectFittedInFrame(g);
      expect(g.paneOverflows).toBe(false);
      if (width === 1900) expect(g.canvas.width).toBeGreaterThan(g.bitmap.width); // enlarged, not shown tiny
      expect(await page.$eval('canvas#render', (c) => getComputedStyle(c).imageRendering)).toBe('pixelated');
      await page.context().close();
    });
  }

  it('shows the image pixel for pixel with the 1:1 toggle, scrolling where it does not fit, and back', async () => {
    const page = await openApp(app.browser, app.server.url, 'welcome', { width: 800, height: 700 });
    const toggle = page.getByRole('button', { name: '1:1' });
    await toggle.click();
    expect(await toggle.getAttribute('aria-pressed')).toBe('true');
    const actual = await geometry(page);
    expect(actual.canvas.width).toBeCloseTo(actual.bitmap.width, 0);
    expect(actual.canvas.height).toBeCloseTo(actual.bitmap.height, 0);
    // Larger than its frame at this width: the frame scrolls to every part of it.
    const scroll = await page.$eval('.canvas-frame', (frame) => ({ width: frame.scrollWidth, client: frame.clientWidth }));
    expect(scroll.width).toBeGreaterThanOrEqual(Math.floor(actual.bitmap.width));
    expect(scroll.width).toBeGreaterThan(scroll.client);
    await toggle.click();
    expect(await toggle.getAttribute('aria-pressed')).toBe('false');
    expectFittedInFrame(await geometry(page));
    await page.context().close();
  });

  it('keeps fitting when the window is resized', async () => {
    const page = await openApp(app.browser, app.server.url, 'welcome', { width: 1900, height: 1000 });
    await page.setViewportSize({ width: 900, height: 700 });
    await page.waitForTimeout(100); // one layout and one resize observation
    expectFittedInFrame(await geometry(page));
    await page.context().close();
  });
});

describe('long lines', () => {
  it('a long message wraps inside the pane: the canvas stays centred and whole', async () => {
    const page = await openApp(app.browser, app.server.url, 'welcome', { width: 800, height: 700 });
    const before = await geometry(page);
    await page.evaluate(() => (location.hash = `url=/${'x'.repeat(300)}.rt`));
    await page.locator('#messages .message').first().waitFor();
    const after = await geometry(page);
    expect(after.paneOverflows).toBe(false);
    expect(after.pane.right).toBeLessThanOrEqual(after.window.width + 0.5);
    expect(after.pane.width).toBeCloseTo(before.pane.width, 0);
    expectFittedInFrame(after);
    // Centred across the frame, as before the message.
    const centre = (g: Geometry) => (g.canvas.left + g.canvas.right) / 2 - (g.frame.left + g.frame.right) / 2;
    expect(Math.abs(centre(after))).toBeLessThan(1);
    await page.context().close();
  });
});

describe('names', () => {
  it('the status names passes by their squares', async () => {
    const page = await openApp(app.browser, app.server.url, 'welcome', { width: 1400, height: 860 });
    // welcome.rt made slow enough to watch its passes: sixteen times the samples.
    await setEditorText(page, readFileSync(sceneFile('welcome'), 'utf8').replace(/width\s+480/, 'width 1920').replace(/height\s+360/, 'height 1440'));
    await page.getByRole('button', { name: 'Ray Trace', exact: true }).click();
    const headline = page.locator('#render-status .status-headline');
    await expect.poll(() => headline.textContent(), { timeout: 30_000 }).toMatch(/^(\d+×\d+ squares|single pixels) · \d/);
    await page.getByRole('button', { name: 'Stop', exact: true }).click();
    await page.waitForSelector('#render-status[data-state="stopped"]', { state: 'attached' });
    const stopped = (await page.locator('#render-status').textContent()) ?? '';
    expect(stopped).toMatch(/while tracing (\d+×\d+ squares|single pixels)/);
    expect(stopped).not.toMatch(/\bpass \d/i);
    await page.context().close();
  });

  it('the time left is shown only once the rate is measured, not from the first pass', async () => {
    const page = await openApp(app.browser, app.server.url, 'welcome', { width: 1400, height: 860 });
    // Sixteen times welcome's samples and 2×2 supersampling: a render of several seconds.
    const slow = readFileSync(sceneFile('welcome'), 'utf8').replace(/width\s+480/, 'width 1920').replace(/height\s+360/, 'height 1440').replace(/highdef\s+1/, 'highdef 2');
    await setEditorText(page, slow);
    // Every status line of the render, as it changes.
    await page.evaluate(() => {
      const lines: { pass: string; text: string }[] = [];
      (window as unknown as { statusLines: typeof lines }).statusLines = lines;
      const status = document.querySelector<HTMLElement>('#render-status')!;
      new MutationObserver(() => {
        const text = status.querySelector('.status-details')?.textContent ?? '';
        if (status.dataset.state === 'rendering' && lines.at(-1)?.text !== text) lines.push({ pass: status.dataset.pass ?? '', text });
      }).observe(status, { attributes: true, childList: true, subtree: true, characterData: true });
    });
    await page.getByRole('button', { name: 'Ray Trace', exact: true }).click();
    await expect.poll(() => page.locator('#render-status .status-details').textContent(), { timeout: 60_000 }).toMatch(/ left · /);
    await page.getByRole('button', { name: 'Stop', exact: true }).click();
    const lines = await page.evaluate(() => (window as unknown as { statusLines: { pass: string; text: string }[] }).statusLines);
    // The 32- and 16-passes trace a few hundred samples in milliseconds: no figure from them.
    expect(lines.filter((line) => line.pass === '32' || line.pass === '16').every((line) => !line.text.includes(' left'))).toBe(true);
    expect(lines.some((line) => line.text.includes(' left'))).toBe(true);
    await page.context().close();
  });

  it('names the adaptive refine pass "refining edges" while it runs, after the six passes', async () => {
    const page = await openApp(app.browser, app.server.url, 'sampling', { width: 1400, height: 860 });
    // sampling.rt at 25 times its pixels: the refine pass takes long enough to be seen.
    const slow = readFileSync(sceneFile('sampling'), 'utf8').replace(/width\s+160/, 'width 800').replace(/height\s+120/, 'height 600').replace(/distscreen\s+183/, 'distscreen 915');
    await setEditorText(page, slow);
    await page.evaluate(() => {
      const lines: { pass: string; headline: string }[] = [];
      (window as unknown as { statusLines: typeof lines }).statusLines = lines;
      const status = document.querySelector<HTMLElement>('#render-status')!;
      new MutationObserver(() => {
        const headline = status.querySelector('.status-headline')?.textContent ?? '';
        if (status.dataset.state === 'rendering' && lines.at(-1)?.headline !== headline) lines.push({ pass: status.dataset.pass ?? '', headline });
      }).observe(status, { attributes: true, childList: true, subtree: true, characterData: true });
    });
    await page.getByRole('button', { name: 'Ray Trace', exact: true }).click();
    await waitForState(page, 'done');
    const all = await page.evaluate(() => (window as unknown as { statusLines: { pass: string; headline: string }[] }).statusLines);
    // The lines of the last render (with Live on, the edit itself started one before the click).
    const lines = all.slice(all.map((line) => line.pass).lastIndexOf('32'));
    expect(lines.length).toBeGreaterThan(1);
    const refining = lines.filter((line) => line.pass === 'refine');
    expect(refining.length).toBeGreaterThan(0);
    expect(refining.every((line) => /^refining edges · \d/.test(line.headline))).toBe(true);
    // It comes last: no pass of squares is named after it.
    const first = lines.findIndex((line) => line.pass === 'refine');
    expect(lines.slice(first).every((line) => line.pass === 'refine')).toBe(true);
    await page.context().close();
  });

  it('the editor and the gallery thumbnails have accessible names', async () => {
    const page = await openApp(app.browser, app.server.url, 'welcome', { width: 1400, height: 860 });
    expect(await page.getByRole('textbox', { name: 'Scene text (.rt)' }).count()).toBe(1);
    const alts = await page.$$eval('#gallery img', (images) => images.map((image) => (image as HTMLImageElement).alt));
    expect(alts.length).toBeGreaterThan(5);
    for (const alt of alts) expect(alt).toMatch(/^Render of \S+/);
    await page.context().close();
  });

  it('the Reference button shows the scene-language reference, built into the page', async () => {
    const page = await openApp(app.browser, app.server.url, 'welcome', { width: 1400, height: 860 });
    const requests: string[] = [];
    page.on('request', (request) => requests.push(request.url()));
    await page.getByRole('button', { name: 'Reference', exact: true }).click();
    // A side panel beside the editor since issue 20 (reference-panel.test.ts drives the rest of it).
    const dialog = page.getByRole('complementary', { name: 'Scene language reference' });
    await dialog.waitFor();
    const text = (await dialog.textContent()) ?? '';
    // The generated reference: its headings and keys, with their defaults.
    for (const expected of ['Blocks and keys', 'max_reflect', 'pnoise_octave', 'portal_id']) expect(text).toContain(expected);
    expect(await dialog.locator('table').count()).toBeGreaterThan(4);
    expect(requests).toEqual([]); // nothing fetched: it was built into the page
    await page.keyboard.press('Escape');
    await expect.poll(() => dialog.isVisible()).toBe(false);
    await page.context().close();
  });
});
