/**
 * Numbers and colours by hand, and zoom: a colour swatch opens a colour input whose value renders
 * live and lands as one undoable edit; Alt-drag on a number scrubs it; 2× and 4× zoom the image
 * (with panning by a right-button drag) and toggle back to fit.
 */

import { readFileSync } from 'node:fs';
import type { Page } from 'playwright';
import { describe, expect, it } from 'vitest';
import { loadSceneText } from '../../src/node/load-scene.ts';
import { renderWithWorkers } from '../../src/node/render-file.ts';
import { canvasPixels, differingBytes, openApp } from '../../scripts/support/app-page.ts';
import { sceneFile } from './support/cli-reference.ts';
import { servedApp } from './support/served-app.ts';

const app = servedApp();
const welcomeText = readFileSync(sceneFile('welcome'), 'utf8');

function editorText(page: Page): Promise<string> {
  return page.evaluate(() => {
    // CodeMirror's EditorView.findFromDOM: the content element's tile knows its root view.
    const content = document.querySelector('.cm-content') as unknown as { cmTile?: { root?: { view: { state: { doc: { toString(): string } } } } } };
    return content.cmTile!.root!.view.state.doc.toString();
  });
}

async function settled(page: Page): Promise<void> {
  await page.waitForFunction(() => {
    const status = document.querySelector('#render-status') as HTMLElement;
    const editor = document.querySelector('#editor') as HTMLElement;
    return status.dataset.state === 'done' && status.dataset.revision === editor.dataset.revision;
  }, undefined, { timeout: 60_000 });
}

async function expectCanvasIsRenderOf(page: Page, text: string): Promise<void> {
  const loaded = await loadSceneText(text, sceneFile('welcome'));
  const reference = (await renderWithWorkers(loaded.packed!, 2)).image;
  expect(differingBytes(await canvasPixels(page), reference)).toBe(0);
}

async function undo(page: Page): Promise<void> {
  await page.locator('.cm-content').focus();
  await page.keyboard.press('ControlOrMeta+z');
}

describe('colour swatches', () => {
  it('a swatch beside each colour; picking renders live and writes one undoable edit', async () => {
    const page = await openApp(app.browser, app.server.url, 'welcome');
    try {
      await page.locator('.cm-content').click();
      await page.keyboard.press('ControlOrMeta+End');
      const swatch = page.locator('.cm-colour-swatch[aria-label="Pick a colour for E0322C"]');
      await swatch.waitFor();
      expect(await swatch.evaluate((e) => getComputedStyle(e).backgroundColor)).toBe('rgb(224, 50, 44)');
      await swatch.click();
      const input = page.locator('input.colour-picker-input');
      await input.waitFor({ state: 'attached' });
      // The browser's picker is not scriptable; its input events are what it sends.
      await input.evaluate((element) => {
        const colour = element as HTMLInputElement;
        colour.value = '#00ff80';
        colour.dispatchEvent(new Event('input', { bubbles: true }));
      });
      // Live: the new colour renders before the picker closes, the editor's text still the old one.
      await page.waitForFunction(() => (document.querySelector('#render-status') as HTMLElement).dataset.state === 'done' && Number((document.querySelector('#render-status') as HTMLElement).dataset.revision) > Number((document.querySelector('#editor') as HTMLElement).dataset.revision));
      const edited = welcomeText.replace('color   E0322C', 'color   00FF80');
      await expectCanvasIsRenderOf(page, edited);
      expect(await editorText(page)).toBe(welcomeText);
      await input.evaluate((element) => element.dispatchEvent(new Event('change', { bubbles: true })));
      await settled(page);
      expect(await editorText(page)).toBe(edited);
      await expectCanvasIsRenderOf(page, edited);
      await undo(page);
      expect(await editorText(page)).toBe(welcomeText);
    } finally {
      await page.context().close();
    }
  });
});

describe('number scrubbing', () => {
  it('Alt-drag on the red ball’s radius scrubs it: one step per 4 px, one undoable edit', async () => {
    const page = await openApp(app.browser, app.server.url, 'welcome');
    try {
      await page.locator('.cm-content').click();
      await page.keyboard.press('ControlOrMeta+End');
      // The "40" of `radius  40` (line 46): the middle of its text on screen.
      const at = await page.evaluate(() => {
        const line = [...document.querySelectorAll('.cm-line')].find((l) => l.textContent === '  radius  40')!;
        const text = line.firstChild!;
        const range = document.createRange();
        const node = [...line.childNodes].map((n) => (n.nodeType === 3 ? n : n.firstChild!)).find((n) => n.textContent!.includes('40')) ?? text;
        const offset = node.textContent!.indexOf('40');
        range.setStart(node, offset);
        range.setEnd(node, offset + 2);
        const box = range.getBoundingClientRect();
        return { x: box.left + box.width / 2, y: box.top + box.height / 2 };
      });
      await page.keyboard.down('Alt');
      await page.mouse.move(at.x, at.y);
      await page.mouse.down();
      for (let i = 1; i <= 5; i++) await page.mouse.move(at.x + i * 4 + 1, at.y);
      await page.mouse.up();
      await page.keyboard.up('Alt');
      await settled(page);
      const edited = welcomeText.replace('radius  40', 'radius  45');
      expect(await editorText(page)).toBe(edited);
      await expectCanvasIsRenderOf(page, edited);
      await undo(page);
      expect(await editorText(page)).toBe(welcomeText);
    } finally {
      await page.context().close();
    }
  });
});

describe('zoom', () => {
  it('2× and 4× show 2 and 4 device pixels per image pixel; pressed again, fit; the pane pans', async () => {
    const page = await openApp(app.browser, app.server.url, 'welcome', { width: 800, height: 800 });
    try {
      const shownWidth = () => page.$eval('canvas#render', (e) => e.getBoundingClientRect().width);
      const fitted = await shownWidth();
      await page.getByRole('button', { name: '2×', exact: true }).click();
      expect(await shownWidth()).toBe(960);
      expect(await page.getAttribute('#zoom-2', 'aria-pressed')).toBe('true');
      await page.getByRole('button', { name: '4×', exact: true }).click();
      expect(await shownWidth()).toBe(1920);
      expect(await page.getAttribute('#zoom-2', 'aria-pressed')).toBe('false');
      expect(await page.getAttribute('#zoom-4', 'aria-pressed')).toBe('true');
      // A right-button drag pans the zoomed image.
      const frame = page.locator('.canvas-frame');
      const before = await frame.evaluate((e) => e.scrollLeft);
      const box = (await frame.boundingBox())!;
      await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
      await page.mouse.down({ button: 'right' });
      await page.mouse.move(box.x + box.width / 2 - 100, box.y + box.height / 2, { steps: 4 });
      await page.mouse.up({ button: 'right' });
      expect(await frame.evaluate((e) => e.scrollLeft)).toBe(before + 100);
      // The pointer says the image can be dragged.
      expect(await page.$eval('canvas#render', (e) => getComputedStyle(e).cursor)).toBe('grab');
      await page.getByRole('button', { name: '4×', exact: true }).click();
      expect(await shownWidth()).toBe(fitted);
      // 1:1 from a zoom shows pixel for pixel, and the zoom buttons are unpressed.
      await page.getByRole('button', { name: '2×', exact: true }).click();
      await page.getByRole('button', { name: '1:1', exact: true }).click();
      expect(await shownWidth()).toBe(480);
      expect(await page.getAttribute('#zoom-2', 'aria-pressed')).toBe('false');
    } finally {
      await page.context().close();
    }
  });
});
