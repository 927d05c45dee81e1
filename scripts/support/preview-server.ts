/**
 * Serves the built app (`dist/`, from `npm run build`) with `vite preview` on a free local port,
 * with the project's vite.config.ts (so the cross-origin isolation headers are sent).
 */

import { existsSync } from 'node:fs';
import type { AddressInfo } from 'node:net';
import { fileURLToPath } from 'node:url';
import { preview } from 'vite';

export interface PreviewServer {
  /** The app's URL, ending in `/`. */
  readonly url: string;
  close(): Promise<void>;
}

const ROOT = fileURLToPath(new URL('../../', import.meta.url));

/** What one test may change about how the app is served. */
export interface PreviewOptions {
  /** A Content-Security-Policy header instead of the app's own (the built page's <meta> still applies too). */
  readonly contentSecurityPolicy?: string;
}

export async function startPreview(options: PreviewOptions = {}): Promise<PreviewServer> {
  if (!existsSync(`${ROOT}dist/index.html`)) {
    throw new Error('there is no build in dist/: run `npm run build` first (`npm test` does)');
  }
  const server = await preview({
    root: ROOT,
    logLevel: 'warn',
    preview: {
      host: '127.0.0.1',
      port: 0,
      strictPort: false,
      open: false,
      // Merged over vite.config.ts's headers: this one replaces the app's policy, on every
      // response (a worker's policy is its own script's header, not the page's).
      ...(options.contentSecurityPolicy ? { headers: { 'Content-Security-Policy': options.contentSecurityPolicy } } : {}),
    },
  });
  const address = server.httpServer.address() as AddressInfo | null;
  if (!address || typeof address === 'string') throw new Error('vite preview is not listening');
  return { url: `http://127.0.0.1:${address.port}/`, close: () => server.close() };
}
