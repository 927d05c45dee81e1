/**
 * The parser's output pinned to digests: the cases (`parseCases`) are the corpus and project
 * scenes, the fuzzer's regression scenes, hand-written malformed texts and batches of the fuzzer's
 * mutations and of generated scenes; each one's digest is the SHA-256 of the JSON of its parse
 * (`snapshot`: every block, entry, value, span and diagnostic). `tests/unit/parse-digests.test.ts`
 * holds `parse` to `tests/support/parse-digests.json`, so a change meant to make the parser faster
 * cannot change what it reads; how the file was made is the header of `scripts/parse-digests.ts`.
 */

import { createHash } from 'node:crypto';
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import fc from 'fast-check';
import type { ParseResult } from '../../src/scene-lang/index.ts';
import { makeCase } from '../fuzz/mutate.ts';
import { sphereSeriesScene } from '../../bench/sphere-series.ts';
import { snapshot, sceneText } from './parse-snapshot.ts';
import { CORPUS_DIR, REPO_ROOT, sceneFileNames } from './shared.ts';

export const PARSE_DIGESTS_FILE = join(REPO_ROOT, 'tests/support/parse-digests.json');

/** Texts the parser must recover from, each with what it tries. */
const MALFORMED: Record<string, string> = {
  'unterminated block': 'item {\n  type sphere\n  radius 2\n',
  'unterminated block then another': 'item {\n  type sphere\nitem {\n  type cube\n}\n',
  'name without brace': 'item\n  type sphere\n}\n',
  'brace without name': '{\n  radius 2\n}\n',
  'unmatched close': '}\n}\nitem { type sphere }\n',
  'unknown block': 'blob {\n  radius 2\n}\nitem {\n type sphere\n}\n',
  'bad numbers': 'item {\n  type sphere\n  radius 1e400\n  coords 1 2 x\n  size_mul -\n  rot 1.2.3 4 5\n  id 2.5\n  radius .\n  coords +.5 -0 5.\n}\n',
  'numbers past the fast path': 'item {\n  type sphere\n  coords 12345678901234567890 1e-30 0.1234567890123456789\n  radius 1e23\n}\n',
  'bad colours': 'item {\n  type sphere\n  color 12345\n  color2 GG0000\n  color #E0322C\n}\n',
  'unknown and upper-case keys': 'item {\n  type sphere\n  Radius 2\n  radus 2\n  zzz 1 2\n}\ngroup {\n  group_id 1\n}\n',
  'second entry on a line': 'item { type sphere radius 3 coords 1 2 3 }\n',
  'repeated keys': 'item {\n  type sphere\n  radius 1\n  radius 2\n  radius x\n  radius 3\n}\n',
  'missing required keys': 'item {\n  radius 1\n}\nlight {\n}\n',
  'comments': '# head\nitem { # after brace\n  type sphere # after value\n  radius # nothing\n  color # FF0000\n}#tail',
  'crlf': 'global {\r\n  width 640\r\n  height 480\r\n}\r\nitem {\r\n  type sphere\r\n  radius 2\r\n}\r\n',
  'tabs and odd spaces': 'item\t{\n\ttype\tsphere\n\v radius\f2 \n}\n',
  'unicode': '# ∂ spheres ☃\nitem {\n  type sphère\n  tex tëx/ÿ é.png  \n  radius 2\n  coords 1 2 3 # ⊕\n}\nécran {\n}\n',
  'path values': 'item {\n  type sphere\n  tex  a b/c d.png   }\n  tex\n}\nitem { type plane tex x.png }\n',
  'choice values': 'item {\n  type Sphere\n}\nitem {\n  type sphere cube\n}\n',
  'value counts': 'eye {\n  coords 1 2\n  rot 1 2 3 4\n}\n',
  'block names inside blocks': 'item {\n  type sphere\n  light {\n  coords 1 2 3\n}\n',
  'braces in values': 'item {\n  type sphere}\n  radius 2 { 3\n}}\n{{\n',
  'empty': '',
  'only white space': ' \n\t\n\r\n',
  'no final newline': 'item {\n  type sphere\n}',
  'huge token count': `item {\n  type sphere\n  coords ${Array.from({ length: 300 }, (_, i) => i).join(' ')}\n}\n`,
};

function scenesIn(folder: string, label: string): [string, string][] {
  if (!existsSync(folder)) return [];
  return sceneFileNames(folder).map((name) => [`${label}/${name}`, readFileSync(join(folder, name), 'utf8')]);
}

const FUZZ_SEED = 19;
const FUZZ_BATCHES = 20;
const BATCH = 100;

/**
 * The cases by name, each as the texts digested together. The corpus's scenes are there only when
 * the corpus is; the fuzzer's cases mutate the project's scenes only, so they are the same either way.
 */
export function parseCases(): Record<string, string[]> {
  const cases: Record<string, string[]> = {};
  const project = scenesIn(join(REPO_ROOT, 'scenes'), 'scenes');
  const seeds = [...project, ...scenesIn(join(REPO_ROOT, 'tests/fuzz/regressions'), 'regressions')];
  for (const [name, text] of [...scenesIn(join(CORPUS_DIR, 'scenes'), 'corpus'), ...seeds]) cases[name] = [text];
  for (const [name, text] of Object.entries(MALFORMED)) {
    cases[`malformed/${name}`] = [text];
    cases[`malformed/${name} (crlf)`] = [text.replace(/\r?\n/g, '\r\n')];
  }
  cases['spheres-1000'] = [sphereSeriesScene(1000)];
  const seedTexts = seeds.map(([, text]) => text);
  for (let batch = 0; batch < FUZZ_BATCHES; batch++) {
    cases[`fuzz/${batch}`] = Array.from({ length: BATCH }, (_, i) => makeCase(seedTexts, FUZZ_SEED, batch * BATCH + i));
  }
  for (let batch = 0; batch < FUZZ_BATCHES; batch++) cases[`lines/${batch}`] = fc.sample(sceneText, { seed: FUZZ_SEED + batch, numRuns: BATCH });
  return cases;
}

/** The SHA-256 of the JSON of the parses of `texts`. */
export function parseDigest(parse: (text: string) => ParseResult, texts: readonly string[]): string {
  const hash = createHash('sha256');
  for (const text of texts) hash.update(`${JSON.stringify(snapshot(parse(text)))}\n`);
  return hash.digest('hex');
}
