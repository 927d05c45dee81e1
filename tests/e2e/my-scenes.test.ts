/**
 * The user's own scenes: **New** starts one from the template; the **My scenes** list keeps them
 * in IndexedDB with rename, duplicate and delete (undone from its notice); opened files, shared
 * links and "Duplicate this scene" land there, named as the user's own; every stored scene
 * survives a reload (a new page of the same browser context); a tab whose edits storage refused
 * asks before it closes. Defects 3 and 5 of issue 20 each have a test that failed before the fix.
 */

import { readFileSync } from 'node:fs';
import type { BrowserContext, Page } from 'playwright';
import { describe, expect, it } from 'vitest';
import { sceneFile } from './support/cli-reference.ts';
import { canvasPixels, differingBytes, openApp, setEditorText, waitForState } from '../../scripts/support/app-page.ts';
import { NEW_SCENE_TEMPLATE } from '../../src/app/scene-template.ts';
import { servedApp } from './support/served-app.ts';

const app = servedApp();

const welcome = readFileSync(sceneFile('welcome'), 'utf8');

interface Stored {
  id: string;
  name: string;
  text: string;
  origin: string;
}

/** The scenes in the page's IndexedDB, read straight from the database (not through the page's code). */
function storedScenes(page: Page): Promise<Stored[]> {
  return page.evaluate(
    () =>
      new Promise<Stored[]>((resolve, reject) => {
        const request = indexedDB.open('rt-studio');
        request.onerror = () => reject(request.error);
        request.onsuccess = () => {
          const database = request.result;
          if (!database.objectStoreNames.contains('scenes')) {
            database.close();
            resolve([]);
            return;
          }
          const all = database.transaction('scenes').objectStore('scenes').getAll();
          all.onsuccess = () => {
            database.close();
            resolve((all.result as Stored[]).map(({ id, name, text, origin }) => ({ id, name, text, origin })));
          };
          all.onerror = () => reject(all.error);
        };
      }),
  );
}

/** Waits until the stored scenes satisfy `check`, and returns them. */
async function storedWhen(page: Page, check: (scenes: Stored[]) => boolean): Promise<Stored[]> {
  let scenes: Stored[] = [];
  await expect.poll(async () => check((scenes = await storedScenes(page))), { timeout: 10_000 }).toBe(true);
  return scenes;
}

/** The whole text the editor holds, through Download (the editor renders only the lines in view). */
async function editorText(page: Page): Promise<string> {
  const download = page.waitForEvent('download');
  await page.getByRole('button', { name: 'Download', exact: true }).click();
  return readFileSync((await (await download).path())!, 'utf8');
}

/** A new page of the same context (same storage) at `fragment`, after its first render. */
async function reopened(context: BrowserContext, url: string): Promise<Page> {
  const page = await context.newPage();
  page.on('pageerror', (error) => console.error(`page error: ${error.message}`));
  await page.goto(url);
  await waitForState(page, 'done');
  return page;
}

const myScenesButton = (page: Page) => page.getByRole('button', { name: 'My scenes', exact: true });
const itemNames = (page: Page) => page.locator('#my-scenes .my-scene').evaluateAll((items) => items.map((item) => (item as HTMLElement).dataset.name));

/** Types `text` at the end of the editor's text. */
async function typeAtEnd(page: Page, text: string): Promise<void> {
  await page.locator('.cm-content').click();
  await page.keyboard.press('ControlOrMeta+End');
  await page.keyboard.type(text);
}

/** Waits for the render of the editor's newest text to be done. */
async function renderedNewest(page: Page): Promise<void> {
  await page.waitForFunction(() => {
    const editor = document.querySelector<HTMLElement>('#editor')!.dataset;
    const status = document.querySelector<HTMLElement>('#render-status')!.dataset;
    return status.revision === editor.revision && status.state === 'done';
  });
}

