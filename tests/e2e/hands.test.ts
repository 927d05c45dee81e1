/**
 * By hand on the image: a drag orbits the camera, Shift-drag and the middle button pan, the wheel
 * dollies, touch orbits and pinches, Alt-drag moves an item. Each gesture rewrites only the
 * `eye` block's `coords`/`rot` (or the item's `coords`) as one undoable edit, the text then
 * renders the image the gesture showed (the CLI's image of the rewritten text), and
 * `#render-status` carries `data-drag` while the gesture runs.
 */

import { readFileSync } from 'node:fs';
import type { CDPSession, Page } from 'playwright';
import { describe, expect, it } from 'vitest';
import { loadSceneText } from '../../src/node/load-scene.ts';
import { renderWithWorkers } from '../../src/node/render-file.ts';
import { parse, pickMapOf } from '../../src/scene-lang/index.ts';
import { cameraOf } from '../../src/app/scene-text-edit.ts';
import { probeItem } from '../../src/tracer/index.ts';
import { canvasPixels, differingBytes, openApp } from '../../scripts/support/app-page.ts';
import { sceneFile } from './support/cli-reference.ts';
import { servedApp } from './support/served-app.ts';

const app = servedApp();
const welcomeText = readFileSync(sceneFile('welcome'), 'utf8');

/** The editor's whole text, from CodeMirror's view (the DOM holds only the lines in view). */
function editorText(page: Page): Promise<string> {
  return page.evaluate(() => {
    // CodeMirror's EditorView.findFromDOM: the content element's tile knows its root view.
    const content = document.querySelector('.cm-content') as unknown as { cmTile?: { root?: { view: { state: { doc: { toString(): string } } } } } };
    return content.cmTile!.root!.view.state.doc.toString();
  });
}

/** The client position of image pixel (x, y) of the canvas. */
async function clientOf(page: Page, x: number, y: number): Promise<{ x: number; y: number }> {
  const r = await page.$eval('canvas#render', (element) => {
    const canvas = element as HTMLCanvasElement;
    const rect = canvas.getBoundingClientRect();
    return { left: rect.left, top: rect.top, sx: rect.width / canvas.width, sy: rect.height / canvas.height };
  });
  return { x: r.left + x * r.sx, y: r.top + y * r.sy };
}

/** Whether `#render-status` carries data-drag now. */
const dragging = (page: Page) => page.$eval('#render-status', (element) => (element as HTMLElement).dataset.drag ?? null);

