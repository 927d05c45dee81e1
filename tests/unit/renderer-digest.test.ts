/**
 * The renderer digest of a shard part (`rendererDigest`, `src/node/part-file.ts`) must change
 * whenever the build would cut a frame into other tiles, walk a tile's samples in another order,
 * or paint and resolve them into other bytes: parts of two such builds must not merge. The
 * constants are digested as they are; the code is digested by its version numbers
 * (`PLAN_VERSION`, `RESOLVE_VERSION`), and this file pins what that code gives to those
 * numbers. When a pin fails because the plan or the resolve was changed on purpose, bump the
 * version and replace the pinned fingerprint with the one the failure prints, in one commit.
 */

import { createHash } from 'node:crypto';
import { describe, expect, it } from 'vitest';
import { rendererDigest, rendererFacts } from '../../src/node/part-file.ts';
import { PASS_SIZES, PLAN_VERSION, RESOLVE_VERSION, SAMPLE_BYTES, SampleImage, TILE_SAMPLES, forEachSample, planTiles, resolvePixels, sampleCount } from '../../src/tracer/index.ts';
import { REFINE_TILE_SIDE } from '../../src/tracer/layout.ts';

/** What `PLAN_VERSION` and `RESOLVE_VERSION` stand for: the fingerprints below, taken with them. */
const PINNED = {
  plan: { version: 1, fingerprint: 'a0c04e91384ccbfb85ae3c98ecbd81456257f74a2b0afe559c3f5d0490a7a8f2' },
  resolve: { version: 1, fingerprint: '3df22d783bfd0f5abab39cc37af504b07407aebf0fcb9834641282f28e48cf1e' },
};

/** Buffers of odd and even sizes, smaller and larger than every tile side, with and without the refine pass. */
const BUFFERS: readonly [number, number][] = [
  [1, 1],
  [33, 17],
  [100, 70],
  [640, 480],
  [1333, 777],
];

/** The SHA-256 of every tile of the plans and of every sample each tile walks, in order. */
function planFingerprint(): string {
  const hash = createHash('sha256');
  const walk = new Int32Array(2 * 4096);
  for (const [width, height] of BUFFERS) {
    for (const refine of [false, true]) {
      const plan = planTiles(width, height, refine);
      hash.update(`${width}x${height}${refine ? 'r' : ''}:${plan.length}|`);
      for (const tile of plan) {
        hash.update(`${tile.pass},${tile.x0},${tile.y0},${tile.x1},${tile.y1},${sampleCount(tile)};`);
        let n = 0;
        forEachSample(tile, (x, y) => {
          walk[n++] = x;
          walk[n++] = y;
          if (n === walk.length) {
            hash.update(walk);
            n = 0;
          }
        });
        hash.update(walk.subarray(0, n));
      }
    }
  }
  return hash.digest('hex');
}

/** A deterministic byte stream (xorshift32), for samples with every value. */
function bytes(length: number, seed: number): Uint8Array {
  const out = new Uint8Array(length);
  let state = seed >>> 0 || 1;
  for (let i = 0; i < length; i++) {
    state ^= state << 13;
    state ^= state >>> 17;
    state ^= state << 5;
    out[i] = state & 0xff;
  }
  return out;
}

/**
 * The SHA-256 of images painted from made-up samples and resolved at several supersamplings:
 * tiles in plan order, and in reverse (a finer pass painted before a coarser one), with and
 * without the refine pass.
 */
function resolveFingerprint(): string {
  const hash = createHash('sha256');
  const shown = { width: 40, height: 30 };
  for (const supersample of [0.5, 1, 2, 3]) {
    const bufferWidth = Math.ceil(shown.width * supersample);
    const bufferHeight = Math.ceil(shown.height * supersample);
    for (const refine of [false, true]) {
      for (const reversed of [false, true]) {
        const plan = planTiles(bufferWidth, bufferHeight, refine);
        const image = new SampleImage(bufferWidth, bufferHeight);
        const order = reversed ? [...plan.keys()].reverse() : [...plan.keys()];
        for (const i of order) image.paintTile(plan[i], bytes(sampleCount(plan[i]) * SAMPLE_BYTES, i + 1));
        const out = new Uint8Array(shown.width * shown.height * 4);
        resolvePixels(image, supersample, shown.width, shown.height, out);
        hash.update(out);
        // A byte-aligned output takes the other path of resolvePixels, which must agree.
        const unaligned = new Uint8Array(out.length + 1);
        resolvePixels(image, supersample, shown.width, shown.height, unaligned.subarray(1));
        expect(Buffer.from(unaligned.subarray(1)).equals(Buffer.from(out))).toBe(true);
      }
    }
  }
  return hash.digest('hex');
}

describe('the renderer digest of a shard part', () => {
  it('digests the plan constants and the versions of the plan and of the resolve', () => {
    expect(JSON.parse(rendererFacts())).toEqual({ PASS_SIZES, TILE_SAMPLES, REFINE_TILE_SIDE, PLAN_VERSION, RESOLVE_VERSION });
  });

  it('changes when a plan constant or a version changes', () => {
    const before = rendererDigest();
    for (const constants of [PASS_SIZES, TILE_SAMPLES] as number[][]) {
      const kept = constants[1];
      constants[1] = kept + 1;
      try {
        expect(rendererDigest()).not.toBe(before);
      } finally {
        constants[1] = kept;
      }
    }
    expect(rendererDigest()).toBe(before);
  });

  it(`pins the plan's tiles and walk to PLAN_VERSION ${PLAN_VERSION}`, () => {
    // On failure: the plan changed; bump PLAN_VERSION and pin the fingerprint received.
    expect({ version: PLAN_VERSION, fingerprint: planFingerprint() }).toEqual(PINNED.plan);
  });

  it(`pins painting and resolving to RESOLVE_VERSION ${RESOLVE_VERSION}`, () => {
    // On failure: painting or resolving changed; bump RESOLVE_VERSION and pin the fingerprint received.
    expect({ version: RESOLVE_VERSION, fingerprint: resolveFingerprint() }).toEqual(PINNED.resolve);
  });
});
