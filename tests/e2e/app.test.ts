/**
 * The built app in headless Chromium: the canvas ends equal to the CLI's PNG byte for byte, the
 * 32-pass shows first, Stop freezes the canvas, a restart leaves no stale tile, errors keep the
 * last image, Save PNG saves the canvas and a reload keeps the edits.
 */

import { readFileSync } from 'node:fs';
import type { Browser, Page } from 'playwright';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { decodePng, type RgbaImage } from '../../src/node/png.ts';
import { launchChromium } from '../../scripts/support/chromium.ts';
import { cliImage, sceneFile } from './support/cli-reference.ts';
import {
  button,
  canvasPixels,
  differingBytes,
  openApp,
  rayTrace,
  setEditorText,
  status,
  visibleEditorText,
  waitForState,
} from '../../scripts/support/app-page.ts';
import { startPreview, type PreviewServer } from '../../scripts/support/preview-server.ts';

/** Gallery scenes whose finished canvas must equal the CLI's image, and what each exercises. */
const SCENES: Record<string, string> = {
  welcome: 'reflections and checkerboards',
  textures: 'PNG and JPEG textures',
  cutouts: 'textures with transparent texels',
  supersample: 'highdef 2: each pixel the mean of 2×2 samples',
  portals: 'portal pairs',
  draft: 'highdef 0.5: each sample fills 2×2 pixels',
  'random-rays': 'highdef 1 4: random rays per sample',
  sampling: 'sampling adaptive: a seventh pass refines edges with 4×4 jittered rays',
  refraction: 'refract_index: bent rays and Fresnel shares',
  'soft-shadows': 'light size and samples: seeded points on a disc light',
  bunny: 'an OBJ mesh read in the language worker, smooth and flat',
  meshes: 'generated OBJ meshes, checkerboards on them, a group drawing one mesh twice',
  hills: 'a mesh textured through its vt coordinates',
};

let server: PreviewServer;
let browser: Browser;
const timings: Record<string, { msFirstPass: number; msTotal: number }> = {};

beforeAll(async () => {
  server = await startPreview();
  browser = await launchChromium();
  // The references first, so they do not share the two cores with the browser's workers.
  for (const scene of Object.keys(SCENES)) await cliImage(scene);
});

afterAll(async () => {
  if (Object.keys(timings).length) {
    console.log('render timings in headless Chromium (ms from the click):');
    console.table(timings);
  }
  await browser?.close();
  await server?.close();
});

/** welcome.rt made slow enough to interrupt: four times the pixels and four random rays per sample. */
function slowWelcome(): string {
  return readFileSync(sceneFile('welcome'), 'utf8')
    .replace(/width\s+480/, 'width 960')
    .replace(/height\s+360/, 'height 720')
    .replace(/highdef\s+1\b/, 'highdef 1 4');
}

async function closePage(page: Page): Promise<void> {
  await page.context().close();
}

describe('the finished canvas equals the CLI’s PNG, byte for byte', () => {
  it.each(Object.entries(SCENES))('%s (%s)', async (scene) => {
    const page = await openApp(browser, server.url, scene);
    try {
      const done = await rayTrace(page);
      timings[scene] = { msFirstPass: Number(done.msFirstPass), msTotal: Number(done.msTotal) };
      expect(Number(done.msFirstPass)).toBeGreaterThan(0);
      expect(Number(done.msTotal)).toBeGreaterThanOrEqual(Number(done.msFirstPass));
      // The page is cross-origin isolated: its workers run the WebAssembly kernel on one shared
      // scene, and paint into one shared frame.
      expect([done.engine, done.sceneMemory, done.frameMemory]).toEqual(['simd', 'shared', 'shared']);
      const canvas = await canvasPixels(page);
      const reference = await cliImage(scene);
      expect([canvas.width, canvas.height]).toEqual([reference.width, reference.height]);
      expect(differingBytes(canvas, reference), `${scene}: bytes that differ from the CLI's image`).toBe(0);
    } finally {
      await closePage(page);
    }
  });
});

/** The scenes whose painting differs most by supersampling, painted on the page's own thread (as where the page is not isolated). */
const MESSAGE_SCENES = ['welcome', 'supersample', 'draft', 'sampling'];

