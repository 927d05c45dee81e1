/**
 * The built app served (`vite preview`) and a headless Chromium launched for one test file, both
 * closed after it: `const app = servedApp();` at the top of the file, then `app.server.url` and
 * `app.browser` in its tests. Each test closes only what it opened (its contexts); should one still
 * take the browser down (a crash), the next test gets a new browser, so that only the test at fault
 * fails.
 */

import type { Browser } from 'playwright';
import { afterAll, beforeAll, beforeEach } from 'vitest';
import { launchChromium } from '../../../scripts/support/chromium.ts';
import { startPreview, type PreviewServer } from '../../../scripts/support/preview-server.ts';

export interface ServedApp {
  readonly server: PreviewServer;
  readonly browser: Browser;
}

export function servedApp(): ServedApp {
  const app = {} as { server: PreviewServer; browser: Browser };
  beforeAll(async () => {
    app.server = await startPreview();
    app.browser = await launchChromium();
  });
  beforeEach(async () => {
    if (!app.browser.isConnected()) app.browser = await launchChromium();
  });
  afterAll(async () => {
    await app.browser?.close();
    await app.server?.close();
  });
  return app;
}
