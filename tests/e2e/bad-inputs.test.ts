/**
 * Every row of the bad-input catalogue (tests/catalogue/bad-inputs.ts) that can happen in a page,
 * typed into the editor of the built app: the diagnostic the page shows (its `#editor`
 * data-diagnostics hook, the same list it underlines), with its line and column; an error keeps
 * the last good image on the canvas and says so in the status; a warning still renders.
 */

import type { Browser, Page } from 'playwright';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { BAD_INPUTS, TEXTURE_FOLDER, type Expected } from '../catalogue/bad-inputs.ts';
import { launchChromium } from '../../scripts/support/chromium.ts';
import { button, canvasPixels, differingBytes, openApp, status, waitForState } from '../../scripts/support/app-page.ts';
import { startPreview, type PreviewServer } from '../../scripts/support/preview-server.ts';

let server: PreviewServer;
let browser: Browser;
let page: Page;

/** Every catalogue texture by file name, served where the scenes' paths point. */
const FILES = new Map(BAD_INPUTS.flatMap((row) => Object.entries(row.files ?? {})));

beforeAll(async () => {
  server = await startPreview();
  browser = await launchChromium();
  page = await openApp(browser, server.url, 'welcome');
  await page.route(`**/textures/${TEXTURE_FOLDER}/*`, (route) => {
    const name = new URL(route.request().url()).pathname.split('/').pop()!;
    const bytes = FILES.get(name);
    if (!bytes) return route.continue();
    return route.fulfill({ status: 200, body: Buffer.from(bytes()), contentType: 'application/octet-stream' });
  });
});

afterAll(async () => {
  await page?.context().close();
  await browser?.close();
  await server?.close();
});

interface Shown {
  readonly severity: string;
  readonly line: number;
  readonly column: number;
  readonly message: string;
}

/**
 * Replaces the editor's text (an empty text too) as a paste, the way a scene gets into the
 * editor: Playwright's typed insertText grows with the square of the text's lines.
 */
async function replaceText(text: string): Promise<void> {
  await page.locator('.cm-content').click();
  await page.keyboard.press('ControlOrMeta+a');
  if (text === '') {
    await page.keyboard.press('Delete');
    return;
  }
  await page.locator('.cm-content').evaluate((content, pasted) => {
    const data = new DataTransfer();
    data.setData('text/plain', pasted);
    content.dispatchEvent(new ClipboardEvent('paste', { clipboardData: data, bubbles: true, cancelable: true }));
  }, text);
}

const matches = (shown: Shown, expected: Expected) =>
  shown.severity === expected.severity &&
  shown.line === expected.line &&
  shown.column === expected.column &&
  (typeof expected.message === 'string' ? shown.message.startsWith(expected.message) : expected.message.test(shown.message));

describe('the bad-input catalogue in the page', () => {
  it.each(BAD_INPUTS.filter((row) => row.page).map((row) => [row.id, row] as const))('%s', async (_, row) => {
    const expected = row.page!;
    const before = await canvasPixels(page);
    await replaceText(row.scene);
    await page.$eval('#editor', (element) => delete (element as HTMLElement).dataset.diagnostics);
    await button(page, 'Ray Trace').click();
    const handle = await page.waitForSelector('#editor[data-diagnostics]', { state: 'attached' });
    const shown = JSON.parse((await handle.getAttribute('data-diagnostics'))!) as Shown[];
    expect(shown.some((d) => matches(d, expected)), `the page showed ${JSON.stringify(shown).slice(0, 1500)}`).toBe(true);
    if (expected.severity === 'error') {
      await waitForState(page, 'error');
      const first = shown.find((d) => d.severity === 'error')!;
      expect(await page.locator('#render-status').textContent()).toContain(`line ${first.line}: ${first.message}`);
      expect(differingBytes(await canvasPixels(page), before)).toBe(0);
    } else {
      await waitForState(page, 'done');
      expect(await status(page)).toMatchObject({ state: 'done' });
    }
  });
});
