/**
 * The defects of issue 20 that a new user met, each held to its fix: the outline and "Picked:"
 * line never outlive the image they were of, the outline never tints the item, a scene opens at
 * its top, an error keeps the last finished image (never a tear), a typed `}` steps over the
 * auto-inserted one, clearer messages reach the page, the long-render notice goes with its render,
 * problems do not resize the image, Live turned on renders what was typed while it was off,
 * pokeballs opens with no warning, a phone's width works, and a very long Share link says so.
 */

import { readFileSync } from 'node:fs';
import type { Page } from 'playwright';
import { describe, expect, it } from 'vitest';
import { loadSceneFile } from '../../src/node/load-scene.ts';
import { probeItem, type PackedScene } from '../../src/tracer/index.ts';
import { canvasPixels, differingBytes, openApp, setEditorText, status, visibleEditorText, waitForState } from '../../scripts/support/app-page.ts';
import { sceneFile } from './support/cli-reference.ts';
import { centreOf, clickPixel, cursorLine } from './support/canvas-pointer.ts';
import { servedApp } from './support/served-app.ts';

const app = servedApp();
const welcomeText = readFileSync(sceneFile('welcome'), 'utf8');
const lineOf = (marker: string) => welcomeText.split('\n').findIndex((line) => line.includes(marker)) + 1;
/** welcome.rt draws the floor, then the red, mirror and green balls, in text order. */
const RED_BALL = 1;
const MIRROR_BALL = 2;

let welcomePacked: PackedScene | null = null;
async function welcome(): Promise<PackedScene> {
  welcomePacked ??= (await loadSceneFile(sceneFile('welcome'))).packed!;
  return welcomePacked;
}

/** The mean of the image pixels that show `item`. */
const frames = (page: Page) => page.evaluate(() => new Promise((resolve) => requestAnimationFrame(() => requestAnimationFrame(resolve))));
const overlayHidden = (page: Page) => page.$eval('canvas#pick-overlay', (element) => (element as HTMLCanvasElement).hidden);

/** Puts the editor's cursor at the end of 1-based line `line`. */
async function cursorToLine(page: Page, line: number): Promise<void> {
  await page.locator('.cm-content').click();
  await page.keyboard.press('ControlOrMeta+Home');
  for (let presses = 0; presses < 1000 && (await cursorLine(page)) < line; presses++) await page.keyboard.press('ArrowDown');
  await page.keyboard.press('End');
  expect(await cursorLine(page)).toBe(line);
}

/** The alpha byte of every pixel of the outline overlay. */
const overlayAlpha = (page: Page) =>
  page.$eval('canvas#pick-overlay', (element) => {
    const canvas = element as HTMLCanvasElement;
    return [...canvas.getContext('2d')!.getImageData(0, 0, canvas.width, canvas.height).data].filter((_, i) => i % 4 === 3);
  });

const editorRevision = (page: Page) => page.$eval('#editor', (element) => (element as HTMLElement).dataset.revision);

describe('1: the outline and the "Picked:" line are of the image shown', () => {
  it('a pick and its outline go when another scene is opened', async () => {
    const packed = await welcome();
    const page = await openApp(app.browser, app.server.url, 'welcome');
    try {
      const mirror = centreOf(packed, MIRROR_BALL);
      await clickPixel(page, mirror.x, mirror.y);
      await page.waitForSelector(`#render-status[data-picked-line="${lineOf('# mirror ball')}"]`, { state: 'attached' });
      await page.waitForSelector('canvas#pick-overlay:not([hidden])', { state: 'attached' });
      expect(await page.textContent('#render-status .pick-line')).toContain(`sphere · item at line ${lineOf('# mirror ball')}`);
      await page.locator('.scene-card[href="#draft"]').click();
      await page.waitForSelector('#render-status[data-trigger="open"][data-state="done"]', { state: 'attached' });
      await frames(page);
      expect(await overlayHidden(page)).toBe(true);
      expect(await page.textContent('#render-status .pick-line')).toBe('');
      expect(await page.$eval('#render-status', (element) => (element as HTMLElement).dataset.pickedLine)).toBeUndefined();
    } finally {
      await page.context().close();
    }
  });

  it('the cursor leaving the block while the edited scene renders leaves no outline', async () => {
    const page = await openApp(app.browser, app.server.url, 'welcome');
    try {
      await cursorToLine(page, lineOf('# red ball') + 4); // `radius  40`
      await page.waitForSelector('canvas#pick-overlay:not([hidden])', { state: 'attached' });
      await page.keyboard.type('1');
      const revision = await editorRevision(page);
      // The render of the edit has started (its scene is shown) and the cursor goes to line 1.
      await page.waitForSelector(`#render-status[data-revision="${revision}"]`, { state: 'attached' });
      await page.keyboard.press('ControlOrMeta+Home');
      await frames(page);
      expect(await overlayHidden(page)).toBe(true);
      await waitForState(page, 'done');
      await frames(page);
      expect(await overlayHidden(page)).toBe(true);
    } finally {
      await page.context().close();
    }
  });
});

