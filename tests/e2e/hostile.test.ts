/**
 * The page against hostile and failing surroundings: its Content-Security-Policy, markup in every
 * place text appears, links to other sites, storage that is full or blocked, a second tab editing
 * the same scene, and a browser where workers cannot start.
 */

import { fileURLToPath } from 'node:url';
import type { BrowserContext, Page } from 'playwright';
import { describe, expect, it } from 'vitest';
import { button, waitForState } from '../../scripts/support/app-page.ts';
import { servedApp } from './support/served-app.ts';

const ROOT = fileURLToPath(new URL('../../', import.meta.url));

const app = servedApp();

/** What a page did that it must not: errors thrown, console errors, dialogs, CSP violations. */
interface Misdeeds {
  readonly pageErrors: string[];
  readonly consoleErrors: string[];
  readonly dialogs: string[];
}

/** A page in a fresh context with `initScript` run before the app's own scripts. */
async function open(fragment: string, initScript?: () => void, context?: BrowserContext): Promise<{ page: Page; misdeeds: Misdeeds }> {
  const ownContext = context ?? (await app.browser.newContext({ viewport: { width: 1400, height: 860 } }));
  const page = await ownContext.newPage();
  const misdeeds: Misdeeds = { pageErrors: [], consoleErrors: [], dialogs: [] };
  page.on('pageerror', (error) => misdeeds.pageErrors.push(error.message));
  // A fetch that answers 404 is logged by the browser itself; that is the page working.
  page.on('console', (message) => message.type() === 'error' && !message.text().startsWith('Failed to load resource') && misdeeds.consoleErrors.push(message.text()));
  page.on('dialog', (dialog) => {
    misdeeds.dialogs.push(dialog.message());
    void dialog.dismiss();
  });
  await page.addInitScript(() => {
    const violations: string[] = [];
    (window as unknown as { cspViolations: string[] }).cspViolations = violations;
    document.addEventListener('securitypolicyviolation', (event) => violations.push(`${event.violatedDirective} ${event.blockedURI}`));
  });
  if (initScript) await page.addInitScript(initScript);
  await page.goto(`${app.server.url}${fragment}`);
  return { page, misdeeds };
}

const messagesText = (page: Page) => page.locator('#messages').innerText();

describe('the Content-Security-Policy', () => {
  it('is sent and written into the page, and the app renders under it without a violation', async () => {
    const response = await fetch(app.server.url);
    const header = response.headers.get('content-security-policy') ?? '';
    expect(header).toContain("script-src 'self' 'wasm-unsafe-eval'");
    expect(header).not.toMatch(/'unsafe-eval'|script-src[^;]*'unsafe-inline'/);
    expect(await response.text()).toMatch(/<meta http-equiv="Content-Security-Policy"/);
    const { page, misdeeds } = await open('#textures');
    await waitForState(page, 'done');
    await button(page, 'Ray Trace').click();
    await waitForState(page, 'done');
    expect(await page.evaluate(() => (window as unknown as { cspViolations: string[] }).cspViolations)).toEqual([]);
    expect(misdeeds).toEqual({ pageErrors: [], consoleErrors: [], dialogs: [] });
    await page.context().close();
  });
});

describe('the dev server', () => {
  it('sends the same policy, and the app renders under it without a violation', async () => {
    const { createServer } = await import('vite');
    const dev = await createServer({ root: ROOT, logLevel: 'warn', server: { host: '127.0.0.1', port: 0, strictPort: false } });
    await dev.listen();
    const context = await app.browser.newContext({ viewport: { width: 1400, height: 860 } });
    try {
      const page = await context.newPage();
      const errors: string[] = [];
      page.on('pageerror', (error) => errors.push(error.message));
      page.on('console', (message) => message.type() === 'error' && errors.push(message.text()));
      await page.addInitScript(() => document.addEventListener('securitypolicyviolation', (event) => console.error(`CSP violation: ${event.violatedDirective}`)));
      const response = await page.goto(`${dev.resolvedUrls!.local[0]}#welcome`);
      expect(response?.headers()['content-security-policy']).toContain("script-src 'self' 'wasm-unsafe-eval'");
      await waitForState(page, 'done', 120_000);
      expect(errors).toEqual([]);
    } finally {
      await context.close();
      await dev.close();
    }
  });
});

