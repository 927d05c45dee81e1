import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { defineConfig, type Plugin } from 'vite';
import { markdownToHtml } from './scripts/markdown.ts';

/**
 * The app is a static page. Cross-origin isolation (COOP + COEP) is sent by both the dev server
 * and `vite preview` so that SharedArrayBuffer is available to the page and its workers; the
 * trace workers are ES modules.
 */
const isolationHeaders = {
  'Cross-Origin-Opener-Policy': 'same-origin',
  'Cross-Origin-Embedder-Policy': 'require-corp',
};

/**
 * The Content-Security-Policy of the app: scripts and workers only from the site, no inline
 * script and no eval — but WebAssembly may be compiled ('wasm-unsafe-eval' allows exactly that),
 * as the tracer's kernel is moving to wasm. Styles may be inline because CodeMirror and Vite's
 * CSS injection add <style> elements. connect-src 'self' covers fetches of scenes and textures
 * and the dev server's websocket. Sent as a header by the dev server and `vite preview`, and
 * written into the built index.html as a <meta> for static hosting.
 */
export const CONTENT_SECURITY_POLICY = [
  "default-src 'self'",
  "script-src 'self' 'wasm-unsafe-eval'",
  "worker-src 'self'",
  "style-src 'self' 'unsafe-inline'",
  "img-src 'self' data: blob:",
  "connect-src 'self'",
  "object-src 'none'",
  "base-uri 'self'",
  "form-action 'none'",
].join('; ');

const headers = { ...isolationHeaders, 'Content-Security-Policy': CONTENT_SECURITY_POLICY };

/** Puts the policy into the built page, for hosts that send no such header. */
function cspMeta(): Plugin {
  return {
    name: 'rt-studio-csp-meta',
    apply: 'build',
    transformIndexHtml: () => [{ tag: 'meta', attrs: { 'http-equiv': 'Content-Security-Policy', content: CONTENT_SECURITY_POLICY }, injectTo: 'head-prepend' }],
  };
}

const REFERENCE_MODULE = 'virtual:scene-language-reference';
const REFERENCE_FILE = fileURLToPath(new URL('./docs/scene-language.md', import.meta.url));

/**
 * The scene-language reference (docs/scene-language.md, generated from the key table) as HTML,
 * made when the app is built, so the page's help panel needs no fetch and no Markdown code.
 */
function sceneLanguageReference(): Plugin {
  const resolved = `\0${REFERENCE_MODULE}`;
  return {
    name: 'rt-studio-scene-language-reference',
    resolveId: (id) => (id === REFERENCE_MODULE ? resolved : undefined),
    load(id) {
      if (id !== resolved) return undefined;
      this.addWatchFile(REFERENCE_FILE);
      return `export default ${JSON.stringify(markdownToHtml(readFileSync(REFERENCE_FILE, 'utf8')))};`;
    },
  };
}

export default defineConfig({
  plugins: [cspMeta(), sceneLanguageReference()],
  server: { headers },
  preview: { headers },
  worker: { format: 'es' },
  build: { target: 'es2022' },
});