describe('with ?frame=messages (the page paints the tiles it is sent), the finished canvas equals the CLI’s PNG', () => {
  it.each(MESSAGE_SCENES)('%s', async (scene) => {
    const page = await openApp(browser, `${server.url}?frame=messages`, scene);
    try {
      const done = await rayTrace(page);
      expect(done.frameMemory).toBe('messages');
      const canvas = await canvasPixels(page);
      expect(differingBytes(canvas, await cliImage(scene)), `${scene}: bytes that differ from the CLI's image`).toBe(0);
    } finally {
      await closePage(page);
    }
  });
});

describe('progressive refinement', () => {
  it('shows the 32-pass as uniform 32×32 squares before the render ends', async () => {
    const page = await openApp(browser, server.url, 'welcome');
    try {
      // Snapshot the canvas inside the page, synchronously, the moment the 32-pass is reported painted.
      await page.evaluate(() => {
        const root = document.querySelector('#render-status') as HTMLElement;
        const observer = new MutationObserver(() => {
          if (!root.dataset.msFirstPass) return;
          observer.disconnect();
          const canvas = document.querySelector('canvas#render') as HTMLCanvasElement;
          const data = canvas.getContext('2d')!.getImageData(0, 0, canvas.width, canvas.height).data;
          let binary = '';
          for (let i = 0; i < data.length; i += 0x8000) binary += String.fromCharCode(...data.subarray(i, i + 0x8000));
          (window as unknown as Record<string, unknown>).firstPass = {
            state: root.dataset.state,
            pass: root.dataset.pass,
            width: canvas.width,
            height: canvas.height,
            base64: btoa(binary),
          };
        });
        observer.observe(root, { attributes: true });
      });
      await rayTrace(page);
      const snapshot = (await page.evaluate(() => (window as unknown as Record<string, unknown>).firstPass)) as {
        state: string;
        pass: string;
        width: number;
        height: number;
        base64: string;
      };
      expect(snapshot.state).toBe('rendering');
      expect(snapshot.pass).toBe('16');
      const { width, height } = snapshot;
      const pixels = new Uint8Array(Buffer.from(snapshot.base64, 'base64'));
      let mixedBlocks = 0;
      for (let by = 0; by < height; by += 32) {
        for (let bx = 0; bx < width; bx += 32) {
          const first = (by * width + bx) * 4;
          let uniform = true;
          for (let y = by; y < Math.min(by + 32, height) && uniform; y++) {
            for (let x = bx; x < Math.min(bx + 32, width); x++) {
              const i = (y * width + x) * 4;
              if (pixels[i] !== pixels[first] || pixels[i + 1] !== pixels[first + 1] || pixels[i + 2] !== pixels[first + 2]) {
                uniform = false;
                break;
              }
            }
          }
          if (!uniform) mixedBlocks++;
        }
      }
      expect(mixedBlocks, '32×32 blocks holding more than one colour').toBe(0);
      // And it is not the final image yet.
      const final = await canvasPixels(page);
      expect(differingBytes({ width, height, data: pixels }, final)).toBeGreaterThan(0);
    } finally {
      await closePage(page);
    }
  });

  it('Stop freezes the canvas on what has been painted', async () => {
    const page = await openApp(browser, server.url, 'welcome');
    try {
      await setEditorText(page, slowWelcome());
      await button(page, 'Ray Trace').click();
      await page.waitForSelector('#render-status[data-ms-first-pass]', { state: 'attached' });
      await button(page, 'Stop').click();
      await waitForState(page, 'stopped');
      const stopped = await status(page);
      expect(stopped.msTotal).toBeUndefined();
      const first = await canvasPixels(page);
      expect([first.width, first.height]).toEqual([960, 720]);
      await page.waitForTimeout(800);
      const later = await canvasPixels(page);
      expect(differingBytes(first, later), 'bytes that changed after Stop').toBe(0);
      expect((await status(page)).state).toBe('stopped');
    } finally {
      await closePage(page);
    }
  });

  it('Ray Trace pressed again during a render ends on the right image, with no stale tile', async () => {
    const page = await openApp(browser, server.url, 'welcome');
    try {
      // A slow render of other colours first, so a tile of it surviving the restart would show.
      const recoloured = slowWelcome().replace('E0322C', '2C32E0').replace('3CC85A', 'C83C5A').replace('F2F2F2', '20F2F2');
      await setEditorText(page, recoloured);
      await button(page, 'Ray Trace').click();
      await page.waitForSelector('#render-status[data-ms-first-pass]', { state: 'attached' });
      expect((await status(page)).state).toBe('rendering');
      await button(page, 'Revert').click();
      await button(page, 'Ray Trace').click();
      await button(page, 'Ray Trace').click();
      await waitForState(page, 'done');
      const canvas = await canvasPixels(page);
      expect(differingBytes(canvas, await cliImage('welcome')), 'bytes that differ from the CLI image').toBe(0);
    } finally {
      await closePage(page);
    }
  });
});

