/**
 * The files a scene names (textures, meshes): the requests its host loads before compiling, what
 * a load gives, and how the compiler attaches the loads to the items that name them.
 */

import { ParsedBlock, keyIdOf, lastEntry, type Entry, type SceneAst, type Span } from './ast.ts';
import type { DiagnosticSink } from './diagnostics.ts';
import { SHAPE_TYPES } from './keys.ts';
import { MAX_MESH_TRIANGLES, MAX_TEXTURE_SIDE, type SceneItems, type SceneMesh, type SceneTexture, type Texture, type TriangleMesh } from './scene-graph.ts';
import type { BlockReader } from './block-reader.ts';
import { MESH, Mentions } from './item-keys.ts';
import type { ItemTemplates } from './item-templates.ts';

/** What a host found when it tried to load a texture: the image, or why there is none. */
export type TextureLoad = Texture | { readonly error: string };

/** A problem in a mesh file: where in the file (line 0 for the file as a whole) and what. */
export interface MeshProblem {
  readonly line: number;
  readonly column: number;
  readonly message: string;
}

/**
 * What a host found when it tried to load a mesh: the file's mesh (null when it has no faces or
 * is past a limit) with the problems of its lines, `unlisted` more of them only counted; or why
 * the file could not be read at all.
 */
export type MeshLoad =
  | { readonly mesh: TriangleMesh | null; readonly problems: readonly MeshProblem[]; readonly unlisted: number }
  | { readonly error: string };

/** A file a scene names, for its host to load before compiling. */
export interface AssetRequest {
  readonly path: string;
  /** Where the path is written (the first time, if several items share it). */
  readonly span: Span;
}
export type TextureRequest = AssetRequest;
export type MeshRequest = AssetRequest;

/** The files a scene names, each path once, in text order. */
export interface SceneAssetRequests {
  readonly textures: TextureRequest[];
  readonly meshes: MeshRequest[];
}

const TEX = keyIdOf('item', 'tex');
const MESH_PATH = keyIdOf('item', 'mesh');

/**
 * The texture and mesh paths a scene names, once each, so a host can load them before compiling.
 * One pass over the blocks, which looks at a parsed block's key ids alone unless it names a file
 * (most name none); it runs once per build, before the compiler, so it stays one plain loop.
 */
export function assetRequests(ast: SceneAst): SceneAssetRequests {
  const textures = new Map<string, AssetRequest>();
  const meshes = new Map<string, AssetRequest>();
  const blocks = ast.blocks;
  for (let b = 0; b < blocks.length; b++) {
    const block = blocks[b];
    if (block.name !== 'item') continue;
    if (block instanceof ParsedBlock) {
      const keyId = block.columns.keyId;
      const end = block.firstEntry + block.entryCount;
      let row = block.firstEntry;
      while (row < end && keyId[row] !== TEX && keyId[row] !== MESH_PATH) row++;
      if (row === end) continue;
    }
    for (const [key, seen] of [['tex', textures], ['mesh', meshes]] as const) {
      const entry = lastEntry(block, key);
      if (entry && !seen.has(entry.text)) seen.set(entry.text, { path: entry.text, span: entry.valueSpans[0] });
    }
  }
  return { textures: [...textures.values()], meshes: [...meshes.values()] };
}

/** The texture paths a scene names, once each (see `assetRequests`). */
export function textureRequests(ast: SceneAst): TextureRequest[] {
  return assetRequests(ast).textures;
}

/** The mesh paths a scene names, once each (see `assetRequests`). */
export function meshRequests(ast: SceneAst): MeshRequest[] {
  return assetRequests(ast).meshes;
}

/** The textures `attachTextures` found usable, and which template draws which. */
export interface AttachedTextures {
  readonly list: SceneTexture[];
  /** Per template, its index in `list`, or -1. */
  readonly indexOf: Int32Array;
}

/** Gives each textured template its texture, in drawn order; warns of textures that cannot be used and of cut keys without effect. */
export function attachTextures(
  templates: ItemTemplates,
  templateOfRow: Int32Array,
  readerOf: (template: number) => BlockReader,
  loads: ReadonlyMap<string, TextureLoad> | undefined,
  sink: DiagnosticSink,
): AttachedTextures {
  const list: SceneTexture[] = [];
  const byPath = new Map<string, number>();
  const indexOf = new Int32Array(templates.count).fill(-1);
  if (!(templates.mentioned & (Mentions.Texture | Mentions.TextureCut | Mentions.TextureColourCut))) return { list, indexOf };
  const reported = new Set<Entry>();
  // Each template is looked at once, where it is first drawn: its later copies would repeat it.
  const seen = new Uint8Array(templates.count);
  for (let row = 0; row < templateOfRow.length; row++) {
    const t = templateOfRow[row];
    if (!(templates.mentions[t] & Mentions.Texture) || seen[t]) continue;
    seen[t] = 1;
    const entry = readerOf(t).entry('tex')!;
    const path = entry.text;
    let index = byPath.get(path);
    if (index === undefined) {
      const load = loads?.get(path);
      const problem =
        load === undefined
          ? 'it was not loaded'
          : 'error' in load
            ? load.error
            : load.width > MAX_TEXTURE_SIDE || load.height > MAX_TEXTURE_SIDE
              ? `it is ${load.width}×${load.height} texels, larger than the limit of ${MAX_TEXTURE_SIDE} on a side`
              : load.width < 1 || load.height < 1
                ? 'it has no texels'
                : null;
      if (problem !== null || load === undefined || 'error' in load) {
        if (!reported.has(entry)) {
          reported.add(entry);
          sink.warning(entry.valueSpans[0].from, entry.valueSpans[0].to, `tex: cannot use "${path}": ${problem}; the item keeps its colour`);
        }
        continue;
      }
      index = list.length;
      list.push({ path, image: load });
      byPath.set(path, index);
    }
    indexOf[t] = index;
  }
  seen.fill(0);
  for (let row = 0; row < templateOfRow.length; row++) {
    const t = templateOfRow[row];
    if (!(templates.mentions[t] & (Mentions.TextureCut | Mentions.TextureColourCut)) || seen[t]) continue;
    seen[t] = 1;
    const reader = readerOf(t);
    const cut = reader.entry('tex_cut');
    const key = reader.entry('tex_color_cut');
    if (cut && reader.number('tex_cut') === 1 && !key && !reported.has(cut)) {
      reported.add(cut);
      sink.warning(cut.span.from, cut.span.to, 'tex_cut 1 needs tex_color_cut RRGGBB to say which colour to cut; it has no effect');
    }
    if ((cut || key) && !(templates.mentions[t] & Mentions.Texture) && !reported.has((cut ?? key)!)) {
      const entry = (cut ?? key)!;
      reported.add(entry);
      sink.warning(entry.span.from, entry.span.to, `${entry.key} has no effect on an item without tex`);
    }
  }
  return { list, indexOf };
}

