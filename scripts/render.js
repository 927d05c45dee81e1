/**
 * `npm run render -- SCENE.rt -o OUT.png [--workers N]`: the built CLI (package.json's `bin`,
 * rt-render), rebuilt first if a source is newer than the build, so that the command never runs
 * stale code. One process: the check reads the build's manifest and stats the files it lists
 * (about a millisecond), then the bin runs here with these arguments.
 */

import { pathToFileURL } from 'node:url';
import { buildIfStale, builtCli } from './node-build.js';

await buildIfStale();
await import(pathToFileURL(builtCli()).href);
