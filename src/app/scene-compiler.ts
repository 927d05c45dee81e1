/**
 * Editor text → diagnostics and a scene, in the page, through the one scene pipeline
 * (`buildScene`) with the page's texture loader. The linter and the Ray Trace button share one
 * result per text, so a render never disagrees with the squiggles; only a render packs the scene.
 */

import { buildScene, type BuiltScene } from '../scene-lang/index.ts';
import { packForWorkers, type PackedScene } from '../tracer/index.ts';
import { loadBrowserTextures } from './browser-textures.ts';

export interface CompiledText extends BuiltScene {
  /** The scene packed for the workers, made on first use; null when there is any error. */
  packed(): PackedScene | null;
}

let last: { text: string; scenePath: string; result: Promise<CompiledText> } | null = null;

/**
 * Compiles `text`, the scene at project path `scenePath` (texture paths resolve against its
 * folder). Asking again for the same text reuses the result, even one still loading.
 */
export function compileSceneText(text: string, scenePath: string): Promise<CompiledText> {
  if (last && last.text === text && last.scenePath === scenePath) return last.result;
  const result = buildScene(text, scenePath, loadBrowserTextures).then(withPacking);
  const kept = { text, scenePath, result };
  last = kept;
  // A texture that failed may load next time (the file was added, the network came back).
  void result.then((compiled) => {
    if (compiled.textureFailed && last === kept) last = null;
  });
  return result;
}

function withPacking(built: BuiltScene): CompiledText {
  let packed: PackedScene | null | undefined;
  return {
    ...built,
    packed: () => (packed ??= built.scene ? packForWorkers(built.scene) : null),
  };
}
