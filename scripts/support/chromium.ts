/**
 * Launches headless Chromium for the e2e tests: $CHROMIUM_PATH, else the system's
 * /usr/bin/chromium, else Playwright's own download, else a clear failure saying how to get one.
 */

import { existsSync } from 'node:fs';
import { chromium, type Browser } from 'playwright';

const ARGS = ['--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update', '--no-first-run'];

export function chromiumPath(): string {
  const fromEnv = process.env.CHROMIUM_PATH;
  if (fromEnv) {
    if (!existsSync(fromEnv)) throw new Error(`CHROMIUM_PATH is ${fromEnv}, but there is no file there`);
    return fromEnv;
  }
  if (existsSync('/usr/bin/chromium')) return '/usr/bin/chromium';
  let bundled = '';
  try {
    bundled = chromium.executablePath();
  } catch {
    // Playwright has no browser of its own installed.
  }
  if (bundled && existsSync(bundled)) return bundled;
  throw new Error(
    'no Chromium found for the e2e tests: install one (`apt-get install chromium`, or `npx playwright install chromium` ' +
      'where downloads work), or set CHROMIUM_PATH to a Chromium or Chrome executable',
  );
}

export function launchChromium(): Promise<Browser> {
  return chromium.launch({ executablePath: chromiumPath(), args: ARGS, headless: true });
}
