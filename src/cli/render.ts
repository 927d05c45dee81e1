/**
 * `rt-render SCENE.rt -o OUT.png [--workers N]` (in this repository `npm run render -- …`): the
 * process around `runCli` (src/cli/run-cli.ts), with its streams and exit code. It runs as the
 * bundle scripts/node-build.js makes of it (package.json's `bin`).
 */

import { runCli } from './run-cli.ts';

process.exitCode = await runCli(process.argv.slice(2), process);
