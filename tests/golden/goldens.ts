/** The project's own scenes and their golden images, shared by the test and `npm run golden:update`. */

import { readdirSync } from 'node:fs';
import { join } from 'node:path';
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
