/**
 * `npm run golden:update [NAME…]`: re-renders the project's scenes with the CLI engine and
 * rewrites their golden PNGs. Run it after a deliberate change to what a scene should look like,
 * look at every changed image, and commit them with the change that caused them.
 */

import { writeFile } from 'node:fs/promises';
import { formatDiagnostic, hasErrors } from '../../src/scene-lang/index.ts';
import { loadSceneFile } from '../../src/node/load-scene.ts';
import { encodePng } from '../../src/node/png.ts';
import { renderWithWorkers } from '../../src/node/render-file.ts';
import { defaultWorkerCount } from '../../src/node/node-pool.ts';
import { forGolden, goldenPath, sceneNames, scenePath } from './goldens.ts';

const names = process.argv.length > 2 ? process.argv.slice(2) : sceneNames();
let failed = 0;
for (const name of names) {
  const loaded = await loadSceneFile(scenePath(name));
  for (const d of loaded.diagnostics) console.error(formatDiagnostic(scenePath(name), d));
  if (hasErrors(loaded.diagnostics) || !loaded.packed) {
    failed++;
    continue;
  }
  const result = await renderWithWorkers(forGolden(loaded.packed), defaultWorkerCount());
  await writeFile(goldenPath(name), encodePng(result.image));
  console.log(`${goldenPath(name)}: ${result.image.width}×${result.image.height}, ${result.msTotal.toFixed(0)} ms`);
}
process.exitCode = failed ? 1 : 0;