describe('2: the outline is a contour around the item, never over it', () => {
  it('every pixel of the red ball shows the render’s own colour, and a contour surrounds it', async () => {
    const packed = await welcome();
    const page = await openApp(app.browser, app.server.url, 'welcome');
    try {
      const before = await canvasPixels(page);
      await cursorToLine(page, lineOf('# red ball') + 5); // `color   E0322C`
      await page.waitForSelector('canvas#pick-overlay:not([hidden])', { state: 'attached' });
      const alpha = await overlayAlpha(page);
      let onBall = 0, contour = 0;
      for (let y = 0; y < 360; y++) for (let x = 0; x < 480; x++) {
        const item = probeItem(packed, x, y);
        if (item === RED_BALL) {
          onBall++;
          // Nothing of the overlay lies over the ball: its pixels are the render's.
          expect(alpha[y * 480 + x], `overlay at ${x},${y}`).toBe(0);
        } else if (alpha[y * 480 + x] > 0) {
          contour++;
        }
      }
      expect(onBall).toBeGreaterThan(1000);
      // A contour a few pixels wide around the whole ball (its circumference is about 250 pixels).
      expect(contour).toBeGreaterThan(500);
      // The contour and its halo are of two contrasting colours: light and dark.
      const colours = await page.$eval('canvas#pick-overlay', (element) => {
        const canvas = element as HTMLCanvasElement;
        const data = canvas.getContext('2d')!.getImageData(0, 0, canvas.width, canvas.height).data;
        const lightness = new Set<number>();
        for (let i = 0; i < data.length; i += 4) if (data[i + 3] > 0) lightness.add(Math.round((data[i] + data[i + 1] + data[i + 2]) / 3 / 64));
        return [...lightness];
      });
      expect(Math.max(...colours) - Math.min(...colours)).toBeGreaterThanOrEqual(2);
      expect(differingBytes(await canvasPixels(page), before)).toBe(0);
    } finally {
      await page.context().close();
    }
  });
});

describe('4: a scene opens at its top', () => {
  it('a scene opened after one scrolled to its end shows its first line', async () => {
    const page = await openApp(app.browser, app.server.url, 'welcome', { width: 1400, height: 600 });
    try {
      await page.locator('.cm-content').click();
      await page.keyboard.press('ControlOrMeta+End');
      await frames(page);
      expect(await page.$eval('.cm-scroller', (element) => element.scrollTop)).toBeGreaterThan(100);
      await page.locator('.scene-card[href="#ambient"]').click();
      await page.waitForSelector('#render-status[data-trigger="open"][data-state="done"]', { state: 'attached' });
      await frames(page);
      expect(await page.$eval('.cm-scroller', (element) => element.scrollTop)).toBe(0);
      const firstLine = readFileSync(sceneFile('ambient'), 'utf8').split('\n')[0];
      expect((await visibleEditorText(page)).split('\n')[0]).toBe(firstLine);
    } finally {
      await page.context().close();
    }
  });
});

