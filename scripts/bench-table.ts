/**
 * `npx tsx scripts/bench-table.ts CLI.json BROWSER.json`: the README's corpus table from the JSON
 * documents that `npm run bench` and `npm run bench:browser` print last (save each run's output
 * to a file; everything before the JSON document is skipped). Agreement figures are not
 * measured here: they come from the corpus test and are read from the README as it stands.
 */

import { readFileSync } from 'node:fs';
import { join, resolve } from 'node:path';

interface CliScene {
  group: string;
  name: string;
  msTotal?: number;
  msTotalCold?: number;
  ms2012?: number;
}
interface BrowserScene {
  group: string;
  name: string;
  msFirstPass: number;
  msTotal: number;
  ms2012?: { total: number; firstPass: number };
}

/** The last JSON document in a command's saved output (whatever follows its closing brace is left out). */
function lastJson<T>(file: string): T {
  const text = readFileSync(file, 'utf8');
  return JSON.parse(text.slice(text.lastIndexOf('\n{') + 1, text.lastIndexOf('}') + 1)) as T;
}

const [cliFile, browserFile] = process.argv.slice(2);
if (!cliFile || !browserFile) {
  console.error('usage: npx tsx scripts/bench-table.ts CLI-OUTPUT BROWSER-OUTPUT');
  process.exit(2);
}
const cli = lastJson<{ scenes: CliScene[] }>(cliFile).scenes.filter((s) => s.group === 'corpus');
const browser = lastJson<{ scenes: BrowserScene[] }>(browserFile).scenes.filter((s) => s.group === 'corpus');
const readme = readFileSync(join(resolve(import.meta.dirname, '..'), 'README.md'), 'utf8');
const agreementOf = (name: string) => new RegExp(`^\\| ${name} \\| ([^|]+) \\|`, 'm').exec(readme)?.[1].trim() ?? '?';

const rows: string[] = [];
let appTotal = 0, cliTotal = 0, cliCold = 0, total2012 = 0;
const firstPasses: number[] = [];
const speedups: number[] = [];
const firsts2012: number[] = [];
for (const b of browser) {
  const c = cli.find((s) => s.name === b.name);
  const ms2012 = b.ms2012!;
  appTotal += b.msTotal;
  cliTotal += c?.msTotal ?? 0;
  cliCold += c?.msTotalCold ?? 0;
  total2012 += ms2012.total;
  firstPasses.push(b.msFirstPass);
  firsts2012.push(ms2012.firstPass);
  speedups.push(ms2012.total / b.msTotal);
  const cold = c?.msTotalCold !== undefined ? ` (${c.msTotalCold})` : '';
  rows.push(
    `| ${b.name} | ${agreementOf(b.name)} | ${b.msFirstPass} | ${b.msTotal} | ${c?.msTotal ?? '–'}${cold} | ${ms2012.firstPass} | ${ms2012.total} | ${(ms2012.total / b.msTotal).toFixed(1)}× |`,
  );
}
const range = (values: number[], digits = 0) => `${Math.min(...values).toFixed(digits)}–${Math.max(...values).toFixed(digits)}`;
console.log('| scene | agreement | app first pass | app total | CLI total (cold) | 2012 first pass | 2012 total | speed-up (app) |');
console.log('|---|---|---|---|---|---|---|---|');
for (const row of rows) console.log(row);
console.log(
  `| **all ${browser.length}** | ${browser.length} of 24 | ${range(firstPasses)} | **${appTotal.toLocaleString('en').replace(/,/g, ' ')}** | ` +
    `**${cliTotal.toLocaleString('en').replace(/,/g, ' ')}** (${cliCold.toLocaleString('en').replace(/,/g, ' ')}) | ${range(firsts2012)} | ` +
    `**${total2012.toLocaleString('en').replace(/,/g, ' ')}** | **${(total2012 / appTotal).toFixed(1)}×** (each scene ${range(speedups, 1)}×) |`,
);
