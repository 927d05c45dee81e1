/**
 * The project's scenes rendered by the CLI engine must equal their golden PNGs exactly, pixel for
 * pixel. When a change is meant to alter an image, run `npm run golden:update` and review it.
 */

import { existsSync, readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { loadSceneFile } from '../../src/node/load-scene.ts';
import { defaultWorkerCount } from '../../src/node/node-pool.ts';
import { decodePng } from '../../src/node/png.ts';
import { renderWithWorkers } from '../../src/node/render-file.ts';
import { goldenPath, sceneNames, scenePath } from './goldens.ts';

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
    const { image } = await renderWithWorkers(loaded.packed!, defaultWorkerCount());
    const golden = decodePng(readFileSync(goldenPath(name)));
    expect([image.width, image.height]).toEqual([golden.width, golden.height]);
    let differing = 0;
    for (let i = 0; i < golden.data.length; i++) if (image.data[i] !== golden.data[i]) differing++;
    expect(differing, `${name}: ${differing} bytes differ from ${goldenPath(name)}`).toBe(0);
  });
});
