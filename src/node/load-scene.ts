/**
 * Reads a scene file and takes it through parse → textures → compile → pack, for Node hosts.
 */

import { readFile } from 'node:fs/promises';
import { compile, hasErrors, parse, textureRequests, type Diagnostic, type Scene } from '../scene-lang/index.ts';
import { packScene, type PackedScene } from '../tracer/index.ts';
import { loadTextures } from './textures.ts';

export interface LoadedScene {
  readonly source: string;
  readonly diagnostics: Diagnostic[];
  readonly scene: Scene | null;
  readonly packed: PackedScene | null;
}

export async function loadSceneFile(file: string): Promise<LoadedScene> {
  const source = await readFile(file, 'utf8');
  return loadSceneText(source, file);
}

/** `textureRoots`: when given, the only folders textures are read from (see `loadTextures`). */
export async function loadSceneText(source: string, file: string, textureRoots?: readonly string[]): Promise<LoadedScene> {
  const parsed = parse(source);
  const textures = await loadTextures(textureRequests(parsed.ast), file, textureRoots);
  const compiled = compile(parsed.ast, source, { textures });
  const diagnostics = [...parsed.diagnostics, ...compiled.diagnostics].sort((a, b) => a.from - b.from);
  if (hasErrors(diagnostics) || !compiled.scene) return { source, diagnostics, scene: null, packed: null };
  return { source, diagnostics, scene: compiled.scene, packed: packScene(compiled.scene) };
}
