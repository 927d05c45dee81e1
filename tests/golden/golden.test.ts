/**
 * The project's scenes rendered by the CLI engine must equal their golden PNGs exactly, pixel for
 * pixel. When a change is meant to alter an image, run `npm run golden:update` and review it.
 */

import { existsSync, readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { loadSceneFile } from '../../src/node/load-scene.ts';
import { defaultWorkerCount } from '../../src/node/node-pool.ts';
import { compareImages } from '../../src/node/image-compare.ts';
import { decodePng } from '../../src/node/png.ts';
import { renderWithWorkers } from '../../src/node/render-file.ts';
import { forGolden, goldenPath, sceneNames, scenePath } from './goldens.ts';

const MIN_SCENES = 12;
const names = sceneNames();

describe('golden images of the project\'s scenes', () => {
  it(`has at least ${MIN_SCENES} scenes, each with a golden image`, () => {
    expect(names.length).toBeGreaterThanOrEqual(MIN_SCENES);
    expect(names.filter((name) => !existsSync(goldenPath(name)))).toEqual([]);
  });

  it.each(names)('%s renders exactly its golden image', async (name) => {
    const loaded = await loadSceneFile(scenePath(name));
    expect(loaded.diagnostics.filter((d) => d.severity === 'error')).toEqual([]);
    const { image } = await renderWithWorkers(forGolden(loaded.packed!), defaultWorkerCount());
    const golden = decodePng(readFileSync(goldenPath(name)));
    expect([image.width, image.height]).toEqual([golden.width, golden.height]);
    // The comparison of `rt-render check` at its strictest (threshold 0: every channel equal).
    const { differing, maxDelta } = compareImages(image, golden, 0);
    expect(differing, `${name}: ${differing} pixels differ from ${goldenPath(name)} (by up to ${maxDelta})`).toBe(0);
  });
});
