/**
 * Faults the fuzzer finds that are not fixed yet: each names its scene (kept in tests/fuzz/known/) and a
 * test that tells a case of it from any other fault, so the fixed-seed round still fails on
 * everything else.
 */

import type { FuzzFailure } from './fuzz.ts';

export interface KnownFault {
  readonly name: string;
  readonly scene: string;
  /** True when this fault, and no other, explains the failure. */
  explains(failure: FuzzFailure): boolean;
}

/**
 * None open. Both faults found so far were fixed in the tracer, and their scenes are regression
 * scenes (tests/fuzz/regressions/): a NaN colour from a repeated texture seen almost edge-on, and
 * a ray tree that doubled at every bounce.
 */
export const KNOWN_FAULTS: readonly KnownFault[] = [];
