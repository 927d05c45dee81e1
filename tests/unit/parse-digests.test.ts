/**
 * The parser's output pinned: every case of `tests/support/parse-digests.ts` (scenes, malformed
 * texts, fuzzed and generated ones) must parse to the blocks, entries, spans and diagnostics whose
 * digests were frozen in `tests/support/parse-digests.json` (see `scripts/parse-digests.ts`).
 */

import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { parse } from '../../src/scene-lang/index.ts';
import { PARSE_DIGESTS_FILE, parseCases, parseDigest } from '../support/parse-digests.ts';
import { corpusPresent } from '../support/shared.ts';

const frozen = (JSON.parse(readFileSync(PARSE_DIGESTS_FILE, 'utf8')) as { digests: Record<string, string> }).digests;
const cases = parseCases();

describe('the parser', () => {
  it('is pinned for every case, and every pinned case is made (the corpus\'s when it is present)', () => {
    const pinned = Object.keys(frozen).filter((name) => corpusPresent || !name.startsWith('corpus/'));
    expect(Object.keys(cases).sort()).toEqual(pinned.sort());
  });

  it.each(Object.keys(cases))('reads %s as at the frozen digest', (name) => {
    expect(parseDigest(parse, cases[name])).toBe(frozen[name]);
  });
});
