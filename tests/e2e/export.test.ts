/**
 * Export…: the dialog's sizes, quality and limits; a 2× export is the CLI's `--scale 2` render
 * byte for byte (the page and the CLI trace the same bytes); the progress bar moves and Stop ends
 * an export without a download; the on-screen image and editor are left as they were.
 */

import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import type { Page } from 'playwright';
import { beforeAll, describe, expect, it } from 'vitest';
import { decodePng } from '../../src/node/png.ts';
import { canvasPixels, differingBytes, openApp, setEditorText, visibleEditorText, waitForState } from '../../scripts/support/app-page.ts';
import { REPO_ROOT } from '../support/shared.ts';
import { sceneFile } from './support/cli-reference.ts';
import { servedApp } from './support/served-app.ts';

const app = servedApp();
const work = mkdtempSync(join(tmpdir(), 'rt-export-'));
const welcome = readFileSync(sceneFile('welcome'), 'utf8');

beforeAll(() => {
  execFileSync(process.execPath, [join(REPO_ROOT, 'scripts/node-build.js'), '--if-stale'], { cwd: REPO_ROOT, stdio: 'inherit' });
});

/** The built CLI's render of a gallery scene with `args` (e.g. --scale 2), decoded. */
function cliRender(scene: string, args: string[]) {
  const out = join(work, `${scene}-${args.join('')}.png`);
  execFileSync(process.execPath, [join(REPO_ROOT, 'dist-node/rt-render.js'), sceneFile(scene), '-o', out, '--textures', join(REPO_ROOT, 'public/textures'), '--workers', '2', '-q', ...args], { cwd: REPO_ROOT });
  return decodePng(readFileSync(out));
}

const dialog = (page: Page) => page.getByRole('dialog', { name: 'Export PNG' });
const exportState = (page: Page) => page.$eval('dialog#export', (element) => (element as HTMLElement).dataset.state);

async function openExport(page: Page) {
  await page.getByRole('button', { name: 'Export…', exact: true }).click();
  await dialog(page).waitFor();
  return dialog(page);
}

