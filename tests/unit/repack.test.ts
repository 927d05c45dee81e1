import { describe, expect, it } from 'vitest';
import { CompileCache, compile, type Scene } from '../../src/scene-lang/index.ts';
import {
  packScene,
  packSharedScene,
  repackScene,
  repackSharedScene,
  sharedScenesAvailable,
  type PackedScene,
  type PackOptions,
} from '../../src/tracer/index.ts';
import { EditedScene } from '../support/edited-scenes.ts';
import { seededRandom } from '../../scripts/support/seeded-random.ts';

const bytes = (packed: PackedScene) => new Uint8Array(packed.buffer, packed.byteOffset, packed.byteLength);

/** Where two packed scenes first differ ('length' when their lengths do), or null when they are the same bytes. */
function firstDifference(a: PackedScene, b: PackedScene): number | 'length' | null {
  const [x, y] = [bytes(a), bytes(b)];
  if (x.length !== y.length) return 'length';
  for (let i = 0; i < x.length; i++) if (x[i] !== y[i]) return i;
  return null;
}

/** Two textures the generated scenes may use; the first has a texel of their colour key (red). */
const TEXTURES = new Map([['a.png', { width: 2, height: 1, rgba: new Uint8Array([255, 0, 0, 255, 0, 90, 200, 255]) }]]);

/** Edits a generated scene `steps` times, compiling each revision; calls `check` with each pair that builds. */
function forEachRevision(seed: number, count: number, steps: number, kind: 'colour' | 'move' | 'radius' | 'any', check: (before: Scene, after: Scene) => void) {
  const edited = new EditedScene(seededRandom(seed), count);
  const cache = new CompileCache();
  let before = compile(edited.ast, edited.text, { textures: TEXTURES, cache }).scene;
  for (let step = 0; step < steps; step++) {
    edited.edit(kind);
    const after = compile(edited.ast, edited.text, { textures: TEXTURES, cache }).scene;
    if (before && after) check(before, after);
    before = after ?? before;
  }
}

describe('repacking an edited scene', () => {
  for (const options of [{}, { hierarchy: false }] as PackOptions[]) {
    it(`gives exactly the bytes of a fresh pack after random edits (hierarchy ${options.hierarchy ?? true})`, () => {
      let copied = 0;
      let previous: { scene: Scene; packed: PackedScene } | null = null;
      forEachRevision(11, 150, 80, 'any', (before, after) => {
        // Repack from the previous repack, as a host would, edit after edit.
        if (previous?.scene !== before) previous = { scene: before, packed: packScene(before, options) };
        const repacked = repackScene(previous, after, options);
        expect(firstDifference(repacked, packScene(after, options))).toBeNull();
        if (repacked.rewrittenItems !== null) copied++;
        previous = { scene: after, packed: repacked };
      });
      // Many edits change no world box (and a flat list depends on none), so the buffer is copied.
      expect(copied).toBeGreaterThan(options.hierarchy === false ? 50 : 15);
    });
  }

  it('rewrites one record and keeps the hierarchy for a change of colour', () => {
    forEachRevision(12, 120, 10, 'colour', (before, after) => {
      const repacked = repackScene({ scene: before, packed: packScene(before) }, after);
      // A colour edit of a grouped item changes each of its copies.
      expect(repacked.rewrittenItems).toBeGreaterThanOrEqual(1);
      expect(repacked.rewrittenItems).toBeLessThanOrEqual(2);
      expect(firstDifference(repacked, packScene(after))).toBeNull();
    });
  });

  it('refits the hierarchy for a move that leaves its splits as they were, and packs afresh for one that does not', () => {
    let refitted = 0;
    let afresh = 0;
    forEachRevision(13, 120, 40, 'move', (before, after) => {
      const repacked = repackScene({ scene: before, packed: packScene(before) }, after);
      if (repacked.rewrittenItems === null) afresh++;
      else refitted++;
      expect(firstDifference(repacked, packScene(after))).toBeNull();
    });
    // A move across the scene changes some split; one within a leaf's neighbourhood does not.
    expect(refitted).toBeGreaterThan(0);
    expect(afresh).toBeGreaterThan(0);
  });

  it('keeps the hierarchy, refitted, for most changes of radius, which move no sphere\'s centre', () => {
    let kept = 0;
    let revisions = 0;
    forEachRevision(16, 120, 12, 'radius', (before, after) => {
      const repacked = repackScene({ scene: before, packed: packScene(before) }, after);
      expect(firstDifference(repacked, packScene(after))).toBeNull();
      if (repacked.rewrittenItems !== null) kept++;
      revisions++;
    });
    // A cut shape's box centre can move with its radius (a limit cuts one side of it).
    expect(kept).toBeGreaterThan(revisions / 2);
  });

  it('packs afresh when the item count changes', () => {
    const scene = (count: number) => {
      const edited = new EditedScene(seededRandom(14), count);
      return compile(edited.ast, edited.text, { textures: TEXTURES }).scene!;
    };
    const [before, after] = [scene(20), scene(19)];
    const repacked = repackScene({ scene: before, packed: packScene(before) }, after);
    expect(repacked.rewrittenItems).toBeNull();
    expect(firstDifference(repacked, packScene(after))).toBeNull();
  });

  it.skipIf(!sharedScenesAvailable())('gives exactly the bytes of a fresh pack into shared memory', () => {
    let previous: { scene: Scene; packed: PackedScene } | null = null;
    forEachRevision(15, 100, 30, 'any', (before, after) => {
      if (previous?.scene !== before) previous = { scene: before, packed: packSharedScene(before) };
      const repacked = repackSharedScene(previous, after);
      expect(repacked.buffer).toBeInstanceOf(SharedArrayBuffer);
      expect(firstDifference(repacked, packSharedScene(after))).toBeNull();
      previous = { scene: after, packed: repacked };
    });
  });
});
