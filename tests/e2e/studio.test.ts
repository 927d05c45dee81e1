/**
 * The studio's ways in and out and its account of problems: the problems panel lists every
 * diagnostic and moves the cursor; the status counts warnings and forgets stale errors; a long
 * render is announced with its estimate; a scene travels as a link (Share) or a file (Open, drop,
 * Download) without writing over the gallery's saved edits.
 */

import { readFileSync } from 'node:fs';
import type { Page } from 'playwright';
import { describe, expect, it } from 'vitest';
import { sceneFile } from './support/cli-reference.ts';
import { button, canvasPixels, differingBytes, openApp, setEditorText, waitForState } from '../../scripts/support/app-page.ts';
import { servedApp } from './support/served-app.ts';

const app = servedApp();

const welcome = readFileSync(sceneFile('welcome'), 'utf8');
/** welcome.rt with two warnings: a key given twice, and a texture that is not there. */
const WARNED = welcome.replace('  radius  40\n', '  radius  40\n  radius  41\n').replace('  color   E0322C\n', '  color   E0322C\n  tex     nothere.png\n');

const dataset = (page: Page, selector: string) => page.$eval(selector, (element) => ({ ...(element as HTMLElement).dataset }));

describe('problems', () => {
  it('are all listed with their lines; a click puts the cursor there; the status counts warnings', async () => {
    const page = await openApp(app.browser, app.server.url, 'welcome');
    await setEditorText(page, WARNED);
    await page.waitForFunction(() => document.querySelectorAll('#problems .problem').length === 2);
    const lines = await page.$$eval('#problems .problem', (items) => items.map((item) => Number((item as HTMLElement).dataset.line)));
    const diagnostics = JSON.parse((await dataset(page, '#editor')).diagnostics!) as { line: number }[];
    expect(lines.sort()).toEqual(diagnostics.map((d) => d.line).sort());
    await waitForState(page, 'done');
    expect(await page.locator('#render-status .status-headline').textContent()).toMatch(/^Done in [\d.]+ s · 2 warnings$/);
    // Clicking the texture warning selects its range in the editor.
    const texLine = WARNED.split('\n').findIndex((line) => line.includes('nothere.png')) + 1;
    await page.locator(`#problems .problem[data-line="${texLine}"] button`).click();
    const selected = await page.evaluate(() => getSelection()?.toString() ?? '');
    expect(selected).toBe('nothere.png');
    await page.context().close();
  });

  it('stop saying "not rendered" as soon as the text compiles again', async () => {
    const page = await openApp(app.browser, app.server.url, 'welcome');
    await page.locator('#live').uncheck();
    await setEditorText(page, welcome.replace('  radius  40\n', '  radius  -4\n'));
    await button(page, 'Ray Trace').click();
    await waitForState(page, 'error');
    expect(await page.locator('#render-status').textContent()).toContain('not rendered');
    expect(await page.locator('#problems .problem.error').count()).toBe(1);
    await setEditorText(page, welcome);
    await waitForState(page, 'idle');
    expect(await page.locator('#render-status').textContent()).not.toContain('not rendered');
    expect(await page.locator('#problems').isHidden()).toBe(true);
    await page.context().close();
  });
});

describe('the estimate', () => {
  it('is on every render, and a render estimated past 10 s is announced as it starts', async () => {
    const page = await openApp(app.browser, app.server.url, 'welcome');
    const estimate = Number((await dataset(page, '#render-status')).msEstimate);
    expect(estimate).toBeGreaterThan(0);
    // Four thousand times the samples of welcome: far past 10 s on any machine.
    await setEditorText(page, welcome.replace(/width\s+480/, 'width 7680').replace(/height\s+360/, 'height 5760').replace(/highdef\s+1/, 'highdef 1 3'));
    await page.locator('#messages .message', { hasText: 'This render will take about' }).waitFor();
    expect(Number((await dataset(page, '#render-status')).msEstimate)).toBeGreaterThan(10_000);
    expect(await button(page, 'Stop').isEnabled()).toBe(true);
    await button(page, 'Stop').click();
    await waitForState(page, 'stopped');
    await page.context().close();
  });
});

