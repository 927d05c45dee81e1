/**
 * The Node build: the CLI (src/cli/render.ts) and its trace worker bundled to plain JavaScript in
 * the folder of package.json's `bin`, so that `rt-render` starts without tsx or a TypeScript
 * compiler. One bundle per thread, and dependencies bundled in: fewer modules to load at start-up,
 * and an installed package's bin needs nothing else.
 *
 *   node scripts/node-build.js             build (`npm run build:cli`; `prepare` runs it on npm ci)
 *   node scripts/node-build.js --if-stale  build only if a source is newer than the build
 *
 * Plain JavaScript because it runs before anything is built, and on the `npm run render` path,
 * where loading tsx would cost more than the render.
 */

import { chmodSync, existsSync, readFileSync, statSync, writeFileSync } from 'node:fs';
import { basename, dirname, isAbsolute, join, relative, resolve } from 'node:path';

const ROOT = resolve(import.meta.dirname, '..');
const BIN_NAME = 'rt-render';
const CLI_SOURCE = 'src/cli/render.ts';
/** Written last by a build: when it started, what it read and what it wrote. */
const MANIFEST = 'build.json';
/** Read by every build without being a module of it: a change to any of them calls for a new build. */
const BUILD_INPUTS = ['package.json', 'package-lock.json', 'tsconfig.json', relative(ROOT, import.meta.filename)];

/** The built CLI, where package.json's `bin` says it is (the build writes it there). */
export function builtCli() {
  const { bin } = JSON.parse(readFileSync(join(ROOT, 'package.json'), 'utf8'));
  return join(ROOT, bin[BIN_NAME]);
}

const manifestFile = () => join(dirname(builtCli()), MANIFEST);

/**
 * Why the build is out of date, or null if it is current: it is current when every file it read
 * is older than the moment it started and every file it wrote is still there. Only the recorded
 * files are looked at, so a new source file counts once an existing one imports it.
 */
export function staleReason() {
  if (!existsSync(manifestFile())) return 'there is no build yet';
  const manifest = JSON.parse(readFileSync(manifestFile(), 'utf8'));
  for (const file of manifest.outputs) if (!existsSync(join(ROOT, file))) return `${file} is missing`;
  for (const file of [...manifest.inputs, ...BUILD_INPUTS]) {
    const stat = statSync(join(ROOT, file), { throwIfNoEntry: false });
    if (!stat) return `${file} is gone`;
    if (stat.mtimeMs > manifest.started) return `${file} changed`;
  }
  return null;
}

/**
 * Worker entries: in a module of the build, `new URL('./name.ts', import.meta.url)` names the
 * source of a worker thread (src/node/node-pool.ts). Each one is bundled as a chunk of its own and
 * the expression becomes that chunk's URL, so the built pool starts plain JavaScript while the same
 * line, run from sources, names the TypeScript. The entry's path is thus written only there.
 */
function workerEntries() {
  const workerUrl = /new URL\((['"])(\.{1,2}\/[^'"]+\.ts)\1,\s*import\.meta\.url\)/g;
  const references = new Set();
  return {
    name: 'rt-worker-entries',
    enforce: 'pre',
    transform(code, id) {
      if (!code.includes('import.meta.url')) return null;
      const rewritten = code.replace(workerUrl, (_match, _quote, source) => {
        const reference = this.emitFile({ type: 'chunk', id: resolve(dirname(id), source), name: basename(source, '.ts') });
        references.add(reference);
        return `new URL(import.meta.ROLLUP_FILE_URL_${reference})`;
      });
      return rewritten === code ? null : { code: rewritten, map: null };
    },
    // Relative to the importing chunk, as on disk: Vite's default is a URL path for a web server.
    resolveFileUrl({ referenceId, relativePath }) {
      return references.has(referenceId) ? `new URL(${JSON.stringify(`./${relativePath}`)}, import.meta.url).href` : null;
    },
  };
}

/**
 * Builds the folder of the bin and writes its manifest. Not inside the app's dist/: `vite build`
 * empties that folder first.
 */
export async function buildNode() {
  const started = Date.now();
  const cli = builtCli();
  const outDir = dirname(cli);
  const inputs = new Set();
  const outputs = [];
  const { build } = await import('vite');
  await build({
    configFile: false,
    root: ROOT,
    publicDir: false,
    logLevel: 'warn',
    plugins: [
      workerEntries(),
      {
        name: 'rt-record-files',
        generateBundle(_options, bundle) {
          for (const file of Object.values(bundle)) {
            outputs.push(relative(ROOT, join(outDir, file.fileName)));
            for (const id of file.moduleIds ?? []) if (isAbsolute(id)) inputs.add(relative(ROOT, id));
          }
        },
      },
    ],
    // Everything in the bundle, node_modules too: Node resolves and loads no package at start-up.
    ssr: { noExternal: true },
    build: {
      ssr: true,
      outDir,
      emptyOutDir: true,
      target: 'node20',
      // Readable output: each module keeps its source path as a comment, so a stack trace can be followed.
      minify: false,
      rolldownOptions: {
        input: { [basename(cli, '.js')]: join(ROOT, CLI_SOURCE) },
        output: {
          entryFileNames: '[name].js',
          chunkFileNames: '[name].js',
          banner: (chunk) => (chunk.isEntry && chunk.fileName === basename(cli) ? '#!/usr/bin/env node' : ''),
        },
      },
    },
  });
  // npm makes an installed bin executable; this makes the built one in the repository so too.
  chmodSync(cli, 0o755);
  writeFileSync(manifestFile(), `${JSON.stringify({ started, inputs: [...inputs].sort(), outputs: outputs.sort() }, null, 1)}\n`);
}

/** Builds only if the build is out of date, saying why on stderr. */
export async function buildIfStale() {
  const reason = staleReason();
  if (reason === null) return;
  const started = performance.now();
  await buildNode();
  process.stderr.write(`(${relative(ROOT, dirname(builtCli()))} rebuilt in ${(performance.now() - started).toFixed(0)} ms: ${reason})\n`);
}

if (process.argv[1] === import.meta.filename) {
  const args = process.argv.slice(2);
  if (args.length === 0) await buildNode();
  else if (args.length === 1 && args[0] === '--if-stale') await buildIfStale();
  else {
    process.stderr.write('usage: node scripts/node-build.js [--if-stale]\n');
    process.exitCode = 2;
  }
}
