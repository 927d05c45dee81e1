/** The project's own scenes and their golden images, shared by the test and `npm run golden:update`. */

import { readdirSync } from 'node:fs';
import { join } from 'node:path';
import { isPathTraced, setSamplesPerPixel, type PackedScene } from '../../src/tracer/index.ts';
import { REPO_ROOT } from '../support/shared.ts';

export const SCENES_DIR = join(REPO_ROOT, 'scenes');
export const GOLDEN_DIR = join(REPO_ROOT, 'tests/golden');

/** Scene names (file names without `.rt`), sorted. */
export function sceneNames(): string[] {
  return readdirSync(SCENES_DIR)
    .filter((f) => f.endsWith('.rt'))
    .map((f) => f.slice(0, -3))
    .sort();
}

export const scenePath = (name: string) => join(SCENES_DIR, `${name}.rt`);
export const goldenPath = (name: string) => join(GOLDEN_DIR, `${name}.png`);

/**
 * Samples per pixel of a path traced scene's golden image: a few, so the test stays quick (the
 * page accumulates the scene's own `spp`). Every sample is deterministic, so a few pin the
 * integrator's bytes as well as many would.
 */
export const GOLDEN_SAMPLES_PER_PIXEL = 8;

/** `packed` made ready for its golden render (in place): a path traced scene's samples cut to `GOLDEN_SAMPLES_PER_PIXEL`. */
export function forGolden(packed: PackedScene): PackedScene {
  if (isPathTraced(packed)) setSamplesPerPixel(packed, GOLDEN_SAMPLES_PER_PIXEL);
  return packed;
}
