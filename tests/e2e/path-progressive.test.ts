/**
 * A path traced scene in the built app: after the 32→1 passes the canvas keeps converging, the
 * status counts `N / spp samples per pixel` (`data-spp`) and the noise (`data-noise`), the
 * finished canvas is the CLI's PNG byte for byte, Stop keeps the image, and a Live edit starts
 * the accumulation again.
 */

import { dirname } from 'node:path';
import { fileURLToPath } from 'node:url';
import type { Page } from 'playwright';
import { describe, expect, it } from 'vitest';
import { loadSceneText } from '../../src/node/load-scene.ts';
import { renderWithWorkers } from '../../src/node/render-file.ts';
import { button, canvasPixels, differingBytes, openApp, setEditorText, status, waitForState } from '../../scripts/support/app-page.ts';
import { smallCornellBox } from '../support/small-cornell-box.ts';
import { servedApp } from './support/served-app.ts';

const app = servedApp();

/** The CLI's image of a scene's text (its own code path: `renderWithWorkers`). */
async function cliImageOf(text: string) {
  const loaded = await loadSceneText(text, 'path.rt', [dirname(fileURLToPath(import.meta.url))]);
  if (!loaded.packed) throw new Error(`the scene does not compile: ${loaded.diagnostics.map((d) => d.message).join('; ')}`);
  return (await renderWithWorkers(loaded.packed, 2)).image;
}

/** Records every `data-spp` the status takes from now on, and the noise with it, in the page. */
async function recordSamples(page: Page): Promise<void> {
  await page.evaluate(() => {
    const root = document.querySelector('#render-status') as HTMLElement;
    const seen: { spp: string | undefined; noise: string | undefined; state: string | undefined }[] = [];
    (window as unknown as Record<string, unknown>).sppSeen = seen;
    new MutationObserver(() => {
      const last = seen.at(-1);
      const now = { spp: root.dataset.spp, noise: root.dataset.noise, state: root.dataset.state };
      if (!last || last.spp !== now.spp || last.noise !== now.noise || last.state !== now.state) seen.push(now);
    }).observe(root, { attributes: true });
  });
}

const samplesSeen = (page: Page) =>
  page.evaluate(() => (window as unknown as Record<string, unknown>).sppSeen) as Promise<{ spp?: string; noise?: string; state?: string }[]>;

const headline = (page: Page) => page.locator('#render-status .status-headline').textContent();

describe('a path traced scene in the page', () => {
  it('accumulates to spp samples per pixel, the noise falling, and ends on the CLI\'s PNG byte for byte', async () => {
    // 128 pixels a side: four accumulation tiles a round (ACCUMULATE_TILE_SIDE 64), so the rounds
    // last several canvas updates even on a quiet machine; at 64 the whole accumulation (one tile
    // a round) could end within two updates and the status show a single count.
    const text = smallCornellBox(128, 24);
    const reference = await cliImageOf(text);
    const page = await openApp(app.browser, app.server.url, 'welcome');
    try {
      await page.getByRole('checkbox', { name: 'Live' }).uncheck();
      await setEditorText(page, text);
      await recordSamples(page);
      await button(page, 'Ray Trace').click();
      await waitForState(page, 'done');
      const done = await status(page);
      expect((done as unknown as Record<string, string>).spp).toBe('24');
      expect(Number((done as unknown as Record<string, string>).noise)).toBeGreaterThan(0);
      expect(await page.locator('#render-status .status-details').textContent()).toContain('24 / 24 samples per pixel');
      // While rendering the status counted up through the rounds: 1, then more, then 24.
      const seen = (await samplesSeen(page)).filter((entry) => entry.state === 'rendering' && entry.spp !== undefined).map((entry) => Number(entry.spp));
      expect(seen.length).toBeGreaterThan(1);
      expect(seen).toEqual([...seen].sort((a, b) => a - b));
      expect(Math.max(...seen)).toBeLessThanOrEqual(24);
      const noises = (await samplesSeen(page)).filter((entry) => entry.noise !== undefined).map((entry) => Number(entry.noise));
      expect(noises.at(-1)!).toBeLessThan(noises[0]);
      expect(differingBytes(await canvasPixels(page), reference), 'bytes that differ from the CLI image').toBe(0);
    } finally {
      await page.context().close();
    }
  });

  it('Stop keeps the image and the samples it has, and says so', async () => {
    const page = await openApp(app.browser, app.server.url, 'welcome');
    try {
      await page.getByRole('checkbox', { name: 'Live' }).uncheck();
      await setEditorText(page, smallCornellBox(256, 4096));
      await button(page, 'Ray Trace').click();
      await page.waitForFunction(() => Number((document.querySelector('#render-status') as HTMLElement).dataset.spp ?? 0) >= 2, undefined, { timeout: 60_000 });
      expect(await headline(page)).toMatch(/^\d+ \/ 4096 samples per pixel/);
      await button(page, 'Stop').click();
      await waitForState(page, 'stopped');
      const stopped = (await status(page)) as unknown as Record<string, string>;
      expect(Number(stopped.spp)).toBeGreaterThanOrEqual(2);
      expect(await page.locator('#render-status .status-details').textContent()).toMatch(/^at \d+ \/ 4096 samples per pixel.*the image stays/);
      const first = await canvasPixels(page);
      expect([first.width, first.height]).toEqual([256, 256]);
      await page.waitForTimeout(800);
      expect(differingBytes(first, await canvasPixels(page)), 'bytes that changed after Stop').toBe(0);
      expect((await status(page)).state).toBe('stopped');
    } finally {
      await page.context().close();
    }
  });

  it('a Live edit starts the accumulation again, for the edited scene', async () => {
    const page = await openApp(app.browser, app.server.url, 'welcome');
    try {
      await setEditorText(page, smallCornellBox(160, 4096));
      await page.waitForFunction(() => Number((document.querySelector('#render-status') as HTMLElement).dataset.spp ?? 0) >= 2, undefined, { timeout: 60_000 });
      await recordSamples(page);
      // An edit (Live is on): the render starts over, from the first sample, and ends at its spp.
      const edited = smallCornellBox(160, 3);
      await setEditorText(page, edited);
      await page.waitForFunction(() => {
        const data = (document.querySelector('#render-status') as HTMLElement).dataset;
        return data.state === 'done' && data.trigger === 'edit';
      }, undefined, { timeout: 60_000 });
      expect(((await status(page)) as unknown as Record<string, string>).spp).toBe('3');
      const seen = (await samplesSeen(page)).map((entry) => entry.spp);
      // The old render's count was dropped (the new render begins without one) before the new one counted up.
      expect(seen).toContain(undefined);
      expect(differingBytes(await canvasPixels(page), await cliImageOf(edited)), 'bytes that differ from the CLI image').toBe(0);
    } finally {
      await page.context().close();
    }
  });
});
