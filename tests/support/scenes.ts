/** Builds scenes from text for tests: parse → compile → pack, with diagnostics of both stages. */

import { compile, parse, type Diagnostic, type Scene, type TextureLoad } from '../../src/scene-lang/index.ts';
import { packScene, type PackedScene } from '../../src/tracer/index.ts';

export interface BuiltScene {
  readonly diagnostics: Diagnostic[];
  readonly scene: Scene | null;
  readonly packed: PackedScene | null;
}

export function build(text: string, textures?: Map<string, TextureLoad>): BuiltScene {
  const parsed = parse(text);
  const compiled = compile(parsed.ast, text, { textures });
  const diagnostics = [...parsed.diagnostics, ...compiled.diagnostics];
  const scene = diagnostics.some((d) => d.severity === 'error') ? null : compiled.scene;
  return { diagnostics, scene, packed: scene ? packScene(scene) : null };
}

/** Like `build`, but fails the test on any error. */
export function buildClean(text: string, textures?: Map<string, TextureLoad>): { scene: Scene; packed: PackedScene; diagnostics: Diagnostic[] } {
  const built = build(text, textures);
  if (!built.scene || !built.packed) {
    throw new Error(`scene has errors:\n${built.diagnostics.map((d) => `${d.line}:${d.column} ${d.message}`).join('\n')}`);
  }
  return { scene: built.scene, packed: built.packed, diagnostics: built.diagnostics };
}

/** Just the messages with their positions, for compact assertions. */
export const located = (diagnostics: readonly Diagnostic[]) =>
  diagnostics.map((d) => `${d.severity} ${d.line}:${d.column}-${d.endColumn} ${d.message}`);
