/**
 * `npm run render -- SCENE.rt -o OUT.png [--workers N]`: the built CLI (package.json's `bin`,
 * rt-render), rebuilt first if a source is newer than the build, so that the command never runs
 * stale code (the kernel's sources included). One process: the check reads the build's manifest and stats the files it lists
 * (about a millisecond), then the bin runs here with these arguments.
 */

import { pathToFileURL } from 'node:url';
import { buildKernelIfStale } from './build-kernel.mjs';
import { buildIfStale, builtCli } from './node-build.js';

// The kernel first: the CLI's build embeds it.
await buildKernelIfStale();
await buildIfStale();
await import(pathToFileURL(builtCli()).href);
