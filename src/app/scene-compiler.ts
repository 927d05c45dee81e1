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
}

let last: { text: string; scenePath: string; result: Promise<CompiledText> } | null = null;

/**
 * Compiles `text`, the scene at project path `scenePath` (texture paths resolve against its
 * folder). Asking again for the same text reuses the result, even one still loading.
 */
export function compileSceneText(text: string, scenePath: string): Promise<CompiledText> {
  if (last && last.text === text && last.scenePath === scenePath) return last.result;
  const result = compileNow(text, scenePath);
  last = { text, scenePath, result };
  return result;
}

/** Forgets the kept result, so the next compile loads failed textures again. */
export function forgetCompiled(): void {
  last = null;
}

async function compileNow(text: string, scenePath: string): Promise<CompiledText> {
  const parsed = parse(text);
  const textures = await loadBrowserTextures(textureRequests(parsed.ast), scenePath);
  const compiled = compile(parsed.ast, text, { textures });
  const diagnostics = [...parsed.diagnostics, ...compiled.diagnostics].sort((a, b) => a.from - b.from);
  if (hasErrors(diagnostics) || !compiled.scene) return { text, diagnostics, scene: null, packed: null };
  return { text, diagnostics, scene: compiled.scene, packed: packScene(compiled.scene) };
}