/**
 * Gives each mesh item its mesh in `items.mesh` (−1 where it has none: such an item draws
 * nothing) and returns the scene's meshes, each once, in drawn order. A mesh item without `mesh`
 * is an error; a file's problems are warnings on the `mesh` entry that first loads it, with the
 * file's own line and column; `mesh` and `smooth` on another shape, and `radius` on a mesh, are
 * warnings (no effect).
 */
export function attachMeshes(
  items: SceneItems,
  templates: ItemTemplates,
  templateOfRow: Int32Array,
  readerOf: (template: number) => BlockReader,
  loads: ReadonlyMap<string, MeshLoad> | undefined,
  sink: DiagnosticSink,
): SceneMesh[] {
  const list: SceneMesh[] = [];
  const byPath = new Map<string, number>();
  /** Triangles of the meshes listed so far, each mesh once: held to MAX_MESH_TRIANGLES for the scene. */
  let sceneTriangles = 0;
  if (!(templates.mentioned & (Mentions.MeshPath | Mentions.Smooth)) && !items.shape.includes(MESH)) {
    items.mesh.fill(-1);
    return list;
  }
  const indexOf = new Int32Array(templates.count).fill(-1);
  // Each template is looked at once, where it is first drawn; its later copies take its index.
  const seen = new Uint8Array(templates.count);
  for (let row = 0; row < items.count; row++) {
    const t = templateOfRow[row];
    if (seen[t]) {
      items.mesh[row] = indexOf[t];
      continue;
    }
    seen[t] = 1;
    items.mesh[row] = -1;
    if (items.shape[row] !== MESH) {
      if (templates.mentions[t] & (Mentions.MeshPath | Mentions.Smooth)) {
        const reader = readerOf(t);
        for (const key of ['mesh', 'smooth']) {
          const entry = reader.entry(key);
          if (entry) sink.warning(entry.span.from, entry.span.to, `${key} has no effect on a ${SHAPE_TYPES[items.shape[row]]}; it is for type mesh`);
        }
      }
      continue;
    }
    const reader = readerOf(t);
    const radius = reader.entry('radius');
    if (radius) sink.warning(radius.span.from, radius.span.to, 'radius has no effect on a mesh, which is drawn in its file\'s units; use scale to size it');
    const entry = reader.entry('mesh');
    if (!entry) {
      const typeEntry = reader.entry('type')!;
      sink.error(typeEntry.span.from, typeEntry.span.to, 'a mesh item needs mesh PATH: the Wavefront OBJ file of its triangles');
      continue;
    }
    const path = entry.text;
    const at = entry.valueSpans[0];
    let index = byPath.get(path);
    if (index === undefined) {
      const load = loads?.get(path);
      if (load === undefined || 'error' in load) {
        sink.warning(at.from, at.to, `mesh: cannot use "${path}": ${load?.error ?? 'it was not loaded'}; the item is not drawn`);
        byPath.set(path, -1);
        continue;
      }
      // Said once, on the entry that loads the file: the file's own line and column, then what.
      load.problems.forEach((problem, i) => {
        const place = problem.line > 0 ? `${path}:${problem.line}:${problem.column}` : path;
        // A file without a mesh ends with the problem that decided it.
        const last = !load.mesh && i === load.problems.length - 1;
        sink.warning(at.from, at.to, `mesh: ${place}: ${problem.message}${last ? '; the item is not drawn' : ''}`);
      });
      if (load.unlisted > 0) {
        sink.warning(at.from, at.to, `mesh: ${path}: ${load.unlisted} more problem${load.unlisted === 1 ? '' : 's'} like these are not listed`);
      }
      index = -1;
      if (load.mesh) {
        const triangles = load.mesh.triangles.length / 3;
        if (sceneTriangles + triangles > MAX_MESH_TRIANGLES) {
          sink.error(at.from, at.to,
            `mesh: with "${path}" (${triangles} triangles) the scene's meshes would hold ${sceneTriangles + triangles} triangles, ` +
              `more than the limit of ${MAX_MESH_TRIANGLES} for one scene (every worker holds them all); draw fewer or smaller meshes`);
        } else {
          sceneTriangles += triangles;
          index = list.push({ path, mesh: load.mesh }) - 1;
        }
      }
      byPath.set(path, index);
    }
    indexOf[t] = index;
    items.mesh[row] = index;
  }
  return list;
}
