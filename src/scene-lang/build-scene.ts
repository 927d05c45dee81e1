/**
 * The one text → scene pipeline that the CLI, the page and the tests share: parse, load the
 * textures the text names (through the host's loader: files in Node, fetches in the page),
 * compile. Diagnostics of both stages come back together in text order. Packing for the tracer is
 * the next stage's business (`packScene`), done only when a scene is rendered: the language
 * worker builds each revision of the edited text for its diagnostics, and packs only for a render.
 */

import { compile, textureRequests, type CompileCache, type TextureLoad, type TextureRequest } from './compile.ts';
import { hasErrors, type Diagnostic } from './diagnostics.ts';
import { parse, type ParseResult } from './parse.ts';
import type { Scene } from './scene.ts';

/** Loads the textures of `requests` for the scene at `scenePath` (paths resolve against its folder). */
export type TextureLoader = (requests: readonly TextureRequest[], scenePath: string) => Promise<ReadonlyMap<string, TextureLoad>>;

export interface BuiltScene {
  readonly text: string;
  /** Parse and compile diagnostics together, in text order. */
  readonly diagnostics: readonly Diagnostic[];
  /** Null when there is any error. */
  readonly scene: Scene | null;
  /** Some texture could not be loaded (the compiler reported it on its `tex` line as a warning). */
  readonly textureFailed: boolean;
  /** Milliseconds each stage took, for benchmarks and status lines. */
  readonly ms: { readonly parse: number; readonly textures: number; readonly compile: number };
}

/** Builds the scene of `text` with textures already at hand (none, by default). */
export function buildSceneWith(text: string, textures?: ReadonlyMap<string, TextureLoad>): BuiltScene {
  const started = performance.now();
  const parsed = parse(text);
  return compileParsed(text, parsed, textures, { parse: performance.now() - started, textures: 0 });
}

/** Builds the scene of `text`, the file at `scenePath`, loading its textures with `loadTextures`. */
export function buildScene(text: string, scenePath: string, loadTextures?: TextureLoader): Promise<BuiltScene> {
  const started = performance.now();
  const parsed = parse(text);
  return buildParsedScene(text, parsed, scenePath, loadTextures, performance.now() - started);
}

/**
 * Builds the scene of `text` from its parse (`msParse` took), loading its textures with
 * `loadTextures`; `cache` carries unchanged item blocks' work over from the document's last build.
 */
export async function buildParsedScene(
  text: string,
  parsed: ParseResult,
  scenePath: string,
  loadTextures: TextureLoader | undefined,
  msParse: number,
  cache?: CompileCache,
): Promise<BuiltScene> {
  const started = performance.now();
  const requests = textureRequests(parsed.ast);
  const textures = loadTextures && requests.length > 0 ? await loadTextures(requests, scenePath) : undefined;
  return compileParsed(text, parsed, textures, { parse: msParse, textures: performance.now() - started }, cache);
}

function compileParsed(
  text: string,
  parsed: ParseResult,
  textures: ReadonlyMap<string, TextureLoad> | undefined,
  ms: { parse: number; textures: number },
  cache?: CompileCache,
): BuiltScene {
  const started = performance.now();
  const compiled = compile(parsed.ast, text, { textures, cache });
  const diagnostics = [...parsed.diagnostics, ...compiled.diagnostics].sort((a, b) => a.from - b.from);
  const textureFailed = textures !== undefined && [...textures.values()].some((load) => 'error' in load);
  const scene = hasErrors(diagnostics) ? null : compiled.scene;
  return { text, diagnostics, scene, textureFailed, ms: { ...ms, compile: performance.now() - started } };
}
