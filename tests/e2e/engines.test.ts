/**
 * The trace engines in the browser. Served with a Content-Security-Policy that forbids compiling
 * WebAssembly (the app's own policy without 'wasm-unsafe-eval'), the workers fall back by
 * themselves to `js`, the kernel as JavaScript: the status line says so, `data-engine` is `js`,
 * and the canvas holds the CLI's bytes. And `?engine=` forces an engine on a page that could run
 * the fastest.
 */

import type { Browser, Page } from 'playwright';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { CONTENT_SECURITY_POLICY } from '../../vite.config.ts';
import { launchChromium } from '../../scripts/support/chromium.ts';
import { canvasPixels, differingBytes, openApp, status } from '../../scripts/support/app-page.ts';
import { cliImage } from './support/cli-reference.ts';
import { startPreview, type PreviewServer } from '../../scripts/support/preview-server.ts';

/** A mesh scene (the slab test's scalar twin), and one of pairs, portals and textures. */
const SCENES = ['meshes', 'portals'];

const NO_WASM_POLICY = CONTENT_SECURITY_POLICY.replace(" 'wasm-unsafe-eval'", '');

let strict: PreviewServer;
let usual: PreviewServer;
let browser: Browser;

beforeAll(async () => {
  strict = await startPreview({ contentSecurityPolicy: NO_WASM_POLICY });
  usual = await startPreview();
  browser = await launchChromium();
  // The references first, so they do not share the two cores with the browser's workers.
  for (const scene of SCENES) await cliImage(scene);
}, 240_000);

afterAll(async () => {
  await browser?.close();
  await strict?.close();
  await usual?.close();
});

const statusLine = (page: Page) => page.$eval('#render-status', (element) => element.textContent ?? '');

describe('a page that may not compile WebAssembly', () => {
  it('is served with a policy that forbids it', () => {
    expect(NO_WASM_POLICY).not.toBe(CONTENT_SECURITY_POLICY);
    expect(NO_WASM_POLICY).not.toContain('wasm');
  });

  it.each(SCENES)('renders %s with the js engine, says so, and paints the CLI bytes', async (scene) => {
    const page = await openApp(browser, strict.url, scene);
    try {
      // The page itself refuses to compile WebAssembly: the policy is in force.
      const compiles = await page.evaluate(() => {
        try {
          new WebAssembly.Module(new Uint8Array([0, 97, 115, 109, 1, 0, 0, 0]));
          return true;
        } catch {
          return false;
        }
      });
      expect(compiles).toBe(false);
      const done = await status(page);
      expect(done.engine).toBe('js');
      expect(await statusLine(page)).toContain('JavaScript kernel');
      expect(differingBytes(await canvasPixels(page), await cliImage(scene)), `${scene}: bytes that differ from the CLI's image`).toBe(0);
    } finally {
      await page.context().close();
    }
  }, 240_000);

  it('reports an ?engine= it cannot run and falls back to the one it can', async () => {
    const page = await openApp(browser, `${strict.url}?engine=simd`, 'portals');
    try {
      const done = await status(page);
      expect(done.state).toBe('done');
      expect(done.engine).toBe('js');
      expect(await page.locator('#messages .message.error', { hasText: '?engine=simd cannot run here' }).count()).toBe(1);
      expect(differingBytes(await canvasPixels(page), await cliImage('portals'))).toBe(0);
    } finally {
      await page.context().close();
    }
  }, 240_000);
});

describe('?engine= on a page that can run every engine', () => {
  it.each(['scalar', 'js'])('makes the workers trace portals with %s, to the CLI bytes', async (engine) => {
    const page = await openApp(browser, `${usual.url}?engine=${engine}`, 'portals');
    try {
      expect((await status(page)).engine).toBe(engine);
      expect(differingBytes(await canvasPixels(page), await cliImage('portals'))).toBe(0);
    } finally {
      await page.context().close();
    }
  }, 240_000);

  it('leaves the fastest, simd, without it', async () => {
    const page = await openApp(browser, usual.url, 'portals');
    try {
      expect((await status(page)).engine).toBe('simd');
      expect(await statusLine(page)).not.toMatch(/JavaScript kernel|scalar WebAssembly/);
    } finally {
      await page.context().close();
    }
  }, 240_000);
});