describe('Export…', () => {
  it('at 2× downloads a PNG twice the size: the CLI\'s --scale 2 render byte for byte, the page left as it was', async () => {
    const page = await openApp(app.browser, app.server.url, 'welcome');
    const before = await canvasPixels(page);
    const text = await visibleEditorText(page);
    const exporter = await openExport(page);
    await exporter.getByRole('radio', { name: '2×' }).check();
    expect(await exporter.locator('#export-summary').textContent()).toMatch(/^960 × 720 px, highdef 1, from 480 × 360; at most 8192 px wide at this quality/);
    const [download] = await Promise.all([page.waitForEvent('download'), exporter.getByRole('button', { name: 'Export PNG' }).click()]);
    expect(download.suggestedFilename()).toBe('welcome-960x720.png');
    const exported = decodePng(readFileSync((await download.path())!));
    expect([exported.width, exported.height]).toEqual([960, 720]);
    const cli = cliRender('welcome', ['--scale', '2']);
    expect([cli.width, cli.height]).toEqual([960, 720]);
    expect(differingBytes(exported, cli)).toBe(0);
    await page.waitForFunction(() => (document.querySelector('dialog#export') as HTMLElement).dataset.state === 'done');
    expect(await exporter.locator('#export-progress').evaluate((bar) => (bar as HTMLProgressElement).value)).toBe(1);
    // The page's image and text are untouched: the canvas still shows the 1× render.
    await exporter.getByRole('button', { name: 'Close the export' }).click();
    expect(await page.$eval('canvas#render', (canvas) => [(canvas as HTMLCanvasElement).width, (canvas as HTMLCanvasElement).height])).toEqual([480, 360]);
    expect(differingBytes(await canvasPixels(page), before)).toBe(0);
    expect(await visibleEditorText(page)).toBe(text);
    await page.context().close();
  });

  it('takes a width (the height follows), a quality, and refuses sizes past the limits with a clear message', async () => {
    const page = await openApp(app.browser, app.server.url, 'welcome');
    const exporter = await openExport(page);
    const width = exporter.getByRole('spinbutton', { name: 'Export width in pixels' });
    const quality = exporter.getByRole('combobox', { name: 'Quality' });
    const summary = exporter.locator('#export-summary');
    const problem = exporter.getByRole('alert');
    const start = exporter.getByRole('button', { name: 'Export PNG' });
    expect(await width.inputValue()).toBe('480');
    await width.fill('200');
    expect(await exporter.getByRole('radio', { name: 'Width' }).isChecked()).toBe(true);
    expect(await summary.textContent()).toMatch(/^200 × 150 px, highdef 1/);
    await width.fill('9000');
    expect(await problem.textContent()).toBe('width 9000 of the 480×360 image is 9000×6750 pixels; width and height must be from 1 to 8192 (here: a width of at most 8192)');
    expect(await start.isDisabled()).toBe(true);
    await width.fill('8192');
    await quality.selectOption({ label: '2×2 rays per pixel (highdef 2)' });
    expect(await problem.textContent()).toMatch(/^width 8192 of the 480×360 image with highdef 2 traces 16384×12288 samples, more than the limit of 67108864 \(8192×8192\) \(here: a width of at most \d+, or a lower highdef\)$/);
    expect(await start.isDisabled()).toBe(true);
    await exporter.getByRole('radio', { name: '4×' }).check();
    expect(await problem.isHidden()).toBe(true);
    expect(await summary.textContent()).toMatch(/^1920 × 1440 px, highdef 2, from 480 × 360; at most 4729 px wide at this quality/);
    expect(await start.isEnabled()).toBe(true);
    // The quality of the scene's own names its highdef.
    expect(await quality.locator('option[value="scene"]').textContent()).toBe('The scene’s own (highdef 1)');
    await page.context().close();
  });

  it('shows its progress, and Stop ends it with no download; the on-screen render resumes', async () => {
    const page = await openApp(app.browser, app.server.url, 'welcome');
    const before = await canvasPixels(page);
    let downloads = 0;
    page.on('download', () => downloads++);
    const exporter = await openExport(page);
    // 1920×1440 with 4×4 rays per pixel: 44 M samples, many seconds on any machine.
    await exporter.getByRole('radio', { name: '4×' }).check();
    await exporter.getByRole('combobox', { name: 'Quality' }).selectOption('4');
    await exporter.getByRole('button', { name: 'Export PNG' }).click();
    await page.waitForFunction(() => (document.querySelector('#export-progress') as HTMLProgressElement).value > 0, undefined, { timeout: 60_000 });
    expect(await exportState(page)).toBe('rendering');
    const stop = exporter.getByRole('button', { name: 'Stop the export' });
    expect(await stop.isEnabled()).toBe(true);
    await stop.click();
    await page.waitForFunction(() => (document.querySelector('dialog#export') as HTMLElement).dataset.state === 'stopped');
    expect(await exporter.locator('#export-progress-text').textContent()).toBe('Stopped: nothing was saved.');
    expect(await stop.isDisabled()).toBe(true);
    await page.waitForTimeout(300);
    expect(downloads).toBe(0);
    await exporter.getByRole('button', { name: 'Close the export' }).click();
    expect(differingBytes(await canvasPixels(page), before)).toBe(0);
    await page.context().close();
  });

  it('is not cancelled by a scene opened meanwhile (a hash change): that scene renders after it', async () => {
    const page = await openApp(app.browser, app.server.url, 'welcome');
    const exporter = await openExport(page);
    // 960×720 with 2×2 rays per pixel: 2.8 M samples, long enough to change the hash under it.
    await exporter.getByRole('radio', { name: '2×' }).check();
    await exporter.getByRole('combobox', { name: 'Quality' }).selectOption('2');
    const download = page.waitForEvent('download', { timeout: 120_000 });
    await exporter.getByRole('button', { name: 'Export PNG' }).click();
    await page.waitForFunction(() => (document.querySelector('#export-progress') as HTMLProgressElement).value > 0, undefined, { timeout: 60_000 });
    await page.evaluate(() => {
      location.hash = '#glass';
    });
    await page.waitForFunction(() => document.querySelector('#scene-name')?.textContent === 'glass.rt');
    await page.waitForFunction(() => ['done', 'stopped', 'failed'].includes((document.querySelector('dialog#export') as HTMLElement).dataset.state!), undefined, { timeout: 120_000 });
    expect(await exportState(page)).toBe('done');
    expect((await download).suggestedFilename()).toBe('welcome-960x720.png');
    // The scene opened meanwhile renders once the export is over.
    await page.waitForFunction(() => {
      const status = (document.querySelector('#render-status') as HTMLElement).dataset;
      return status.state === 'done' && status.trigger === 'open' && status.revision === (document.querySelector('#editor') as HTMLElement).dataset.revision;
    }, undefined, { timeout: 60_000 });
    await exporter.getByRole('button', { name: 'Close the export' }).click();
    await page.context().close();
  });

  it('pauses an on-screen render that is running and renders it again afterwards', async () => {
    const page = await openApp(app.browser, app.server.url, 'welcome');
    await page.locator('#live').uncheck();
    // A long on-screen render (1920×1440, highdef 2: 11 M samples), still running when Export starts.
    await setEditorText(page, welcome.replace(/width\s+480/, 'width 1920').replace(/height\s+360/, 'height 1440').replace(/highdef\s+1/, 'highdef 2'));
    await page.evaluate(() => {
      const status = document.querySelector('#render-status') as HTMLElement;
      // The state each time it changes (the attribute is also written again with the same value).
      status.dataset.seen = '';
      let last = '';
      new MutationObserver(() => {
        if (status.dataset.state === last) return;
        last = status.dataset.state!;
        status.dataset.seen += `${last},`;
      }).observe(status, { attributes: true, attributeFilter: ['data-state'] });
    });
    await page.getByRole('button', { name: 'Ray Trace' }).click();
    await waitForState(page, 'rendering');
    const exporter = await openExport(page);
    await exporter.getByRole('radio', { name: 'Width' }).check();
    await exporter.getByRole('spinbutton', { name: 'Export width in pixels' }).fill('96');
    const [download] = await Promise.all([page.waitForEvent('download'), exporter.getByRole('button', { name: 'Export PNG' }).click()]);
    expect(download.suggestedFilename()).toBe('welcome-96x72.png');
    await page.waitForFunction(() => /stopped,rendering,/.test((document.querySelector('#render-status') as HTMLElement).dataset.seen!));
    expect(await page.$eval('#render-status', (element) => (element as HTMLElement).dataset.seen)).toMatch(/^rendering,stopped,rendering,$/);
    await exporter.getByRole('button', { name: 'Close the export' }).click();
    await page.getByRole('button', { name: 'Stop', exact: true }).click();
    await page.context().close();
  });
});