describe('6: an error keeps the last finished image', () => {
  it('a Live render interrupted by an error leaves the last finished image, byte for byte', async () => {
    const page = await openApp(app.browser, app.server.url, 'welcome');
    try {
      const finished = await canvasPixels(page);
      // A darker floor, traced with 48 random rays a sample: a render far from done when the error comes.
      // Typed, so that picking maps the image's blocks through the edits: 48 random rays a
      // sample, a render far from done when the error comes.
      await cursorToLine(page, lineOf('highdef'));
      await page.keyboard.type(' 48');
      await page.waitForSelector('#render-status[data-ms-first-pass][data-state="rendering"]', { state: 'attached' });
      await page.waitForSelector('#render-status:not([data-pass="32"])', { state: 'attached' });
      // The error on the same line, at once: `highdef 1 48x`.
      await page.keyboard.type('x');
      await page.waitForSelector('#render-status[data-refused="errors"]', { state: 'attached' });
      await frames(page);
      expect(differingBytes(await canvasPixels(page), finished)).toBe(0);
      expect(await page.textContent('#render-status .status-headline')).toContain('not rendered');
      // Picking goes on matching the image: the red ball is still where it was.
      const red = centreOf(await welcome(), RED_BALL);
      await clickPixel(page, red.x, red.y);
      await page.waitForSelector(`#render-status[data-picked-line="${lineOf('# red ball')}"]`, { state: 'attached' });
    } finally {
      await page.context().close();
    }
  });
});

describe('7: a typed `}` steps over the auto-inserted one', () => {
  it('item, {, Enter, a key, Enter and } leave one closing brace', async () => {
    const page = await openApp(app.browser, app.server.url, 'welcome');
    try {
      await page.locator('.cm-content').click();
      await page.keyboard.press('ControlOrMeta+End');
      await page.keyboard.press('Enter');
      // Escape closes any completion offered, so that Enter is a line break, not a choice.
      await page.keyboard.type('item {');
      await page.keyboard.press('Escape');
      await page.keyboard.press('Enter');
      await page.keyboard.type('type sphere');
      await page.keyboard.press('Escape');
      await page.keyboard.press('Enter');
      await page.keyboard.type('radius 5');
      await page.keyboard.press('Escape');
      await page.keyboard.press('Enter');
      await page.keyboard.type('}');
      await frames(page);
      const text = await visibleEditorText(page);
      const added = text.slice(text.lastIndexOf('item {'));
      expect(added.replace(/[ \t]+/g, ' ')).toMatch(/^item \{\n ?type sphere\n ?radius 5\n\}$/);
      const revision = await editorRevision(page);
      await page.waitForSelector(`#editor[data-lint-revision="${revision}"]`, { state: 'attached' });
      const diagnostics = JSON.parse((await page.$eval('#editor', (element) => (element as HTMLElement).dataset.diagnostics)) ?? '[]');
      expect(diagnostics).toEqual([]);
    } finally {
      await page.context().close();
    }
  });
});

describe('8: messages that say what went wrong', () => {
  it('a colour with `#` and a misspelt key are explained in the problems list', async () => {
    const page = await openApp(app.browser, app.server.url, 'welcome');
    try {
      await setEditorText(page, welcomeText.replace('color   E0322C', 'color   #E0322C').replace('radius  25', 'radis  25'));
      const problems = page.locator('#problems');
      await expect.poll(() => problems.textContent(), { timeout: 20_000 }).toContain('`#` starts a comment: write colours without it');
      expect(await problems.textContent()).toContain('did you mean "radius"?');
      expect(await problems.textContent()).not.toContain('got nothing');
    } finally {
      await page.context().close();
    }
  });
});

/** welcome.rt at 2880 × 2160 with 16 random rays a sample: an estimate well over the 10 s the page announces. */
const slowWelcome = welcomeText.replace(/width\s+480/, 'width 2880').replace(/height\s+360/, 'height 2160').replace(/highdef\s+1/, 'highdef 1 16');

describe('9: the long-render notice lasts as long as its render', () => {
  it('goes when the render is stopped, and when another scene is opened', async () => {
    const page = await openApp(app.browser, app.server.url, 'welcome');
    try {
      const notice = page.locator('#messages .message.notice', { hasText: 'This render will take about' });
      // First a render of welcome at its size with 16 random rays a sample: the estimate of the
      // large one after it is then at least 36 times that render's time, whatever the machine's load.
      await setEditorText(page, welcomeText.replace(/highdef\s+1/, 'highdef 1 16'));
      await page.waitForSelector(`#render-status[data-revision="${await editorRevision(page)}"][data-state="done"]`, { state: 'attached', timeout: 60_000 });
      await setEditorText(page, slowWelcome);
      await notice.waitFor({ timeout: 20_000 });
      await page.getByRole('button', { name: 'Stop', exact: true }).click();
      await waitForState(page, 'stopped');
      expect(await notice.count()).toBe(0);
      await page.getByRole('button', { name: 'Ray Trace', exact: true }).click();
      await notice.waitFor({ timeout: 20_000 });
      await page.locator('.scene-card[href="#ambient"]').click();
      await page.waitForSelector('#render-status[data-trigger="open"][data-state="done"]', { state: 'attached' });
      expect(await notice.count()).toBe(0);
    } finally {
      await page.context().close();
    }
  });
});