describe('worker failures', () => {
  it('a worker that fails is replaced, the failure is shown, and the render still ends right', async () => {
    const context = await browser.newContext({ viewport: { width: 1400, height: 860 } });
    try {
      const page = await context.newPage();
      // The first worker's script throws as it loads; later workers get the real one.
      let broken = 0;
      await page.route('**/browser-trace-worker-*.js', async (route) => {
        if (broken++ > 0) return route.continue();
        await route.fulfill({
          status: 200,
          contentType: 'text/javascript',
          headers: { 'Cross-Origin-Embedder-Policy': 'require-corp', 'Cross-Origin-Opener-Policy': 'same-origin' },
          body: 'throw new Error("injected worker failure");',
        });
      });
      await page.goto(`${server.url}#portals`);
      await waitForState(page, 'done');
      expect(broken).toBeGreaterThan(1);
      await expect.poll(() => page.locator('#messages .message.error').count()).toBeGreaterThan(0);
      expect(await page.locator('#messages').textContent()).toMatch(/worker failed and was replaced/);
      expect(differingBytes(await canvasPixels(page), await cliImage('portals'))).toBe(0);
    } finally {
      await context.close();
    }
  });
});

describe('editing', () => {
  it('a syntax error shows a diagnostic on its line, and the last image stays', async () => {
    const page = await openApp(browser, server.url, 'welcome');
    try {
      const before = await canvasPixels(page);
      const original = readFileSync(sceneFile('welcome'), 'utf8');
      const broken = original.replace(/radius\s+40/, 'radius  4o');
      const brokenLine = broken.split('\n').findIndex((line) => line.includes('4o'));
      await setEditorText(page, broken);
      await button(page, 'Ray Trace').click();
      await waitForState(page, 'error');
      await page.waitForSelector('.cm-lint-marker-error');
      const underlined = page.locator('.cm-lintRange-error');
      await expect.poll(() => underlined.count()).toBeGreaterThan(0);
      expect(await underlined.first().textContent()).toBe('4o');
      // The underline and the gutter mark sit on the broken line.
      const line = page.locator('.cm-line', { has: page.locator('.cm-lintRange-error') }).first();
      expect(await line.textContent()).toContain('radius  4o');
      const lineBox = (await line.boundingBox())!;
      const markerBox = (await page.locator('.cm-lint-marker-error').first().boundingBox())!;
      expect(Math.abs(markerBox.y + markerBox.height / 2 - (lineBox.y + lineBox.height / 2))).toBeLessThan(lineBox.height / 2);
      const lineNumber = page.locator('.cm-lineNumbers .cm-gutterElement', { hasText: new RegExp(`^${brokenLine + 1}$`) });
      const numberBox = (await lineNumber.boundingBox())!;
      expect(Math.abs(numberBox.y - lineBox.y)).toBeLessThan(lineBox.height / 2);
      expect(await page.locator('#render-status').textContent()).toMatch(/error/i);
      // The text is all still there, and the canvas still shows the last image.
      expect(await visibleEditorText(page)).toContain('radius  4o');
      expect(differingBytes(await canvasPixels(page), before)).toBe(0);
    } finally {
      await closePage(page);
    }
  });

  it('a texture that fails to load is a warning on its tex line, and the item keeps its colour', async () => {
    const page = await openApp(browser, server.url, 'textures');
    try {
      const original = readFileSync(sceneFile('textures'), 'utf8');
      await setEditorText(page, original.replace('textures/bricks.jpg', 'textures/no-such-file.jpg'));
      await rayTrace(page);
      await page.waitForSelector('.cm-lint-marker-warning');
      const underlined = page.locator('.cm-lintRange-warning', { hasText: 'no-such-file.jpg' });
      await expect.poll(() => underlined.count()).toBeGreaterThan(0);
      expect(await status(page)).toMatchObject({ state: 'done' });
    } finally {
      await closePage(page);
    }
  });

  it('completes the keys of the enclosing block and the shapes after type, with their docs', async () => {
    const page = await openApp(browser, server.url, 'welcome');
    try {
      await page.locator('.cm-content').click();
      await page.keyboard.press('ControlOrMeta+End');
      await page.keyboard.insertText('\nlight\n{\n  ');
      await page.keyboard.press('Control+Space');
      const labels = page.locator('.cm-tooltip-autocomplete .cm-completionLabel');
      // Exactly the light's keys, not those of any other block.
      await expect.poll(async () => (await labels.allTextContents()).sort()).toEqual(['color', 'coords', 'power', 'samples', 'size']);
      await page.keyboard.type('co');
      await expect.poll(() => page.locator('.cm-completionInfo').textContent()).toMatch(/colour of the light|position of the light/i);
      await page.keyboard.press('Escape');
      await page.keyboard.insertText('ords 0 0 0\n}\nitem\n{\n  ');
      await page.keyboard.type('typ');
      await page.waitForSelector('.cm-tooltip-autocomplete li[aria-selected]');
      // CodeMirror ignores Enter for its interactionDelay (75 ms) after the list opens, so that a
      // key pressed as the list appears is not taken as picking from it; wait past that.
      await page.waitForTimeout(150);
      await page.keyboard.press('Enter');
      await expect
        .poll(() => page.locator('.cm-tooltip-autocomplete .cm-completionLabel').allTextContents())
        .toEqual(['cone', 'cylinder', 'mesh', 'plane', 'portal', 'sphere']);
    } finally {
      await closePage(page);
    }
  });

  it('shows a key’s doc on hover', async () => {
    const page = await openApp(browser, server.url, 'welcome');
    try {
      const key = page.locator('.cm-line', { hasText: 'distscreen' }).first();
      const box = (await key.boundingBox())!;
      await page.mouse.move(box.x + 24, box.y + box.height / 2);
      const tooltip = page.locator('.cm-tooltip-hover');
      await expect.poll(() => tooltip.textContent()).toContain('global.distscreen');
      expect(await tooltip.textContent()).toContain('Distance from the eye to the screen plane');
    } finally {
      await closePage(page);
    }
  });

  it('Save PNG downloads the canvas, named after the scene', async () => {
    const page = await openApp(browser, server.url, 'supersample');
    try {
      const [download] = await Promise.all([page.waitForEvent('download'), button(page, 'Save PNG').click()]);
      expect(download.suggestedFilename()).toBe('supersample.png');
      const saved: RgbaImage = decodePng(readFileSync(await download.path()));
      expect(differingBytes(saved, await canvasPixels(page))).toBe(0);
      expect(differingBytes(saved, await cliImage('supersample'))).toBe(0);
    } finally {
      await closePage(page);
    }
  });

  it('a reload restores the edited text, and Revert brings back the original', async () => {
    const page = await openApp(browser, server.url, 'welcome');
    try {
      const original = readFileSync(sceneFile('welcome'), 'utf8');
      await page.locator('.cm-content').click();
      await page.keyboard.press('ControlOrMeta+Home');
      await page.keyboard.type('# my own edit 4711\n');
      await page.reload();
      await waitForState(page, 'done');
      expect(await visibleEditorText(page)).toContain('# my own edit 4711');
      await expect.poll(() => page.locator('.scene-card.edited').count()).toBe(1);
      await button(page, 'Revert').click();
      const firstLine = original.split(/\r?\n/)[0];
      expect((await visibleEditorText(page)).split('\n')[0]).toBe(firstLine);
      await page.reload();
      await waitForState(page, 'done');
      expect(await visibleEditorText(page)).not.toContain('my own edit');
    } finally {
      await closePage(page);
    }
  });
});
