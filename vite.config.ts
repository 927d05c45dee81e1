import { defineConfig } from 'vite';

/**
 * The app is a static page. Cross-origin isolation (COOP + COEP) is sent by both the dev server
 * and `vite preview` so that SharedArrayBuffer is available to the page and its workers; the
 * trace workers are ES modules.
 */
const isolationHeaders = {
  'Cross-Origin-Opener-Policy': 'same-origin',
  'Cross-Origin-Embedder-Policy': 'require-corp',
};

export default defineConfig({
  server: { headers: isolationHeaders },
  preview: { headers: isolationHeaders },
  worker: { format: 'es' },
  build: { target: 'es2022' },
});
