/**
 * Every scene of the 2012 program, rendered by our CLI engine and compared with that program's
 * own render: at least 99% of pixels within 8/255 on every channel (the corpus README's rule).
 */

import { readFileSync, readdirSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { parse } from '../../src/scene-lang/index.ts';
import { loadSceneFile } from '../../src/node/load-scene.ts';
import { defaultWorkerCount } from '../../src/node/node-pool.ts';
import { decodePng } from '../../src/node/png.ts';
import { renderWithWorkers } from '../../src/node/render-file.ts';
import { agreement } from '../../scripts/support/image-compare.ts';
import { CORPUS_DIR, corpusSkipReason } from '../support/shared.ts';

const REQUIRED_SHARE = 0.99;
/**
 * Named deviations from the 99% bar, each with its reason.
 * portal: rays leaving the floor portal meet the left wall at whole-number coordinates, so about
 * 1% of the image is texel-edge ties that the 2012 program's 32-bit floats settle differently
 * from our 64-bit ones; the corpus README sets its bar at 98%.
 */
const DEVIATIONS: Record<string, { share: number; reason: string }> = {
  portal: { share: 0.98, reason: 'texel-edge ties on the wall seen through the floor portal (32- vs 64-bit floats)' },
};
const EXPECTED_SCENES = 24;

const skip = corpusSkipReason();
if (skip) console.warn(`corpus tests skipped: ${skip}`);
const names = skip ? [] : readdirSync(join(CORPUS_DIR, 'scenes')).filter((f) => f.endsWith('.rt')).map((f) => f.slice(0, -3)).sort();

describe.skipIf(skip !== null)(`the 2012 corpus${skip ? ` (skipped: ${skip})` : ''}`, () => {
  it(`has all ${EXPECTED_SCENES} scenes with their references`, () => {
    expect(names).toHaveLength(EXPECTED_SCENES);
  });

  it.each(names)('%s parses with no error', (name) => {
    const { diagnostics } = parse(readFileSync(join(CORPUS_DIR, 'scenes', `${name}.rt`), 'utf8'));
    expect(diagnostics.filter((d) => d.severity === 'error')).toEqual([]);
  });

  it.each(names)('%s agrees with the 2012 render', async (name) => {
    const loaded = await loadSceneFile(join(CORPUS_DIR, 'scenes', `${name}.rt`));
    expect(loaded.diagnostics.filter((d) => d.severity === 'error')).toEqual([]);
    const { image } = await renderWithWorkers(loaded.packed!, defaultWorkerCount());
    const reference = decodePng(readFileSync(join(CORPUS_DIR, 'ref', `${name}.png`)));
    const result = agreement(image, reference);
    const bar = DEVIATIONS[name]?.share ?? REQUIRED_SHARE;
    expect(result.share, `${name}: ${result.differing} of ${result.total} pixels differ by more than 8/255`).toBeGreaterThanOrEqual(bar);
  });
});
