/** The project's own scenes together use every key of the language, read with the real parser. */

import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { KEYS, parse } from '../../src/scene-lang/index.ts';
import { loadSceneFile } from '../../src/node/load-scene.ts';
import { sceneNames, scenePath } from '../golden/goldens.ts';

describe('the project\'s scenes', () => {
  const used = new Set<string>();
  for (const name of sceneNames()) {
    const { ast } = parse(readFileSync(scenePath(name), 'utf8'));
    for (const block of ast.blocks) for (const entry of block.entries) if (entry.valid) used.add(`${block.name}.${entry.key}`);
  }

  it('use every key of the key table at least once', () => {
    expect(KEYS.map((spec) => `${spec.block}.${spec.key}`).filter((key) => !used.has(key))).toEqual([]);
  });

  it('parse with no errors', () => {
    for (const name of sceneNames()) {
      const { diagnostics } = parse(readFileSync(scenePath(name), 'utf8'));
      expect(diagnostics.filter((d) => d.severity === 'error'), name).toEqual([]);
    }
  });

  // A gallery scene opens with its problems listed under the image: a shipped one has none, so a
  // new user never takes a deliberate warning for something they broke (bad inputs are in
  // tests/catalogue/bad-inputs.ts instead).
  it('compile with no warnings, textures and meshes loaded', async () => {
    for (const name of sceneNames()) {
      const { diagnostics } = await loadSceneFile(scenePath(name));
      expect(diagnostics.map((d) => `${d.line}:${d.column} ${d.message}`), name).toEqual([]);
    }
  }, 60_000);
});
