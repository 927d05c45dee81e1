/**
 * Reads a scene file and takes it through the scene pipeline (`buildScene`), then packs it for
 * the worker pool, for Node hosts.
 */

import { readFile } from 'node:fs/promises';
import { buildScene, type Diagnostic, type Scene } from '../scene-lang/index.ts';
import { packForWorkers, type PackedScene } from '../tracer/index.ts';
import { loadTextures } from './textures.ts';

export interface LoadedScene {
  readonly source: string;
  readonly diagnostics: readonly Diagnostic[];
  readonly scene: Scene | null;
  readonly packed: PackedScene | null;
}

export async function loadSceneFile(file: string): Promise<LoadedScene> {
  const source = await readFile(file, 'utf8');
  return loadSceneText(source, file);
}

export async function loadSceneText(source: string, file: string): Promise<LoadedScene> {
  const built = await buildScene(source, file, loadTextures);
  return { source, diagnostics: built.diagnostics, scene: built.scene, packed: built.scene ? packForWorkers(built.scene) : null };
}
