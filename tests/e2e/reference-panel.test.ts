/**
 * The reference beside the editor: **Reference** opens a side panel that stays open while the
 * user types, with a table of contents, a search box that keeps the matching sections and keys,
 * and Insert buttons that put a block's or a key's example at the cursor as one undoable edit; a
 * hover on a key in the editor opens its section.
 */

import { readFileSync } from 'node:fs';
import type { Page } from 'playwright';
import { describe, expect, it } from 'vitest';
import { sceneFile } from './support/cli-reference.ts';
import { openApp, setEditorText } from '../../scripts/support/app-page.ts';
import { blockExample } from '../../src/app/reference-examples.ts';
import { servedApp } from './support/served-app.ts';

const app = servedApp();

const welcome = readFileSync(sceneFile('welcome'), 'utf8');

async function editorText(page: Page): Promise<string> {
  const download = page.waitForEvent('download');
  await page.getByRole('button', { name: 'Download', exact: true }).click();
  return readFileSync((await (await download).path())!, 'utf8');
}

const panel = (page: Page) => page.getByRole('complementary', { name: 'Scene language reference' });

describe('the reference panel', () => {
  it('stays open while typing; its contents and search find a key; Insert edits at the cursor, undone in one step', async () => {
    const page = await openApp(app.browser, app.server.url, 'welcome');
    await page.getByRole('button', { name: 'Reference', exact: true }).click();
    await expect.poll(() => panel(page).isVisible()).toBe(true);
    expect(await page.getByRole('button', { name: 'Reference', exact: true }).getAttribute('aria-expanded')).toBe('true');
    // Typing in the editor leaves it open.
    await setEditorText(page, `${welcome}\n`);
    await page.keyboard.type('# typed with the reference open');
    expect(await panel(page).isVisible()).toBe(true);
    // The table of contents scrolls the panel to a section.
    const body = page.locator('#reference .reference-body');
    await page.locator('#reference .reference-toc').getByRole('button', { name: 'Limits', exact: true }).click();
    await expect.poll(() => body.evaluate((element) => element.scrollTop)).toBeGreaterThan(500);
    // Search keeps what matches: the item block's radius row, not the global block's width row.
    await page.getByRole('searchbox', { name: 'Search the reference' }).fill('radius');
    expect(await page.locator('#reference-item-radius').isVisible()).toBe(true);
    expect(await page.locator('#reference-item-type').isVisible()).toBe(false);
    expect(await page.locator('#reference-global-width').isVisible()).toBe(false);
    await page.getByRole('searchbox', { name: 'Search the reference' }).fill('no such word anywhere');
    await page.locator('#reference .reference-no-match', { hasText: 'Nothing in the reference matches' }).waitFor();
    await page.getByRole('searchbox', { name: 'Search the reference' }).fill('');
    // An empty search shows every row again.
    expect(await page.locator('#reference-global-width').isVisible()).toBe(true);
    expect(await page.locator('#reference .reference-no-match').isVisible()).toBe(false);
    // Insert an item block at the end of the text: one edit, and Ctrl-Z takes it away whole.
    const before = await editorText(page);
    await page.locator('.cm-content').click();
    await page.keyboard.press('ControlOrMeta+End');
    await page.getByRole('button', { name: 'Insert an item block', exact: true }).click();
    const after = await editorText(page);
    expect(after).toBe(`${before}\n${blockExample('item')}`);
    // Then a key's example, in that block (the cursor stayed after the insert; Download took the focus).
    await page.locator('.cm-content').focus();
    await page.keyboard.press('ArrowUp');
    await page.keyboard.press('End');
    await page.getByRole('button', { name: 'Insert item.reflect', exact: true }).click();
    expect(await editorText(page)).toContain('  color FFFFFF\n  reflect 0\n}');
    await page.locator('.cm-content').focus();
    await page.keyboard.press('ControlOrMeta+z');
    expect(await editorText(page)).toBe(after);
    await page.locator('.cm-content').focus();
    await page.keyboard.press('ControlOrMeta+z');
    expect(await editorText(page)).toBe(before);
    expect(await panel(page).isVisible()).toBe(true);
    await page.context().close();
  });

  it('opens at a key’s section from the hover on that key in the editor', async () => {
    const page = await openApp(app.browser, app.server.url, 'welcome');
    expect(await panel(page).isVisible()).toBe(false);
    const key = page.locator('.cm-line', { hasText: /^\s*distscreen\s+700$/ }).locator('span', { hasText: 'distscreen' }).first();
    await key.hover();
    const open = page.locator('.cm-tooltip-hover').getByRole('button', { name: 'Open in the reference' });
    await open.waitFor();
    await open.click();
    await expect.poll(() => panel(page).isVisible()).toBe(true);
    const row = page.locator('#reference-global-distscreen');
    expect(await row.evaluate((element) => element.classList.contains('reference-target'))).toBe(true);
    await expect.poll(() => row.isVisible()).toBe(true);
    // In view inside the panel.
    const [rowBox, bodyBox] = [await row.boundingBox(), await page.locator('#reference .reference-body').boundingBox()];
    expect(rowBox!.y).toBeGreaterThanOrEqual(bodyBox!.y - 1);
    expect(rowBox!.y).toBeLessThan(bodyBox!.y + bodyBox!.height);
    // Close: the Escape key in the panel, or its × button.
    await page.getByRole('button', { name: 'Close the reference' }).click();
    expect(await panel(page).isVisible()).toBe(false);
    await page.context().close();
  });
});
