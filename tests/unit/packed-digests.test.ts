/**
 * The packed buffers of varied scenes pinned to exact bytes (`tests/support/packed-digests.ts`):
 * a repack is held to a fresh pack (`repack.test.ts`) and the images to their digests, but the
 * packer itself is held here to the bytes it wrote before it was made faster, hierarchy and all.
 */

import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { packScene } from '../../src/tracer/index.ts';
import { PACKED_DIGESTS_FILE, packedCases, packedDigest, type PackedDigest } from '../support/packed-digests.ts';
import { corpusSkipReason } from '../support/shared.ts';

const frozen = (JSON.parse(readFileSync(PACKED_DIGESTS_FILE, 'utf8')) as { digests: Record<string, PackedDigest> }).digests;
const skip = corpusSkipReason();
if (skip) console.warn(`the corpus's packed digests skipped: ${skip}`);
const cases = await packedCases();

describe('the packed bytes of varied scenes', () => {
  it('are the cases the digests were frozen for, no more and no fewer', () => {
    const expected = Object.keys(frozen).filter((name) => !skip || !name.startsWith('corpus/'));
    expect([...cases.keys()].sort()).toEqual(expected.sort());
  });

  it.each([...cases.keys()])('%s packs to the frozen bytes', async (name) => {
    expect(packedDigest(packScene, await cases.get(name)!())).toEqual(frozen[name]);
  });
});
