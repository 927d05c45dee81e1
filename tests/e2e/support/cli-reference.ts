/** The CLI's image of a gallery scene, rendered in the test process with the CLI's own code path. */

import { fileURLToPath } from 'node:url';
import { loadSceneFile } from '../../../src/node/load-scene.ts';
import type { RgbaImage } from '../../../src/node/png.ts';
import { renderWithWorkers } from '../../../src/node/render-file.ts';

const SCENES = fileURLToPath(new URL('../../../scenes/', import.meta.url));

const renders = new Map<string, Promise<RgbaImage>>();

export function cliImage(scene: string): Promise<RgbaImage> {
  let image = renders.get(scene);
  if (!image) {
    image = (async () => {
      const loaded = await loadSceneFile(`${SCENES}${scene}.rt`);
      if (!loaded.packed) throw new Error(`scenes/${scene}.rt does not compile: ${loaded.diagnostics.map((d) => d.message).join('; ')}`);
      return (await renderWithWorkers(loaded.packed, 2)).image;
    })();
    renders.set(scene, image);
  }
  return image;
}

export const sceneFile = (scene: string) => `${SCENES}${scene}.rt`;