/** Text with everything but the eye block's coords and rot values: what a camera gesture must keep. */
const withoutEyeValues = (text: string) => text.replace(/^(eye\s*\{[^}]*?coords\s+)[^\n#]*?(\s*(#[^\n]*)?\n[^}]*?rot\s+)[^\n#]*?(\s*(#[^\n]*)?\n)/m, '$1…$2…$4');

/** Waits for the render of the editor's current text to finish. */
async function settled(page: Page): Promise<void> {
  await page.waitForFunction(() => {
    const status = document.querySelector('#render-status') as HTMLElement;
    const editor = document.querySelector('#editor') as HTMLElement;
    return status.dataset.state === 'done' && status.dataset.revision === editor.dataset.revision && status.dataset.drag === undefined;
  }, undefined, { timeout: 60_000 });
}

/** The CLI's image of `text`, compared with the canvas. */
async function expectCanvasIsRenderOf(page: Page, text: string): Promise<void> {
  const loaded = await loadSceneText(text, sceneFile('welcome'));
  const reference = (await renderWithWorkers(loaded.packed!, 2)).image;
  const shown = await canvasPixels(page);
  expect(differingBytes(shown, reference)).toBe(0);
}

async function undo(page: Page): Promise<void> {
  await page.locator('.cm-content').focus();
  await page.keyboard.press('ControlOrMeta+z');
}

describe('moving the camera by hand', () => {
  it('a drag orbits: eye coords and rot rewritten, one undo, the image is the render of the new text', async () => {
    const page = await openApp(app.browser, app.server.url, 'welcome');
    try {
      const from = await clientOf(page, 240, 200);
      await page.mouse.move(from.x, from.y);
      await page.mouse.down();
      let sawDrag = false;
      for (let i = 1; i <= 10; i++) {
        await page.mouse.move(from.x + i * 8, from.y + i * 3);
        if ((await dragging(page)) === 'orbit') sawDrag = true;
        await page.waitForTimeout(30);
      }
      await page.mouse.up();
      expect(sawDrag).toBe(true);
      await settled(page);
      const text = await editorText(page);
      expect(text).not.toBe(welcomeText);
      // Only the eye's values changed, and the camera moved (orbiting keeps its distance to the pivot).
      expect(withoutEyeValues(text)).toBe(withoutEyeValues(welcomeText));
      const before = cameraOf(parse(welcomeText).ast), after = cameraOf(parse(text).ast);
      expect(after.position).not.toEqual(before.position);
      expect(after.rotDegrees).not.toEqual(before.rotDegrees);
      await expectCanvasIsRenderOf(page, text);
      // The click that ended the drag picked nothing.
      expect(await page.$eval('#render-status', (e) => (e as HTMLElement).dataset.pickedLine ?? null)).toBe(null);
      await undo(page);
      expect(await editorText(page)).toBe(welcomeText);
    } finally {
      await page.context().close();
    }
  });

  it('with Live off, a drag still renders its steps (a gesture asks to see the view)', async () => {
    const page = await openApp(app.browser, app.server.url, 'welcome');
    try {
      await page.getByRole('checkbox', { name: 'Live' }).uncheck();
      const opened = await canvasPixels(page);
      const openedRevision = await page.$eval('#render-status', (e) => Number((e as HTMLElement).dataset.revision));
      const from = await clientOf(page, 240, 200);
      await page.mouse.move(from.x, from.y);
      await page.mouse.down();
      for (let i = 1; i <= 10; i++) {
        await page.mouse.move(from.x + i * 8, from.y + i * 3);
        await page.waitForTimeout(30);
      }
      // Still dragging: a step of the gesture has been rendered, though Live is off.
      await page.waitForFunction((revision) => {
        const status = (document.querySelector('#render-status') as HTMLElement).dataset;
        return status.trigger === 'edit' && Number(status.revision) > revision && status.state === 'done';
      }, openedRevision, { timeout: 20_000 });
      expect(await dragging(page)).toBe('orbit');
      expect(differingBytes(opened, await canvasPixels(page))).toBeGreaterThan(0);
      await page.mouse.up();
      expect(await editorText(page)).not.toBe(welcomeText);
    } finally {
      await page.context().close();
    }
  });

  it('Shift-drag and the middle button pan; the wheel dollies; each one undo step', async () => {
    const page = await openApp(app.browser, app.server.url, 'welcome');
    try {
      const from = await clientOf(page, 240, 180);
      const before = cameraOf(parse(welcomeText).ast);
      // Shift-drag right by 40 px.
      await page.keyboard.down('Shift');
      await page.mouse.move(from.x, from.y);
      await page.mouse.down();
      for (let i = 1; i <= 5; i++) await page.mouse.move(from.x + i * 8, from.y);
      await page.mouse.up();
      await page.keyboard.up('Shift');
      await settled(page);
      const panned = cameraOf(parse(await editorText(page)).ast);
      expect(panned.rotDegrees).toEqual(before.rotDegrees);
      // Dragging right moves the eye to its left (+y for this eye).
      expect(panned.position[1]).toBeGreaterThan(before.position[1]);
      await expectCanvasIsRenderOf(page, await editorText(page));

      // The middle button, down by 30 px: the eye moves up.
      await page.mouse.move(from.x, from.y);
      await page.mouse.down({ button: 'middle' });
      for (let i = 1; i <= 5; i++) await page.mouse.move(from.x, from.y + i * 6);
      await page.mouse.up({ button: 'middle' });
      await settled(page);
      const raised = cameraOf(parse(await editorText(page)).ast);
      expect(raised.position[2]).toBeGreaterThan(panned.position[2]);

      // The wheel, towards the screen: nearer along the line of sight.
      await page.mouse.move(from.x, from.y);
      for (let i = 0; i < 3; i++) await page.mouse.wheel(0, -100);
      await settled(page);
      const nearer = cameraOf(parse(await editorText(page)).ast);
      expect(nearer.position[0]).toBeGreaterThan(raised.position[0]);
      expect(nearer.rotDegrees).toEqual(before.rotDegrees);
      await expectCanvasIsRenderOf(page, await editorText(page));

      // Three gestures, three undo steps, back to the shipped text.
      await undo(page);
      expect(cameraOf(parse(await editorText(page)).ast)).toEqual(raised);
      await undo(page);
      await undo(page);
      expect(await editorText(page)).toBe(welcomeText);
    } finally {
      await page.context().close();
    }
  });
});

/** The mean of the image pixels of welcome.rt that show `item`, found with the tracer in this process. */
async function centreOf(item: number): Promise<{ x: number; y: number }> {
  const packed = (await loadSceneText(welcomeText, sceneFile('welcome'))).packed!;
  let sumX = 0, sumY = 0, count = 0;
  for (let y = 0; y < 360; y += 2) {
    for (let x = 0; x < 480; x += 2) {
      if (probeItem(packed, x, y) !== item) continue;
      sumX += x;
      sumY += y;
      count++;
    }
  }
  return { x: Math.round(sumX / count), y: Math.round(sumY / count) };
}

/** Touches through Chromium's input (CDP), as a touch screen sends them: each finger a point. */
const touchSessions = new WeakMap<Page, CDPSession>();
async function touch(page: Page, type: 'touchStart' | 'touchMove' | 'touchEnd', points: { x: number; y: number }[]): Promise<void> {
  // One session per page: Chromium keeps the touches down per session.
  let session = touchSessions.get(page);
  if (!session) touchSessions.set(page, (session = await page.context().newCDPSession(page)));
  await session.send('Input.dispatchTouchEvent', { type, touchPoints: points.map((p, id) => ({ x: p.x, y: p.y, id })) });
}

describe('touch', () => {
  it('one finger orbits, two fingers pinch (dolly) and pan; each one undo step', async () => {
    const page = await openApp(app.browser, app.server.url, 'welcome');
    try {
      const from = await clientOf(page, 240, 200);
      await touch(page, 'touchStart', [from]);
      for (let i = 1; i <= 6; i++) await touch(page, 'touchMove', [{ x: from.x + i * 10, y: from.y }]);
      await touch(page, 'touchEnd', []);
      await settled(page);
      const orbited = await editorText(page);
      const before = cameraOf(parse(welcomeText).ast);
      const afterOrbit = cameraOf(parse(orbited).ast);
      expect(afterOrbit.rotDegrees[2]).not.toBe(before.rotDegrees[2]);
      expect(withoutEyeValues(orbited)).toBe(withoutEyeValues(welcomeText));
      await expectCanvasIsRenderOf(page, orbited);

      // Two fingers spread apart: nearer.
      const a = await clientOf(page, 200, 180), b = await clientOf(page, 280, 180);
      await touch(page, 'touchStart', [a, b]);
      for (let i = 1; i <= 6; i++) await touch(page, 'touchMove', [{ x: a.x - i * 6, y: a.y }, { x: b.x + i * 6, y: b.y }]);
      await touch(page, 'touchEnd', []);
      await settled(page);
      const pinched = cameraOf(parse(await editorText(page)).ast);
      const forward = (c: typeof pinched, d: typeof pinched) => Math.hypot(...c.position.map((v, i) => v - d.position[i]));
      expect(forward(pinched, afterOrbit)).toBeGreaterThan(1);
      expect(pinched.rotDegrees).toEqual(afterOrbit.rotDegrees);
      await undo(page);
      expect(await editorText(page)).toBe(orbited);
      await undo(page);
      expect(await editorText(page)).toBe(welcomeText);
    } finally {
      await page.context().close();
    }
  });
});

describe('moving an item by hand', () => {
  it('Alt-drag on the red ball moves it in the plane facing the eye: only its coords change', async () => {
    const page = await openApp(app.browser, app.server.url, 'welcome');
    try {
      const centre = await centreOf(1);
      const from = await clientOf(page, centre.x, centre.y);
      await page.keyboard.down('Alt');
      await page.mouse.move(from.x, from.y);
      await page.mouse.down();
      for (let i = 1; i <= 5; i++) await page.mouse.move(from.x + i * 8, from.y);
      expect(await dragging(page)).toBe('move');
      await page.mouse.up();
      await page.keyboard.up('Alt');
      await settled(page);
      const text = await editorText(page);
      const redBall = /(# red ball, left\n\{\n  type    sphere\n  coords  )([^\n]*)\n/;
      expect(text.replace(redBall, '$1…\n')).toBe(welcomeText.replace(redBall, '$1…\n'));
      const [x, y, z] = redBall.exec(text)![2].split(' ').map(Number);
      // Dragged right: towards −y for this eye (it looks along +x), at the same height and depth.
      expect(y).toBeLessThan(90);
      expect(Math.abs(x - 40)).toBeLessThan(Math.abs(y - 90));
      expect(Math.abs(z)).toBeLessThan(Math.abs(y - 90));
      await expectCanvasIsRenderOf(page, text);
      await undo(page);
      expect(await editorText(page)).toBe(welcomeText);
    } finally {
      await page.context().close();
    }
  });
});

describe('moving a group copy by hand', () => {
  it('Alt-drag on a pokeball moves its group block: only that group’s coords change', async () => {
    const text = readFileSync(sceneFile('pokeballs'), 'utf8');
    const loaded = await loadSceneText(text, sceneFile('pokeballs'));
    const map = pickMapOf(loaded.scene!, parse(text).ast);
    // The first group block ("front left"): a pixel near the middle of what it drew.
    const groupBlock = parse(text).ast.blocks.findIndex((b) => b.name === 'group');
    const { width, height } = loaded.scene!;
    const hits: { x: number; y: number }[] = [];
    for (let y = 0; y < height; y += 3) for (let x = 0; x < width; x += 3) {
      const item = probeItem(loaded.packed!, x, y);
      if (item >= 0 && map.groupBlock[item] === groupBlock) hits.push({ x, y });
    }
    const pixel = hits[Math.floor(hits.length / 2)];
    const page = await openApp(app.browser, app.server.url, 'pokeballs');
    try {
      const from = await clientOf(page, pixel.x, pixel.y);
      await page.keyboard.down('Alt');
      await page.mouse.move(from.x, from.y);
      await page.mouse.down();
      for (let i = 1; i <= 5; i++) await page.mouse.move(from.x, from.y - i * 6);
      await page.mouse.up();
      await page.keyboard.up('Alt');
      await settled(page);
      const edited = await editorText(page);
      const frontLeft = /(# front left, turned to look at the eye\n\{\n  id      1\n  coords  )([^\n]*)\n/;
      expect(edited.replace(frontLeft, '$1…\n')).toBe(text.replace(frontLeft, '$1…\n'));
      const [, y, z] = frontLeft.exec(edited)![2].split(' ').map(Number);
      // Dragged up: the group rises (and stays at y 60 within rounding: the eye looks along +x).
      expect(z).toBeGreaterThan(5);
      expect(Math.abs(y - 60)).toBeLessThan(z / 5);
      const reference = (await renderWithWorkers((await loadSceneText(edited, sceneFile('pokeballs'))).packed!, 2)).image;
      expect(differingBytes(await canvasPixels(page), reference)).toBe(0);
    } finally {
      await page.context().close();
    }
  });
});

describe('orbiting a picked item', () => {
  it('after a click picks the red ball, a drag turns about its centre: the eye keeps its distance to (40, 90, 0)', async () => {
    const page = await openApp(app.browser, app.server.url, 'welcome');
    try {
      const centre = await centreOf(1);
      const at = await clientOf(page, centre.x + 0.5, centre.y + 0.5);
      await page.mouse.click(at.x, at.y);
      await page.waitForSelector('#render-status[data-picked-line]', { state: 'attached' });
      const from = await clientOf(page, 100, 300);
      await page.mouse.move(from.x, from.y);
      await page.mouse.down();
      for (let i = 1; i <= 6; i++) await page.mouse.move(from.x + i * 10, from.y - i * 4);
      await page.mouse.up();
      await settled(page);
      const distance = (c: { position: readonly number[] }) => Math.hypot(c.position[0] - 40, c.position[1] - 90, c.position[2]);
      const before = cameraOf(parse(welcomeText).ast), after = cameraOf(parse(await editorText(page)).ast);
      expect(after.position).not.toEqual(before.position);
      expect(Math.abs(distance(after) - distance(before))).toBeLessThan(0.02);
      await expectCanvasIsRenderOf(page, await editorText(page));
    } finally {
      await page.context().close();
    }
  });
});
