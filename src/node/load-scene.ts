/**
 * Reads a scene file and takes it through the scene pipeline (`buildScene`), then packs it for
 * the worker pool, for Node hosts.
 */

import { readFile } from 'node:fs/promises';
import { buildScene, type Diagnostic, type Scene } from '../scene-lang/index.ts';
import { packForWorkers, type PackedScene } from '../tracer/index.ts';
import { loadMeshes } from '../meshes/node-meshes.ts';
import { loadTextures } from '../textures/node-textures.ts';

export interface LoadedScene {
  readonly source: string;
  readonly diagnostics: readonly Diagnostic[];
  readonly scene: Scene | null;
  readonly packed: PackedScene | null;
  /** Milliseconds per stage: reading the file, parsing, loading textures and meshes, compiling, packing (with the hierarchy). */
  readonly ms: { readonly read: number; readonly parse: number; readonly textures: number; readonly compile: number; readonly pack: number };
}

export async function loadSceneFile(file: string): Promise<LoadedScene> {
  const started = performance.now();
  const source = await readFile(file, 'utf8');
  const loaded = await loadSceneText(source, file);
  return { ...loaded, ms: { ...loaded.ms, read: performance.now() - started - sumOfStages(loaded.ms) } };
}

/** `textureRoots`: when given, the only folders textures and meshes are read from (see `loadNodeAssets`). */
export async function loadSceneText(source: string, file: string, textureRoots?: readonly string[]): Promise<LoadedScene> {
  const built = await buildScene(source, file, {
    textures: (requests, scenePath) => loadTextures(requests, scenePath, textureRoots),
    meshes: (requests, scenePath) => loadMeshes(requests, scenePath, textureRoots),
  });
  const started = performance.now();
  const packed = built.scene ? packForWorkers(built.scene) : null;
  const ms = { read: 0, ...built.ms, pack: performance.now() - started };
  return { source, diagnostics: built.diagnostics, scene: built.scene, packed, ms };
}

const sumOfStages = (ms: LoadedScene['ms']) => ms.parse + ms.textures + ms.compile + ms.pack;