describe('a scene travels', () => {
  it('as a link: Share puts it in the address bar, and the link opens it elsewhere without touching saved edits', async () => {
    const context = await app.browser.newContext({ viewport: { width: 1400, height: 860 }, permissions: ['clipboard-read', 'clipboard-write'] });
    const page = await context.newPage();
    await page.goto(`${app.server.url}#welcome`);
    await waitForState(page, 'done');
    const shared = welcome.replace('E0322C', '2050E0');
    await setEditorText(page, shared);
    await page.getByRole('button', { name: 'Share', exact: true }).click();
    await page.locator('#messages .message', { hasText: 'A link holding this scene' }).waitFor();
    const link = page.url();
    expect(link).toMatch(/#scene=[A-Za-z0-9_-]+$/);
    expect(await page.evaluate(() => navigator.clipboard.readText())).toBe(link);
    // Another tab of the same site, with its own edit of welcome saved.
    const other = await context.newPage();
    await other.goto(`${app.server.url}#welcome`);
    await waitForState(other, 'done');
    await setEditorText(other, `${welcome}\n# mine\n`);
    await other.waitForTimeout(1500); // the draft is written in idle time
    await other.goto(link);
    await other.reload();
    await waitForState(other, 'done');
    expect(await other.locator('#scene-name').textContent()).toBe('shared.rt');
    expect(await other.evaluate(() => document.querySelector('.cm-content')!.textContent)).toContain('2050E0');
    expect(await other.evaluate(() => localStorage.getItem('rt-studio.draft.welcome'))).toBe(`${welcome}\n# mine\n`);
    await context.close();
  });

  it('a damaged link is a message, and nothing is loaded', async () => {
    const page = await openApp(app.browser, app.server.url, 'welcome');
    await page.evaluate(() => (location.hash = '#scene=AAAA$$$'));
    await page.locator('#messages .message.error', { hasText: 'The shared link is damaged' }).waitFor();
    expect(await page.locator('#scene-name').textContent()).toBe('welcome.rt');
    await page.context().close();
  });

  it('as a file: Open reads a .rt, a dropped file opens too, Download saves the text', async () => {
    const page = await openApp(app.browser, app.server.url, 'welcome');
    const text = welcome.replace('E0322C', '30C030');
    const chooser = page.waitForEvent('filechooser');
    await page.getByRole('button', { name: 'Open', exact: true }).click();
    await (await chooser).setFiles({ name: 'green.rt', mimeType: 'text/plain', buffer: Buffer.from(text) });
    await page.waitForFunction(() => document.querySelector('#scene-name')?.textContent === 'green.rt');
    await waitForState(page, 'done');
    const download = page.waitForEvent('download');
    await page.getByRole('button', { name: 'Download', exact: true }).click();
    const saved = await download;
    expect(saved.suggestedFilename()).toBe('green.rt');
    expect(readFileSync((await saved.path())!, 'utf8')).toBe(text);
    // A file dropped on the editor.
    const dropped = welcome.replace('E0322C', 'C0C030');
    const transfer = await page.evaluateHandle((content) => {
      const data = new DataTransfer();
      data.items.add(new File([content], 'yellow.rt', { type: 'text/plain' }));
      return data;
    }, dropped);
    await page.dispatchEvent('#editor', 'dragover', { dataTransfer: transfer });
    await page.dispatchEvent('#editor', 'drop', { dataTransfer: transfer });
    await page.waitForFunction(() => document.querySelector('#scene-name')?.textContent === 'yellow.rt');
    expect(await page.evaluate(() => document.querySelector('.cm-content')!.textContent)).toContain('C0C030');
    // Not a scene: refused, and the scene stays.
    const refused = page.waitForEvent('filechooser');
    await page.getByRole('button', { name: 'Open', exact: true }).click();
    await (await refused).setFiles({ name: 'photo.rt', mimeType: 'image/png', buffer: Buffer.from([0x89, 0x50, 0x4e, 0x47, 0, 0, 0]) });
    await page.locator('#messages .message.error', { hasText: 'is not UTF-8 text' }).waitFor();
    expect(await page.locator('#scene-name').textContent()).toBe('yellow.rt');
    await page.context().close();
  });
});


describe('live typing', () => {
  it('at 20 characters a second into a heavy scene paints only the newest text, and ends on a clean render of it', async () => {
    const page = await openApp(app.browser, app.server.url, 'welcome');
    const errors: string[] = [];
    page.on('console', (message) => message.type() === 'error' && errors.push(message.text()));
    page.on('pageerror', (error) => errors.push(error.message));
    // welcome at four times the pixels and 2×2 supersampling: each render outlasts a keystroke.
    const heavy = welcome.replace(/width\s+480/, 'width 960').replace(/height\s+360/, 'height 720').replace(/highdef\s+1/, 'highdef 2');
    await setEditorText(page, heavy);
    await waitForState(page, 'done');
    // Every time the status reports a pass painted, the render's revision must be the editor's.
    await page.evaluate(() => {
      const editor = document.querySelector<HTMLElement>('#editor')!;
      const status = document.querySelector<HTMLElement>('#render-status')!;
      const stale: string[] = [];
      (window as unknown as { stalePasses: string[] }).stalePasses = stale;
      new MutationObserver(() => {
        if (status.dataset.state === 'rendering' && status.dataset.revision !== undefined && status.dataset.revision !== editor.dataset.revision) {
          stale.push(`pass ${status.dataset.pass} of revision ${status.dataset.revision} with the editor at ${editor.dataset.revision}`);
        }
      }).observe(status, { attributes: true, attributeFilter: ['data-pass', 'data-ms-first-pass'] });
    });
    // Digits typed into the red ball's radius, 50 ms apart.
    await page.locator('.cm-line', { hasText: /^\s*radius\s+40$/ }).first().click();
    await page.keyboard.press('End');
    for (const key of '.0123456789012345678') {
      await page.keyboard.type(key);
      await page.waitForTimeout(50);
    }
    await page.waitForFunction(() => {
      const editor = document.querySelector<HTMLElement>('#editor')!.dataset;
      const status = document.querySelector<HTMLElement>('#render-status')!.dataset;
      return status.revision === editor.revision && status.state === 'done';
    }, undefined, { timeout: 120_000 });
    expect(await page.evaluate(() => (window as unknown as { stalePasses: string[] }).stalePasses)).toEqual([]);
    const typed = await canvasPixels(page);
    // The text typed, as the page holds it (through Download).
    const download = page.waitForEvent('download');
    await page.getByRole('button', { name: 'Download', exact: true }).click();
    const finalText = readFileSync((await (await download).path())!, 'utf8');
    expect(finalText).toMatch(/^\s*radius\s+40\.0123456789012345678$/m);
    // A clean render of the same text in a fresh page.
    const fresh = await openApp(app.browser, app.server.url, 'welcome');
    await setEditorText(fresh, finalText);
    await waitForState(fresh, 'done');
    await fresh.waitForFunction(() => {
      const editor = document.querySelector<HTMLElement>('#editor')!.dataset;
      const status = document.querySelector<HTMLElement>('#render-status')!.dataset;
      return status.revision === editor.revision && status.state === 'done';
    });
    expect(differingBytes(typed, await canvasPixels(fresh))).toBe(0);
    expect(errors).toEqual([]);
    await page.context().close();
    await fresh.context().close();
  });
});

describe('a scene with CRLF line breaks', () => {
  it('is edited at the offsets the editor shows: an edit at its end lints and renders as in an LF scene', async () => {
    const context = await app.browser.newContext({ viewport: { width: 1400, height: 860 } });
    const crlf = welcome.replace(/\n/g, '\r\n');
    await context.route('**/crlf/*.rt', (route) =>
      route.fulfill({ status: 200, body: crlf, contentType: 'text/plain', headers: { 'Cross-Origin-Resource-Policy': 'same-origin' } }),
    );
    const page = await context.newPage();
    await page.goto(`${app.server.url}#url=/crlf/welcome.rt`);
    await waitForState(page, 'done');
    // Opened, not edited: the editor's text is the original.
    expect(await button(page, 'Revert').isDisabled()).toBe(true);
    await page.locator('.cm-content').click();
    await page.keyboard.press('ControlOrMeta+End');
    await page.keyboard.type('\nitem {\ntype sphere\nradius 5\ncoords 0 0 300');
    await page.waitForFunction(() => {
      const editor = document.querySelector<HTMLElement>('#editor')!.dataset;
      const status = document.querySelector<HTMLElement>('#render-status')!.dataset;
      return editor.revision === editor.lintRevision && status.revision === editor.revision && status.state === 'done';
    });
    // The editor closed the brace it opened; the scene has one more item and no problem at all.
    expect(JSON.parse((await dataset(page, '#editor')).diagnostics!)).toEqual([]);
    const download = page.waitForEvent('download');
    await page.getByRole('button', { name: 'Download', exact: true }).click();
    const saved = readFileSync((await (await download).path())!, 'utf8');
    // The editor holds LF breaks, and the typed block is where it was typed: at the end.
    expect(saved.startsWith(welcome)).toBe(true);
    expect(saved).not.toContain('\r');
    expect(saved.slice(welcome.length).replace(/\s+/g, ' ').trim()).toBe('item { type sphere radius 5 coords 0 0 300 }');
    await context.close();
  });
});
