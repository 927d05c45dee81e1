/**
 * Editor text → diagnostics and a packed scene, in the page: parse, load the textures it names,
 * compile, pack — the same stages as the CLI's `loadSceneText`. The linter and the Ray Trace
 * button share one result per text, so a render never disagrees with the squiggles.
 */

import { compile, hasErrors, parse, textureRequests, type Diagnostic, type Scene } from '../scene-lang/index.ts';
import { packScene, type PackedScene } from '../tracer/index.ts';
import { loadBrowserTextures } from './browser-textures.ts';

export interface CompiledText {
  readonly text: string;
  /** Parse and compile diagnostics together, in text order. */
  readonly diagnostics: readonly Diagnostic[];
  /** Null when there is any error. */
  readonly scene: Scene | null;
  readonly packed: PackedScene | null;
  /** Some texture could not be loaded (the compiler reported it on its `tex` line). */
  readonly textureFailed: boolean;
}

let last: { text: string; scenePath: string; result: Promise<CompiledText> } | null = null;

/**
 * Compiles `text`, the scene at project path `scenePath` (texture paths resolve against its
 * folder). Asking again for the same text reuses the result, even one still loading.
 */
export function compileSceneText(text: string, scenePath: string): Promise<CompiledText> {
  if (last && last.text === text && last.scenePath === scenePath) return last.result;
  const result = compileNow(text, scenePath);
  const kept = { text, scenePath, result };
  last = kept;
  // A texture that failed may load next time (the file was added, the network came back).
  void result.then((compiled) => {
    if (compiled.textureFailed && last === kept) last = null;
  });
  return result;
}

async function compileNow(text: string, scenePath: string): Promise<CompiledText> {
  const parsed = parse(text);
  const textures = await loadBrowserTextures(textureRequests(parsed.ast), scenePath);
  const compiled = compile(parsed.ast, text, { textures });
  const diagnostics = [...parsed.diagnostics, ...compiled.diagnostics].sort((a, b) => a.from - b.from);
  const textureFailed = [...textures.values()].some((load) => 'error' in load);
  if (hasErrors(diagnostics) || !compiled.scene) return { text, diagnostics, scene: null, packed: null, textureFailed };
  return { text, diagnostics, scene: compiled.scene, packed: packScene(compiled.scene), textureFailed };
}
