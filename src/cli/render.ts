/** `npm run render`: the process around `runCli` (src/cli/run-cli.ts), with its streams and exit code. */

import { runCli } from './run-cli.ts';

process.exitCode = await runCli(process.argv.slice(2), process);
