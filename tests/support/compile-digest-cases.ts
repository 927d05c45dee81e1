/** The case generators of `compile-digests.ts`, from this tree. */

import { sphereSeriesScene } from '../../bench/sphere-series.ts';
import { seededRandom } from '../../scripts/support/seeded-random.ts';
import { BAD_INPUTS } from '../catalogue/bad-inputs.ts';
import { makeCase } from '../fuzz/mutate.ts';
import type { CaseHelpers } from './compile-digests.ts';
import { EditedScene } from './edited-scenes.ts';

/** A 2×1 texture whose first texel is the generated scenes' colour key (red). */
const TEXTURES = new Map([['a.png', { width: 2, height: 1, rgba: new Uint8Array([255, 0, 0, 255, 0, 90, 200, 255]) }]]);

export const caseHelpers: CaseHelpers = {
  badInputScenes: BAD_INPUTS.map((row) => row.scene),
  fuzzCase: makeCase,
  editedScene: (seed, count) => new EditedScene(seededRandom(seed), count),
  textures: TEXTURES,
  sphereSeries: sphereSeriesScene,
};
