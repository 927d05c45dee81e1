/**
 * The report of `rt-render check`, opened as a user opens a CI artifact: its index.html from
 * disk (a file: URL, no server), showing each failing scene's actual, expected and diff images
 * side by side, every one loaded from its relative path.
 */

import { mkdirSync, mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import type { Browser } from 'playwright';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { runCli } from '../../src/cli/run-cli.ts';
import { decodePng, encodePng } from '../../src/node/png.ts';
import { launchChromium } from '../../scripts/support/chromium.ts';

const quiet = { stdout: { write: () => true }, stderr: { write: () => true } };
let browser: Browser;

beforeAll(async () => {
  browser = await launchChromium();
});
afterAll(async () => {
  await browser?.close();
});

describe('the check report', () => {
  it('opens from disk and shows each failing scene\'s three images side by side', async () => {
    const root = mkdtempSync(join(tmpdir(), 'rt-report-'));
    // A name a URL must escape, so the relative paths are checked as URLs too.
    const scenes = join(root, 'scenes');
    mkdirSync(scenes);
    const scene = 'global {\n width 40\n height 30\n}\nitem {\n type sphere\n radius 40\n}\nitem {\n type plane\n color 3060A0\n}\n';
    writeFileSync(join(scenes, 'ball #1.rt'), scene);
    writeFileSync(join(scenes, 'same.rt'), scene);
    const golden = join(root, 'golden');
    expect(await runCli([scenes, '--out-dir', golden, '--workers', '1'], quiet)).toBe(0);
    const file = join(golden, 'ball #1.png');
    const image = decodePng(readFileSync(file));
    const data = new Uint8Array(image.data);
    data[0] ^= 0x80;
    writeFileSync(file, encodePng({ ...image, data }));
    const report = join(root, 'report folder');
    expect(await runCli(['check', scenes, '--golden', golden, '--report', report, '--workers', '1'], quiet)).toBe(1);

    const page = await browser.newPage();
    try {
      await page.goto(pathToFileURL(join(report, 'index.html')).href);
      await page.waitForFunction(() => [...document.images].every((img) => img.complete));
      const shown = await page.evaluate(() =>
        [...document.querySelectorAll('section')].map((section) => ({
          title: section.querySelector('h2')?.firstChild?.textContent?.trim(),
          message: section.querySelector('.message')?.textContent,
          images: [...section.querySelectorAll('img')].map((img) => {
            const box = img.getBoundingClientRect();
            return { alt: img.alt, width: img.naturalWidth, height: img.naturalHeight, left: box.left, top: box.top, shownWidth: box.width };
          }),
        })),
      );
      expect(shown).toHaveLength(1);
      expect(shown[0].title).toBe('ball #1');
      expect(shown[0].message).toBe('1 pixel differs by more than 0 (up to 128); at most 0 pixels may');
      const images = shown[0].images;
      expect(images.map((img) => img.alt)).toEqual(['actual', 'expected', 'diff']);
      for (const img of images) {
        expect([img.width, img.height]).toEqual([40, 30]); // loaded from disk, not broken
        expect(img.shownWidth).toBeGreaterThan(0);
        expect(img.top).toBe(images[0].top); // side by side, in one row
      }
      expect(images[0].left).toBeLessThan(images[1].left);
      expect(images[1].left).toBeLessThan(images[2].left);
      expect(await page.locator('ul.passed li').allTextContents()).toEqual(['same']);
    } finally {
      await page.close();
    }
  });
});
