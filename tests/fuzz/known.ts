/**
 * Faults the fuzzer finds that are not fixed yet: each names its scene in tests/fuzz/known/ and a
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
 * None open. The first, a NaN colour from a repeated texture seen almost edge-on (its texel
 * coordinates past 1e17, where a repeat no longer lands inside the texture), was fixed in the
 * tracer and its scene is now a regression scene (tests/fuzz/regressions/). The exponential ray
 * tree (tests/fuzz/known/exponential-ray-tree.rt) is a hang the pool's deadline turns into a
 * failed render; see tests/unit/hung-worker.test.ts.
 */
export const KNOWN_FAULTS: readonly KnownFault[] = [];