describe('10: problems and notices do not resize the image', () => {
  for (const width of [800, 1900]) {
    it(`at ${width} px wide, one problem, a full list and none leave the image as it was`, async () => {
      const page = await openApp(app.browser, app.server.url, 'welcome', { width, height: width === 800 ? 700 : 1000 });
      try {
        const box = async () => {
          await frames(page);
          return page.$eval('canvas#render', (element) => {
            const r = element.getBoundingClientRect();
            return [r.left, r.top, r.width, r.height].map((v) => Math.round(v));
          });
        };
        const before = await box();
        const revisionShown = async () => {
          const revision = await editorRevision(page);
          await page.waitForSelector(`#editor[data-lint-revision="${revision}"]`, { state: 'attached' });
        };
        await setEditorText(page, welcomeText.replace('radius  40', 'radius  x'));
        await revisionShown();
        expect(await page.locator('#problems .problem').count()).toBe(1);
        expect(await box()).toEqual(before);
        await setEditorText(page, welcomeText.replace(/radius\s+\d+/g, 'radius x').replace(/coords\s+[-\d]+ [-\d]+ [-\d]+/g, 'coords 1'));
        await revisionShown();
        expect(await page.locator('#problems .problem').count()).toBeGreaterThan(8);
        expect(await box()).toEqual(before);
        await page.evaluate(() => (location.hash = 'url=/no-such-scene.rt'));
        await page.locator('#messages .message').first().waitFor();
        expect(await box()).toEqual(before);
        await setEditorText(page, welcomeText);
        await revisionShown();
        expect(await box()).toEqual(before);
      } finally {
        await page.context().close();
      }
    });
  }
});

describe('11: Live turned back on renders the edits made while it was off', () => {
  it('renders the text typed while Live was off', async () => {
    const page = await openApp(app.browser, app.server.url, 'welcome');
    try {
      await page.getByRole('checkbox', { name: 'Live' }).uncheck();
      const rendered = (await status(page)).revision;
      await setEditorText(page, welcomeText.replace('F2F2F2', '808080'));
      const revision = await editorRevision(page);
      await page.waitForTimeout(300);
      expect((await status(page)).revision).toBe(rendered);
      await page.getByRole('checkbox', { name: 'Live' }).check();
      await page.waitForSelector(`#render-status[data-revision="${revision}"][data-state="done"]`, { state: 'attached', timeout: 20_000 });
      expect((await status(page)).trigger).toBe('edit');
    } finally {
      await page.context().close();
    }
  });
});

describe('12: the gallery scenes open with no warning', () => {
  it('pokeballs shows no problem and its status counts no warning', async () => {
    const page = await openApp(app.browser, app.server.url, 'pokeballs');
    try {
      expect(await page.$eval('#problems', (element) => (element as HTMLElement).hidden)).toBe(true);
      expect(await page.textContent('#render-status .status-headline')).not.toContain('warning');
    } finally {
      await page.context().close();
    }
  });
});