describe('New', () => {
  it('starts an own scene from the template, which renders, and it and its edits survive a reload', async () => {
    const page = await openApp(app.browser, app.server.url, 'welcome');
    await page.getByRole('button', { name: 'New', exact: true }).click();
    await page.waitForFunction(() => location.hash.startsWith('#my='));
    await renderedNewest(page);
    expect(await editorText(page)).toBe(NEW_SCENE_TEMPLATE);
    expect(await page.locator('#scene-name').textContent()).toBe('untitled.rt');
    expect(await page.locator('#own-badge').isVisible()).toBe(true);
    expect(await page.locator('.scene-card.selected').count()).toBe(0);
    expect(await page.locator('#my-scenes .my-scene.selected').count()).toBe(1);
    // The template draws something: the render is not one flat colour.
    const image = await canvasPixels(page);
    expect(new Set(Array.from({ length: 200 }, (_, i) => image.data[(i * 997 * 4) % image.data.length])).size).toBeGreaterThan(10);
    await typeAtEnd(page, '\n# my first edit\n');
    const link = page.url();
    await storedWhen(page, (scenes) => scenes.length === 1 && scenes[0].text.includes('# my first edit') && scenes[0].origin === 'new');
    // A new page of the same browser: the list holds the scene, and its link opens it with the edit.
    const again = await reopened(page.context(), `${app.server.url}#welcome`);
    await myScenesButton(again).click();
    expect(await itemNames(again)).toEqual(['untitled']);
    await again.getByRole('button', { name: 'untitled.rt', exact: true }).click();
    await again.waitForFunction(() => document.querySelector('#scene-name')?.textContent === 'untitled.rt');
    expect(await editorText(again)).toContain('# my first edit');
    expect(again.url()).toBe(link);
    await page.context().close();
  });

  it('keeps edits typed just before a reload (the draft is written as the page goes, then stored)', async () => {
    const page = await openApp(app.browser, app.server.url, 'welcome');
    await page.getByRole('button', { name: 'New', exact: true }).click();
    await page.waitForFunction(() => location.hash.startsWith('#my='));
    await typeAtEnd(page, '\n# typed, then reloaded at once\n');
    await page.reload();
    await waitForState(page, 'done');
    expect(await editorText(page)).toContain('# typed, then reloaded at once');
    await storedWhen(page, (scenes) => scenes.length === 1 && scenes[0].text.includes('# typed, then reloaded at once'));
    await page.context().close();
  });
});

