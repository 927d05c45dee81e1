/** Builds scenes from text for tests, through the one scene pipeline, then packs them. */

import { buildSceneWith, type Diagnostic, type Scene, type TextureLoad } from '../../src/scene-lang/index.ts';
import { packScene, type PackedScene } from '../../src/tracer/index.ts';

export interface BuiltScene {
  readonly diagnostics: readonly Diagnostic[];
  readonly scene: Scene | null;
  readonly packed: PackedScene | null;
}

export function build(text: string, textures?: Map<string, TextureLoad>): BuiltScene {
  const built = buildSceneWith(text, textures);
  return { diagnostics: built.diagnostics, scene: built.scene, packed: built.scene ? packScene(built.scene) : null };
}

/** Like `build`, but fails the test on any error. */
export function buildClean(text: string, textures?: Map<string, TextureLoad>): { scene: Scene; packed: PackedScene; diagnostics: readonly Diagnostic[] } {
  const built = build(text, textures);
  if (!built.scene || !built.packed) {
    throw new Error(`scene has errors:\n${built.diagnostics.map((d) => `${d.line}:${d.column} ${d.message}`).join('\n')}`);
  }
  return { scene: built.scene, packed: built.packed, diagnostics: built.diagnostics };
}

/** Just the messages with their positions, for compact assertions. */
export const located = (diagnostics: readonly Diagnostic[]) =>
  diagnostics.map((d) => `${d.severity} ${d.line}:${d.column}-${d.endColumn} ${d.message}`);
