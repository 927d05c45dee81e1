/**
 * The language worker in the built app: typing into a large scene ends on the diagnostics and
 * the image of a fresh load of the same text; a language worker that fails leaves a message and a
 * page that still lints and renders; the Live checkbox re-renders on edits, and is remembered.
 */

import type { Browser, Page } from 'playwright';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { sphereSeriesScene } from '../../bench/sphere-series.ts';
import { launchChromium } from '../../scripts/support/chromium.ts';
import { cliImage } from './support/cli-reference.ts';
import { button, canvasPixels, differingBytes, openApp, status, waitForState } from '../../scripts/support/app-page.ts';
import { startPreview, type PreviewServer } from '../../scripts/support/preview-server.ts';

let server: PreviewServer;
let browser: Browser;

beforeAll(async () => {
  server = await startPreview();
  browser = await launchChromium();
  await cliImage('welcome');
});

afterAll(async () => {
  await browser?.close();
  await server?.close();
});

const SPHERES = 20_000;
const LARGE = sphereSeriesScene(SPHERES);
/** The first sphere's colour line (the plane is the item before it). */
const colourLine = LARGE.split('\n').find((line, index, lines) => line.startsWith('  color') && lines[index - 3] === '  type sphere')!;
/** What the typing below makes of it: a new colour, then a key that warns. */
const FINAL = LARGE.replace(colourLine, '  color 00ff00\n group_id 0');

/** A page whose requests for /generated/NAME.rt are answered with `texts[NAME]`. */
async function servingGenerated(texts: Record<string, string>): Promise<Page> {
  const context = await browser.newContext({ viewport: { width: 1400, height: 860 } });
  const page = await context.newPage();
  page.on('pageerror', (error) => console.error(`page error: ${error.message}`));
  await page.route('**/generated/*.rt', (route) => {
    const name = new URL(route.request().url()).pathname.split('/').pop()!.slice(0, -'.rt'.length);
    const body = texts[name];
    if (body === undefined) return route.fulfill({ status: 404, body: 'not found' });
    return route.fulfill({ status: 200, body, contentType: 'text/plain', headers: { 'Cross-Origin-Resource-Policy': 'same-origin' } });
  });
  return page;
}

const dataset = (page: Page, selector: string) => page.$eval(selector, (element) => ({ ...(element as HTMLElement).dataset }));

/** Waits until the editor shows the diagnostics of its current revision and the render of it is done. */
async function settled(page: Page): Promise<void> {
  await page.waitForFunction(
    () => {
      const editor = (document.querySelector('#editor') as HTMLElement).dataset;
      const render = (document.querySelector('#render-status') as HTMLElement).dataset;
      return editor.revision === editor.lintRevision && render.revision === editor.revision && render.state === 'done';
    },
    undefined,
    { timeout: 170_000, polling: 100 },
  );
}

describe('typing into a large scene', () => {
  it(`(${SPHERES} spheres) ends on the diagnostics and the image of a fresh load of the final text`, async () => {
    const typed = await servingGenerated({ large: LARGE });
    const fresh = await servingGenerated({ final: FINAL });
    try {
      await typed.goto(`${server.url}#url=/generated/large.rt`);
      await waitForState(typed, 'done', 170_000);
      await typed.locator('.cm-line', { hasText: colourLine.trim() }).first().click();
      await typed.keyboard.press('End');
      // Each keystroke is a revision; the ones in between have errors (a five-digit colour).
      for (let i = 0; i < 6; i++) await typed.keyboard.press('Backspace');
      await typed.keyboard.type('00ff00');
      await typed.keyboard.insertText('\n group_id 0');
      // The draft kept in idle time is the text typed.
      await typed.waitForFunction((final) => Object.keys(localStorage).some((key) => localStorage.getItem(key) === final), FINAL, { timeout: 30_000, polling: 250 });
      await settled(typed);

      await fresh.goto(`${server.url}#url=/generated/final.rt`);
      await settled(fresh);
      const [typedEditor, freshEditor] = await Promise.all([dataset(typed, '#editor'), dataset(fresh, '#editor')]);
      expect(JSON.parse(typedEditor.diagnostics!)).toEqual(JSON.parse(freshEditor.diagnostics!));
      expect(JSON.parse(typedEditor.diagnostics!)).toEqual([expect.objectContaining({ severity: 'warning', message: expect.stringMatching(/group_id 0/) })]);
      expect(Number(typedEditor.revision)).toBeGreaterThan(10);
      expect((await status(typed)).state).toBe('done');
      expect(differingBytes(await canvasPixels(typed), await canvasPixels(fresh)), 'bytes that differ from a fresh load').toBe(0);
    } finally {
      await typed.context().close();
      await fresh.context().close();
    }
  });
});