describe('the My scenes list', () => {
  it('renames, duplicates and deletes (with Undo), and what it holds survives a reload', async () => {
    const page = await openApp(app.browser, app.server.url, 'welcome');
    await page.getByRole('button', { name: 'New', exact: true }).click();
    await page.waitForFunction(() => location.hash.startsWith('#my='));
    await storedWhen(page, (scenes) => scenes.length === 1);
    // Rename: the name becomes a field; Enter keeps it; the label follows.
    await page.getByRole('button', { name: 'Rename untitled.rt', exact: true }).click();
    const field = page.getByRole('textbox', { name: 'New name for untitled.rt' });
    await field.fill('  my <b>ball</b>.rt ');
    await field.press('Enter');
    expect(await itemNames(page)).toEqual(['my <b>ball</b>']);
    expect(await page.locator('#scene-name').textContent()).toBe('my <b>ball</b>.rt');
    expect(await page.locator('#my-scenes b').count()).toBe(0); // a name is text, never markup
    // Escape drops a rename.
    await page.getByRole('button', { name: 'Rename my <b>ball</b>.rt', exact: true }).click();
    await page.getByRole('textbox', { name: 'New name for my <b>ball</b>.rt' }).press('Escape');
    expect(await itemNames(page)).toEqual(['my <b>ball</b>']);
    // Duplicate: a copy with the text as edited, opened.
    await typeAtEnd(page, '\n# edited before the copy\n');
    await page.getByRole('button', { name: 'Duplicate my <b>ball</b>.rt', exact: true }).click();
    await page.waitForFunction(() => document.querySelector('#scene-name')?.textContent === 'my <b>ball</b> copy.rt');
    expect(await editorText(page)).toContain('# edited before the copy');
    expect(await itemNames(page)).toEqual(['my <b>ball</b>', 'my <b>ball</b> copy']);
    await storedWhen(page, (scenes) => scenes.length === 2 && scenes.every((scene) => scene.text.includes('# edited before the copy')));
    // Delete the open one: the page shows the default scene, and the notice's Undo brings it back.
    await page.getByRole('button', { name: 'Delete my <b>ball</b> copy.rt', exact: true }).click();
    await page.waitForFunction(() => document.querySelector('#scene-name')?.textContent === 'welcome.rt');
    expect(page.url()).toBe(`${app.server.url}#welcome`);
    expect(await itemNames(page)).toEqual(['my <b>ball</b>']);
    await storedWhen(page, (scenes) => scenes.length === 1);
    const notice = page.locator('#messages .message', { hasText: 'was deleted from My scenes' });
    await notice.getByRole('button', { name: 'Undo', exact: true }).click();
    await page.waitForFunction(() => document.querySelector('#scene-name')?.textContent === 'my <b>ball</b> copy.rt');
    expect(await itemNames(page)).toEqual(['my <b>ball</b>', 'my <b>ball</b> copy']);
    await storedWhen(page, (scenes) => scenes.length === 2);
    // Delete for good, and check a new page of the same browser.
    await page.getByRole('button', { name: 'Delete my <b>ball</b>.rt', exact: true }).click();
    await storedWhen(page, (scenes) => scenes.length === 1 && scenes[0].name === 'my <b>ball</b> copy');
    const again = await reopened(page.context(), `${app.server.url}#welcome`);
    await myScenesButton(again).click();
    expect(await myScenesButton(again).getAttribute('aria-expanded')).toBe('true');
    expect(await itemNames(again)).toEqual(['my <b>ball</b> copy']);
    await page.context().close();
  });

  it('"Duplicate this scene" copies a gallery scene, with its edits, as an own scene that does not pass for it', async () => {
    const page = await openApp(app.browser, app.server.url, 'welcome');
    await setEditorText(page, welcome.replace('E0322C', '20A0E0'));
    await myScenesButton(page).click();
    await page.getByRole('button', { name: 'Duplicate this scene', exact: true }).click();
    await page.waitForFunction(() => document.querySelector('#scene-name')?.textContent === 'welcome copy.rt');
    expect(await page.locator('#own-badge').isVisible()).toBe(true);
    expect(await page.title()).toBe('welcome copy.rt (my scene) · rt studio');
    expect(await editorText(page)).toContain('20A0E0');
    const [copy] = await storedWhen(page, (scenes) => scenes.length === 1);
    expect(copy).toMatchObject({ name: 'welcome copy', origin: 'copy:welcome' });
    // The gallery's welcome keeps its own draft, untouched by the copy.
    await page.locator('.scene-card[data-scene="welcome"]').click();
    await page.waitForFunction(() => document.querySelector('#scene-name')?.textContent === 'welcome.rt');
    expect(await page.locator('#own-badge').isVisible()).toBe(false);
    expect(await page.locator('.scene-card[data-scene="welcome"].selected').count()).toBe(1);
    await page.context().close();
  });
});

describe('defect 3: an opened file', () => {
  it('is the user’s own scene, saved, never passing for the gallery scene of its name; its card opens the gallery scene', async () => {
    const page = await openApp(app.browser, app.server.url, 'welcome');
    const shownRevision = await page.$eval('#editor', (editor) => (editor as HTMLElement).dataset.revision);
    const chooser = page.waitForEvent('filechooser');
    await page.getByRole('button', { name: 'Open', exact: true }).click();
    await (await chooser).setFiles({ name: 'welcome.rt', mimeType: 'text/plain', buffer: Buffer.from(welcome) });
    await page.waitForFunction((shown) => (document.querySelector('#editor') as HTMLElement).dataset.revision !== shown, shownRevision);
    await renderedNewest(page);
    expect(await page.locator('#scene-name').textContent()).toBe('welcome.rt');
    // Named as the user's own: the badge, the title, its item in My scenes selected, no card selected.
    expect(await page.locator('#own-badge').isVisible()).toBe(true);
    expect(await page.title()).toBe('welcome.rt (my scene) · rt studio');
    expect(await page.locator('.scene-card.selected').count()).toBe(0);
    expect(await page.locator('#my-scenes .my-scene.selected').getAttribute('data-name')).toBe('welcome');
    await setEditorText(page, welcome.replace('E0322C', '30C030'));
    await renderedNewest(page);
    const mine = page.url();
    // The gallery card of the same name opens the gallery scene.
    await page.locator('.scene-card[data-scene="welcome"]').click();
    await expect.poll(() => editorText(page), { timeout: 5000 }).toBe(welcome);
    expect(await page.locator('.scene-card[data-scene="welcome"].selected').count()).toBe(1);
    expect(await page.locator('#own-badge').isVisible()).toBe(false);
    // The file's edits are kept: its link, in a new page of the same browser, opens them.
    await storedWhen(page, (scenes) => scenes.length === 1 && scenes[0].text.includes('30C030'));
    const again = await reopened(page.context(), mine);
    expect(await editorText(again)).toBe(welcome.replace('E0322C', '30C030'));
    await page.context().close();
  });
});