describe('markup in text', () => {
  /** As a token of the scene (no spaces), and as a file name (no slashes). */
  const PAYLOAD = '<img/src=x/onerror=window.pwned=1;alert(1)>';
  const FILE_PAYLOAD = '<img src=x onerror=window.pwned=1;alert(1)>';

  it('is shown as text in the scene name, editor, diagnostics, status and messages, never as elements', async () => {
    const context = await app.browser.newContext({ viewport: { width: 1400, height: 860 } });
    // A scene on this site whose file name, text, keys and texture path all carry the payload.
    const scene = `# ${PAYLOAD}\n${PAYLOAD} {\n}\nitem {\n type plane\n ${PAYLOAD} 1\n tex ${PAYLOAD}.png\n}\n`;
    await context.route('**/hostile/**', (route) => route.fulfill({ status: 200, body: scene, contentType: 'text/plain' }));
    const { page, misdeeds } = await open(`#url=${encodeURIComponent(`/hostile/${FILE_PAYLOAD}.rt`)}`, undefined, context);
    await waitForState(page, 'error');
    expect(await page.locator('#scene-name').textContent()).toBe(`${FILE_PAYLOAD}.rt`);
    expect(await page.locator('#render-status').textContent()).toContain(`unknown block "${PAYLOAD.slice(0, 30)}`);
    expect(await page.locator('.cm-content').textContent()).toContain(PAYLOAD);
    await page.locator('.cm-lintRange-warning').first().hover();
    await page.waitForSelector('.cm-tooltip-lint');
    expect(await page.locator('.cm-tooltip-lint').textContent()).toContain(PAYLOAD.slice(0, 30));
    // A link to a file that is not there: its name goes into a message.
    await page.evaluate((hash) => (location.hash = hash), `#url=${encodeURIComponent(`/nowhere/${FILE_PAYLOAD}.rt`)}`);
    await page.locator('#messages .message', { hasText: `no scene at "http` }).waitFor();
    // The name is shown as written, not percent-encoded.
    expect(await messagesText(page)).toContain(FILE_PAYLOAD.slice(0, 30));
    expect(await page.locator('img[src="x"]').count()).toBe(0);
    expect(await page.evaluate(() => (window as unknown as { pwned?: number }).pwned)).toBeUndefined();
    expect(misdeeds).toEqual({ pageErrors: [], consoleErrors: [], dialogs: [] });
    await context.close();
  });
});

describe('#url= links', () => {
  it.each([
    ['another site', '#url=https://elsewhere.example/scene.rt', 'only scenes of this site can be opened by a link'],
    ['javascript:', '#url=javascript:alert(1)', 'only http and https scenes can be opened by a link, not "javascript:"'],
    ['data:', `#url=${encodeURIComponent('data:text/plain,item {')}`, 'only http and https scenes can be opened by a link, not "data:"'],
    ['too long', `#url=/${'a'.repeat(3000)}.rt`, 'more than the limit of 2048'],
    ['a malformed escape', '#url=/%E0%A4%A.rt', 'no scene at "http'],
    ['a path with no scene', '#url=/no/such/scene.rt', 'no scene at "http'],
    ['a path with a space in its name', '#url=/no/such%20scene.rt', '/no/such scene.rt'],
  ])('are refused for %s with a message, and the page keeps its scene', async (_, fragment, message) => {
    const { page, misdeeds } = await open(fragment);
    await page.waitForSelector('#messages .message.error');
    expect(await messagesText(page)).toContain(message);
    expect(misdeeds.pageErrors).toEqual([]);
    expect(misdeeds.dialogs).toEqual([]);
    await page.context().close();
  });
});

