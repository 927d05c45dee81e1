/**
 * Faults the fuzzer finds whose fix belongs to code this branch must not change (src/tracer is
 * being rewritten): each names its scene in tests/fuzz/known/ and a test that tells a case of it
 * from any other fault, so the fixed-seed round still fails on everything else.
 */

import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { REPO_ROOT } from '../support/shared.ts';
import type { FuzzFailure } from './fuzz.ts';
import { checkCase } from './pipeline.ts';

export interface KnownFault {
  readonly name: string;
  readonly scene: string;
  /** True when this fault, and no other, explains the failure. */
  explains(failure: FuzzFailure): boolean;
}

const sceneText = (name: string) => readFileSync(join(REPO_ROOT, 'tests/fuzz/known', `${name}.rt`), 'utf8');

export const KNOWN_FAULTS: readonly KnownFault[] = [
  {
    name: 'grazing-repeated-texture',
    scene: sceneText('grazing-repeated-texture'),
    // A NaN colour that goes away when no texture repeats is the texel lookup's.
    explains: (failure) =>
      failure.fault.kind === 'colour' && /\btex_rep\s+1\b/.test(failure.text) && checkCase(failure.text.replace(/\b(tex_rep\s+)1\b/g, '$10')) === null,
  },
];
