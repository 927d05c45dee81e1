/**
 * The one text → scene pipeline that the CLI, the page and the tests share: parse, load the
 * textures and meshes the text names (through the host's loaders: files in Node, fetches in the
 * page), compile. Diagnostics of both stages come back together in text order. Packing for the tracer is
 * the next stage's business (`packScene`), done only when a scene is rendered: the language
 * worker builds each revision of the edited text for its diagnostics, and packs only for a render.
 */

import { compile } from './compile.ts';
import { assetRequests, type AssetRequest, type MeshLoad, type TextureLoad } from './asset-loads.ts';
import type { CompileCache } from './item-templates.ts';
import { hasErrors, type Diagnostic } from './diagnostics.ts';
import { parse } from './parse.ts';
import type { ParseResult } from './scene-parse.ts';
import type { Scene } from './scene-graph.ts';

/** Loads the files of `requests` for the scene at `scenePath` (paths resolve against its folder), by the path as written. */
export type AssetLoader<Load> = (requests: readonly AssetRequest[], scenePath: string) => Promise<ReadonlyMap<string, Load>>;
export type TextureLoader = AssetLoader<TextureLoad>;
export type MeshLoader = AssetLoader<MeshLoad>;

/** A host's loaders; a kind without one is not loaded (and the compiler says so where it is named). */
export interface AssetLoaders {
  readonly textures?: TextureLoader;
  readonly meshes?: MeshLoader;
}

export interface BuiltScene {
  readonly text: string;
  /** Parse and compile diagnostics together, in text order. */
  readonly diagnostics: readonly Diagnostic[];
  /** Null when there is any error. */
  readonly scene: Scene | null;
  /**
   * Milliseconds each stage took, for benchmarks and status lines; `textures` is the loading of
   * every file the text names, textures and meshes alike (they load at the same time).
   */
  readonly ms: { readonly parse: number; readonly textures: number; readonly compile: number };
}

/** Builds the scene of `text` with textures and meshes already at hand (none, by default). */
export function buildSceneWith(text: string, textures?: ReadonlyMap<string, TextureLoad>, meshes?: ReadonlyMap<string, MeshLoad>): BuiltScene {
  const started = performance.now();
  const parsed = parse(text);
  return compileParsed(text, parsed, { textures, meshes }, { parse: performance.now() - started, textures: 0 });
}

/** Builds the scene of `text`, the file at `scenePath`, loading its files with `loaders`. */
export function buildScene(text: string, scenePath: string, loaders?: AssetLoaders): Promise<BuiltScene> {
  const started = performance.now();
  const parsed = parse(text);
  return buildParsedScene(text, parsed, scenePath, loaders, performance.now() - started);
}

/** The files of `requests` through `load`, or none when there is no loader or nothing to load. */
async function loadAll<Load>(load: AssetLoader<Load> | undefined, requests: readonly AssetRequest[], scenePath: string) {
  return load && requests.length > 0 ? load(requests, scenePath) : undefined;
}

/**
 * Builds the scene of `text` from its parse (`msParse` took), loading its files with `loaders`;
 * `cache` carries unchanged item blocks' work over from the document's last build.
 */
export async function buildParsedScene(
  text: string,
  parsed: ParseResult,
  scenePath: string,
  loaders: AssetLoaders | undefined,
  msParse: number,
  cache?: CompileCache,
): Promise<BuiltScene> {
  const started = performance.now();
  const requests = assetRequests(parsed.ast);
  const [textures, meshes] = await Promise.all([
    loadAll(loaders?.textures, requests.textures, scenePath),
    loadAll(loaders?.meshes, requests.meshes, scenePath),
  ]);
  return compileParsed(text, parsed, { textures, meshes }, { parse: msParse, textures: performance.now() - started }, cache);
}

function compileParsed(
  text: string,
  parsed: ParseResult,
  loads: { textures?: ReadonlyMap<string, TextureLoad>; meshes?: ReadonlyMap<string, MeshLoad> },
  ms: { parse: number; textures: number },
  cache?: CompileCache,
): BuiltScene {
  const started = performance.now();
  const { textures, meshes } = loads;
  const compiled = compile(parsed.ast, text, { textures, meshes, cache });
  const diagnostics = [...parsed.diagnostics, ...compiled.diagnostics].sort((a, b) => a.from - b.from);
  const scene = hasErrors(diagnostics) ? null : compiled.scene;
  return { text, diagnostics, scene, ms: { ...ms, compile: performance.now() - started } };
}