describe('13: a phone’s width', () => {
  /** Every control of the toolbar is on screen and can be clicked; the page does not scroll sideways; the image fits. */
  async function expectReachable(page: Page): Promise<void> {
    await frames(page);
    const { scrollWidth, innerWidth, scrollY } = await page.evaluate(() => ({ scrollWidth: document.documentElement.scrollWidth, innerWidth: window.innerWidth, scrollY: window.scrollY }));
    // The page opens at its top (the toolbar and the image), not scrolled to the editor or the gallery.
    expect(scrollY).toBe(0);
    expect(scrollWidth).toBeLessThanOrEqual(innerWidth);
    const controls = page.locator('header.topbar .actions > button, header.topbar .actions > label');
    const count = await controls.count();
    for (let i = 0; i < count; i++) {
      const control = controls.nth(i);
      const box = (await control.boundingBox())!;
      const name = (await control.textContent()) ?? '';
      expect(box.x, name).toBeGreaterThanOrEqual(0);
      expect(box.x + box.width, name).toBeLessThanOrEqual(innerWidth);
      expect(box.y + box.height, name).toBeLessThanOrEqual(await page.evaluate(() => window.innerHeight));
      // Nothing lies over it: a tap at its centre reaches it (disabled buttons included).
      const reached = await control.evaluate((element, [x, y]) => {
        const hit = document.elementFromPoint(x, y);
        return hit !== null && (hit === element || element.contains(hit));
      }, [box.x + box.width / 2, box.y + box.height / 2] as const);
      expect(reached, name).toBe(true);
    }
    const canvas = (await page.locator('canvas#render').boundingBox())!;
    expect(canvas.x).toBeGreaterThanOrEqual(0);
    expect(canvas.x + canvas.width).toBeLessThanOrEqual(innerWidth);
    expect(canvas.width).toBeGreaterThan(innerWidth * 0.8);
  }

  it('at 390 × 844 every control of the real toolbar is reachable and the image fits', async () => {
    const page = await openApp(app.browser, app.server.url, 'welcome', { width: 390, height: 844 });
    try {
      // The toolbar as shipped, New, My scenes and Export… included (issue 20): twelve controls in all.
      const names = await page.locator('header.topbar .actions > button, header.topbar .actions > label').allTextContents();
      expect(names.map((name) => name.trim())).toEqual(['New', 'My scenes', 'Ray Trace', 'Stop', 'Save PNG', 'Export…', 'Revert', 'Live', 'Share', 'Open', 'Download', 'Reference']);
      await expectReachable(page);
    } finally {
      await page.context().close();
    }
  });

  it('at 600 px the page does not scroll sideways either', async () => {
    const page = await openApp(app.browser, app.server.url, 'welcome', { width: 600, height: 800 });
    try {
      await expectReachable(page);
    } finally {
      await page.context().close();
    }
  });
});

describe('14: Share says when its link is too long for most places', () => {
  it('a scene whose link passes 8,000 characters says how long it is and offers Download', async () => {
    const page = await openApp(app.browser, app.server.url, 'welcome');
    try {
      await page.getByRole('checkbox', { name: 'Live' }).uncheck();
      // Spheres at scattered places: text that deflates poorly, as a generated scene's does.
      let seed = 7;
      const next = () => (seed = (seed * 16807) % 2147483647) % 1000;
      const spheres = Array.from({ length: 1500 }, () => `item\n{\n  type sphere\n  coords ${next()} ${next() - 500} ${next() - 500}\n  radius ${1 + (next() % 9)}\n}\n`).join('');
      // Pasted: Playwright's typed insertText grows with the square of the text's lines.
      await page.locator('.cm-content').click();
      await page.keyboard.press('ControlOrMeta+a');
      await page.locator('.cm-content').evaluate((content, pasted) => {
        const data = new DataTransfer();
        data.setData('text/plain', pasted);
        content.dispatchEvent(new ClipboardEvent('paste', { clipboardData: data, bubbles: true, cancelable: true }));
      }, welcomeText + spheres);
      await page.getByRole('button', { name: 'Share', exact: true }).click();
      const message = page.locator('#messages .message.notice', { hasText: 'characters long' });
      await message.waitFor();
      const length = await page.evaluate(() => location.href.length);
      expect(length).toBeGreaterThan(8000);
      expect(await message.textContent()).toContain(`It is ${length.toLocaleString('en')} characters long`);
      const download = page.waitForEvent('download');
      await message.getByRole('button', { name: 'Download', exact: true }).click();
      expect((await download).suggestedFilename()).toBe('welcome.rt');
    } finally {
      await page.context().close();
    }
  });

  it('a short scene’s link says nothing of its length', async () => {
    const page = await openApp(app.browser, app.server.url, 'welcome');
    try {
      await page.getByRole('button', { name: 'Share', exact: true }).click();
      const message = page.locator('#messages .message.notice', { hasText: 'A link holding this scene' });
      await message.waitFor();
      expect(await message.textContent()).not.toContain('characters long');
    } finally {
      await page.context().close();
    }
  });
});