describe('a large scene opened a slice of its lines per task', () => {
  it('shows the diagnostics of its last line once its document is built, and draws nothing of it', async () => {
    const broken = `${LARGE}item {\n type sphere\n radius 2o\n}\n`;
    const lastLines = broken.split('\n').length - 1;
    const page = await servingGenerated({ broken });
    const pageErrors: string[] = [];
    page.on('pageerror', (error) => pageErrors.push(error.message));
    try {
      await page.goto(`${server.url}#url=/generated/broken.rt`);
      await waitForState(page, 'error', 170_000);
      await page.waitForFunction(() => /radius expects/.test((document.querySelector('#editor') as HTMLElement).dataset.diagnostics ?? ''), undefined, { timeout: 60_000 });
      const diagnostics = JSON.parse((await dataset(page, '#editor')).diagnostics!) as { line: number }[];
      expect(diagnostics.map((d) => d.line)).toEqual([lastLines - 1]);
      // The error's line is in the editor: its document has every line.
      await page.locator('#problems').getByText(/radius expects/).first().click();
      await page.locator('.cm-activeLine', { hasText: 'radius 2o' }).waitFor();
      expect(pageErrors).toEqual([]);
    } finally {
      await page.context().close();
    }
  });

  it('gives way to a scene opened while it is built, and opens whole when shown again', async () => {
    const page = await servingGenerated({ large: LARGE });
    const pageErrors: string[] = [];
    page.on('pageerror', (error) => pageErrors.push(error.message));
    try {
      await page.goto(`${server.url}#welcome`);
      await waitForState(page, 'done');
      // The moment the editor waits for the large document, the welcome scene is asked for again.
      await page.evaluate(() => {
        const content = document.querySelector('.cm-editor')!;
        const observer = new MutationObserver(() => {
          if (document.querySelector('.cm-content[contenteditable="false"]')) {
            observer.disconnect();
            location.hash = '#ambient';
          }
        });
        observer.observe(content, { attributes: true, subtree: true, childList: true });
        location.hash = '#url=/generated/large.rt';
      });
      await page.waitForFunction(() => document.querySelector('#scene-name')?.textContent === 'ambient.rt' && (document.querySelector('#render-status') as HTMLElement).dataset.state === 'done', undefined, { timeout: 170_000 });
      // Slices still to come must not replace it.
      await page.waitForTimeout(3000);
      expect(await page.locator('.cm-content').getAttribute('contenteditable')).toBe('true');
      expect(await page.locator('.cm-line', { hasText: 'type sphere' }).count()).toBeLessThan(50);
      expect(differingBytes(await canvasPixels(page), await cliImage('ambient'))).toBe(0);

      const left = Number((await dataset(page, '#editor')).revision);
      await page.evaluate(() => (location.hash = '#url=/generated/large.rt'));
      await page.waitForFunction((revision) => Number((document.querySelector('#editor') as HTMLElement).dataset.revision) > revision, left, { timeout: 60_000 });
      await settled(page);
      expect(await page.locator('#scene-name').textContent()).toBe('large.rt');
      expect(await page.locator('.cm-content').getAttribute('contenteditable')).toBe('true');
      await page.keyboard.press('ControlOrMeta+End');
      const lastLine = LARGE.trimEnd().split('\n').pop()!;
      await page.locator('.cm-line', { hasText: lastLine.trim() }).last().waitFor();
      expect(pageErrors).toEqual([]);
    } finally {
      await page.context().close();
    }
  });
});

describe('a language worker that fails', () => {
  it('is said in a message, and a small scene still lints and renders on the page itself', async () => {
    const context = await browser.newContext({ viewport: { width: 1400, height: 860 } });
    try {
      await context.route('**/language-worker-*.js', (route) =>
        route.fulfill({
          status: 200,
          contentType: 'text/javascript',
          headers: { 'Cross-Origin-Embedder-Policy': 'require-corp', 'Cross-Origin-Opener-Policy': 'same-origin' },
          body: 'throw new Error("injected language worker failure");',
        }),
      );
      const page = await context.newPage();
      const pageErrors: string[] = [];
      page.on('pageerror', (error) => pageErrors.push(error.message));
      await page.goto(`${server.url}#welcome`);
      await waitForState(page, 'done');
      await page.locator('#messages .message.error', { hasText: 'The language worker failed' }).waitFor();
      expect(differingBytes(await canvasPixels(page), await cliImage('welcome'))).toBe(0);
      await page.locator('.cm-content').click();
      await page.keyboard.press('ControlOrMeta+End');
      await page.keyboard.insertText('\nitem {\n type sphere\n radius 2o\n}\n');
      await page.waitForFunction(() => /radius expects/.test((document.querySelector('#editor') as HTMLElement).dataset.diagnostics ?? ''));
      await waitForState(page, 'error');
      expect(pageErrors).toEqual([]);
    } finally {
      await context.close();
    }
  });
});

describe('the Live checkbox', () => {
  it('re-renders on each edit when on, only on request when off, and is remembered', async () => {
    const page = await openApp(browser, server.url, 'welcome');
    try {
      const live = page.getByRole('checkbox', { name: 'Live' });
      expect(await live.isChecked()).toBe(true);
      await page.locator('.cm-content').click();
      await page.keyboard.press('ControlOrMeta+End');
      await page.keyboard.type('\n# live');
      await page.waitForFunction(() => {
        const render = (document.querySelector('#render-status') as HTMLElement).dataset;
        return render.trigger === 'edit' && render.state === 'done' && render.revision === (document.querySelector('#editor') as HTMLElement).dataset.revision;
      });

      await live.uncheck();
      await page.reload();
      await waitForState(page, 'done');
      expect(await page.getByRole('checkbox', { name: 'Live' }).isChecked()).toBe(false);
      const opened = await status(page);
      expect(opened.trigger).toBe('open');
      await page.locator('.cm-content').click();
      await page.keyboard.press('ControlOrMeta+End');
      await page.keyboard.type(' off');
      // The edit is linted, but not rendered.
      await page.waitForFunction(() => {
        const editor = (document.querySelector('#editor') as HTMLElement).dataset;
        return editor.lintRevision === editor.revision;
      });
      expect(await status(page)).toMatchObject({ trigger: 'open', revision: opened.revision, state: 'done' });
      const revision = (await dataset(page, '#editor')).revision;
      await button(page, 'Ray Trace').click();
      await waitForState(page, 'done');
      expect(await status(page)).toMatchObject({ trigger: 'button', revision });
      await page.keyboard.press('ControlOrMeta+Enter');
      await page.waitForFunction(() => (document.querySelector('#render-status') as HTMLElement).dataset.trigger === 'key');
      await waitForState(page, 'done');
    } finally {
      await page.context().close();
    }
  });
});