describe('#url= answers that are not scenes', () => {
  it.each([
    ['a web page labelled as text', 'text/plain', Buffer.from('<!DOCTYPE html><html><body>not found</body></html>'), 'it is a web page, not .rt text'],
    ['an image', 'image/png', Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0, 0, 0, 13]), 'it is "image/png", not .rt text'],
    ['binary data labelled as text', 'text/plain', Buffer.from([0x69, 0x74, 0x65, 0x6d, 0x00, 0x01, 0x02]), 'it is binary data, not .rt text'],
  ])('are refused for %s, and nothing is loaded', async (_, contentType, body, message) => {
    const context = await app.browser.newContext({ viewport: { width: 1400, height: 860 } });
    await context.route('**/served/**', (route) => route.fulfill({ status: 200, body, contentType }));
    const { page, misdeeds } = await open('#url=/served/thing.rt', undefined, context);
    await page.waitForSelector('#messages .message.error');
    expect(await messagesText(page)).toContain(message);
    // The page shows the scene the message names instead, not an empty editor.
    expect(await page.locator('#scene-name').textContent()).toBe('welcome.rt');
    await waitForState(page, 'done');
    expect(misdeeds.pageErrors).toEqual([]);
    await context.close();
  });
});

describe('messages', () => {
  it('the same notice given again is shown once, with a count', async () => {
    const { page } = await open('#nosuchscene');
    await page.waitForSelector('#messages .message');
    for (let i = 0; i < 3; i++) {
      await page.evaluate(() => (location.hash = '#welcome'));
      await page.evaluate(() => (location.hash = '#nosuchscene'));
    }
    await expect.poll(() => page.locator('#messages .message', { hasText: 'There is no scene named' }).count()).toBe(1);
    await expect.poll(() => page.locator('#messages .message .message-count').textContent()).toBe('×4');
    await page.context().close();
  });
});

describe('storage', () => {
  it.each([
    ['blocked', () => Object.defineProperty(window, 'localStorage', { get: () => { throw new DOMException('blocked by the test', 'SecurityError'); } })],
    ['full', () => { Storage.prototype.setItem = () => { throw new DOMException('full in the test', 'QuotaExceededError'); }; }],
  ])('that is %s keeps the edits in memory and says so once', async (_, failStorage) => {
    const { page, misdeeds } = await open('#welcome', failStorage);
    await waitForState(page, 'done');
    await page.locator('.cm-content').click();
    await page.keyboard.press('ControlOrMeta+End');
    await page.keyboard.type('\n# one\n# two');
    await page.getByRole('button', { name: 'Ray Trace', exact: true }).click();
    await waitForState(page, 'done');
    expect(await page.locator('#messages .message', { hasText: 'storage refused your edits' }).count()).toBe(1);
    expect(await page.locator('.cm-content').textContent()).toContain('# two');
    expect(misdeeds.pageErrors).toEqual([]);
    await page.context().close();
  });

  it('tells a second tab that its scene’s draft changed, and lets it take the other text', async () => {
    const context = await app.browser.newContext({ viewport: { width: 1400, height: 860 } });
    const { page: first } = await open('#welcome', undefined, context);
    const { page: second } = await open('#welcome', undefined, context);
    await waitForState(first, 'done');
    await waitForState(second, 'done');
    await first.locator('.cm-content').click();
    await first.keyboard.press('ControlOrMeta+End');
    await first.keyboard.type('\n# typed in the first tab');
    const notice = second.locator('#messages .message', { hasText: 'welcome.rt was changed in another tab' });
    await notice.first().waitFor();
    await notice.first().getByRole('button', { name: 'Use the other tab’s text' }).click();
    expect(await second.locator('.cm-content').textContent()).toContain('# typed in the first tab');
    await context.close();
  });
});

describe('workers', () => {
  it('whose script cannot be loaded leave the page rendering on its own thread, saying so', async () => {
    const context = await app.browser.newContext({ viewport: { width: 1400, height: 860 } });
    await context.route('**/browser-trace-worker-*.js', (route) => route.fulfill({ status: 404, body: 'gone' }));
    const { page, misdeeds } = await open('#welcome', undefined, context);
    await waitForState(page, 'done');
    expect(await page.locator('#messages .message', { hasText: 'no trace worker has started' }).count()).toBe(1);
    expect(misdeeds.pageErrors).toEqual([]);
    await context.close();
  });

  it('that cannot start leave the page rendering on its own thread, with one message', async () => {
    const { page, misdeeds } = await open('#welcome', () => {
      window.Worker = function () {
        throw new DOMException('workers are disabled by the test', 'SecurityError');
      } as unknown as typeof Worker;
    });
    await waitForState(page, 'done');
    expect(await page.locator('#messages .message', { hasText: 'no trace worker can start here' }).count()).toBe(1);
    expect(misdeeds.pageErrors).toEqual([]);
    await page.context().close();
  });
});
