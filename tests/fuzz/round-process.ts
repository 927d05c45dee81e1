/**
 * Fuzz cases in a process of its own, their failures printed as one JSON array on the last line:
 *
 *   node --import tsx tests/fuzz/round-process.ts SEED COUNT      a fixed-seed round of COUNT cases
 *   node --import tsx tests/fuzz/round-process.ts --scenes FILE…   each file as one case
 *
 * The unit tests run cases here rather than in the test runner, whose module transform reaches
 * every imported binding through a getter: hot tracer code runs about three times slower there
 * than in Node, the CLI or the page, so the per-case time limit would measure the runner.
 */

import { readFileSync } from 'node:fs';
import { loadSeeds, runCases, type FuzzFailure } from './fuzz.ts';
import { checkCase } from './pipeline.ts';

const args = process.argv.slice(2);
const failures: FuzzFailure[] = [];
if (args[0] === '--scenes') {
  args.slice(1).forEach((file, index) => {
    const text = readFileSync(file, 'utf8');
    const fault = checkCase(text);
    if (fault) failures.push({ index, text, fault });
  });
} else {
  const [seed, count] = args.map(Number);
  if (!Number.isInteger(seed) || !Number.isInteger(count) || count < 1) {
    console.error('usage: node --import tsx tests/fuzz/round-process.ts SEED COUNT | --scenes FILE…');
    process.exit(2);
  }
  runCases(loadSeeds(), seed, 0, count, (failure) => failures.push(failure));
}
console.log(JSON.stringify(failures));