describe('defect 5: after Share', () => {
  it('a reload shows the work done since, not the shared snapshot', async () => {
    const context = await app.browser.newContext({ viewport: { width: 1400, height: 860 }, permissions: ['clipboard-read', 'clipboard-write'] });
    const page = await context.newPage();
    await page.goto(`${app.server.url}#welcome`);
    await waitForState(page, 'done');
    await setEditorText(page, welcome.replace('E0322C', '2050E0'));
    await page.getByRole('button', { name: 'Share', exact: true }).click();
    await page.locator('#messages .message', { hasText: 'A link holding this scene' }).waitFor();
    expect(page.url()).toMatch(/#scene=[A-Za-z0-9_-]+$/);
    // Work after the Share, then a reload at once.
    await typeAtEnd(page, '\n# after the share\n');
    await page.reload();
    await waitForState(page, 'done');
    expect(await page.locator('#scene-name').textContent()).toBe('welcome.rt');
    expect(await editorText(page)).toBe(`${welcome.replace('E0322C', '2050E0')}\n# after the share\n`);
    await context.close();
  });

  it('a reload of the link itself, not edited since, reopens the scene it was shared from', async () => {
    const context = await app.browser.newContext({ viewport: { width: 1400, height: 860 }, permissions: ['clipboard-read', 'clipboard-write'] });
    const page = await context.newPage();
    await page.goto(`${app.server.url}#glass`);
    await waitForState(page, 'done');
    await page.getByRole('button', { name: 'Share', exact: true }).click();
    await page.locator('#messages .message', { hasText: 'A link holding this scene' }).waitFor();
    const link = page.url();
    await page.reload();
    await waitForState(page, 'done');
    expect(await page.locator('#scene-name').textContent()).toBe('glass.rt');
    expect(page.url()).toBe(`${app.server.url}#glass`);
    // Elsewhere (another tab has no record of sharing it) the link opens as an own scene, once:
    // following it again opens that scene with its edits, not a second copy.
    const other = await context.newPage();
    await other.goto(link);
    await waitForState(other, 'done');
    expect(await other.locator('#scene-name').textContent()).toBe('shared.rt');
    expect(await other.locator('#own-badge').isVisible()).toBe(true);
    await typeAtEnd(other, '\n# edited copy of the link\n');
    await storedWhen(other, (scenes) => scenes.length === 1 && scenes[0].text.includes('# edited copy of the link'));
    const third = await context.newPage();
    await third.goto(link);
    await waitForState(third, 'done');
    expect(await editorText(third)).toContain('# edited copy of the link');
    expect(await storedScenes(third)).toHaveLength(1);
    await context.close();
  });
});

/** The type of the next dialog `page` opens, once it has been accepted (for a beforeunload: the page closes). */
function answerLeaving(page: Page): Promise<string> {
  return new Promise<string>((resolve, reject) => page.once('dialog', (dialog) => {
    dialog.accept().then(() => resolve(dialog.type()), reject);
  }));
}

describe('two tabs', () => {
  it('an own scene open in both is offered the other tab’s newest text, not the one it opened with, once that tab stored it', async () => {
    const first = await openApp(app.browser, app.server.url, 'welcome');
    await first.getByRole('button', { name: 'New', exact: true }).click();
    await first.waitForFunction(() => location.hash.startsWith('#my='));
    await renderedNewest(first);
    await storedWhen(first, (scenes) => scenes.length === 1);
    const second = await reopened(first.context(), first.url());
    const noDraft = () => !Object.keys(localStorage).some((key) => key.startsWith('rt-studio.draft.my:'));
    // The second tab's text differs from the one it opened with.
    await typeAtEnd(second, '\n# from the second tab\n');
    await storedWhen(second, (scenes) => scenes[0].text.includes('# from the second tab'));
    await second.waitForFunction(noDraft);
    await typeAtEnd(first, '\n# from the first tab\n');
    // Stored in IndexedDB, and the draft then dropped: its removal reaches the second tab too.
    await storedWhen(first, (scenes) => scenes[0].text.includes('# from the first tab'));
    await first.waitForFunction(noDraft);
    const notice = second.locator('#messages .message.notice', { hasText: 'was changed in another tab' });
    await notice.waitFor();
    // Whatever the removal's event did (read the record again, asynchronously) has had time to end.
    await second.waitForTimeout(500);
    expect(await notice.count()).toBe(1);
    await notice.getByRole('button', { name: 'Use the other tab’s text', exact: true }).click();
    expect(await editorText(second)).toBe(await editorText(first));
    expect(await editorText(second)).toContain('# from the first tab');
    await first.context().close();
  });
});

describe('failing storage', () => {
  it('without IndexedDB, own scenes work for the session with one message, and closing the tab asks first', async () => {
    const context = await app.browser.newContext({ viewport: { width: 1400, height: 860 }, acceptDownloads: true });
    await context.addInitScript(() => {
      Object.defineProperty(window, 'indexedDB', { value: undefined, configurable: true });
    });
    const page = await context.newPage();
    await page.goto(`${app.server.url}#welcome`);
    await waitForState(page, 'done');
    await page.getByRole('button', { name: 'New', exact: true }).click();
    await page.locator('#messages .message.error', { hasText: 'My scenes cannot be kept in this browser' }).waitFor();
    await renderedNewest(page);
    expect(await page.locator('#scene-name').textContent()).toBe('untitled.rt');
    expect(await itemNames(page)).toEqual(['untitled']);
    await typeAtEnd(page, '\n# kept in memory only\n');
    expect(await editorText(page)).toContain('# kept in memory only');
    // The question is answered (leave) before anything else closes: a context closed under an
    // open beforeunload dialog can take the browser with it, and the next tests' contexts.
    const asked = answerLeaving(page);
    await Promise.all([page.waitForEvent('close', { timeout: 10_000 }), page.close({ runBeforeUnload: true })]);
    expect(await asked).toBe('beforeunload');
    await context.close();
  });

  it('with localStorage refusing drafts, closing a tab with edits asks first; with edits stored, it does not', async () => {
    const context = await app.browser.newContext({ viewport: { width: 1400, height: 860 } });
    const page = await context.newPage();
    await page.goto(`${app.server.url}#welcome`);
    await waitForState(page, 'done');
    await typeAtEnd(page, '\n# stored\n');
    await page.waitForFunction(() => localStorage.getItem('rt-studio.draft.welcome')?.includes('# stored'));
    const dialogs: string[] = [];
    page.on('dialog', (dialog) => {
      dialogs.push(dialog.type());
      void dialog.dismiss();
    });
    // Stored edits: the tab closes without a question (checked on a second page, below, which does ask).
    const refusing = await context.newPage();
    await refusing.addInitScript(() => {
      Storage.prototype.setItem = () => {
        throw new DOMException('full', 'QuotaExceededError');
      };
    });
    await refusing.goto(`${app.server.url}#glass`);
    await waitForState(refusing, 'done');
    await typeAtEnd(refusing, '\n# refused\n');
    await refusing.locator('#messages .message.error', { hasText: 'storage refused your edits' }).waitFor();
    const asked = answerLeaving(refusing);
    await Promise.all([refusing.waitForEvent('close', { timeout: 10_000 }), refusing.close({ runBeforeUnload: true })]);
    expect(await asked).toBe('beforeunload');
    // It closes (a question, dismissed, would keep it open and fail this wait).
    await Promise.all([page.waitForEvent('close', { timeout: 10_000 }), page.close({ runBeforeUnload: true })]);
    expect(dialogs).toEqual([]);
    await context.close();
  });
});

describe('an image', () => {
  it('of an own scene is the same as of the gallery scene it copies', async () => {
    const page = await openApp(app.browser, app.server.url, 'welcome');
    const gallery = await canvasPixels(page);
    await myScenesButton(page).click();
    await page.getByRole('button', { name: 'Duplicate this scene', exact: true }).click();
    await page.waitForFunction(() => document.querySelector('#scene-name')?.textContent === 'welcome copy.rt');
    await renderedNewest(page);
    expect(differingBytes(gallery, await canvasPixels(page))).toBe(0);
    await page.context().close();
  });
});
