/** Loads meshes (Wavefront OBJ files) from disk for Node hosts, by the rules every file a scene names follows (`loadNodeAssets`). */

import { MAX_MESH_FILE_BYTES, readObjFile } from './obj.ts';
import type { MeshLoad, MeshRequest } from '../scene-lang/index.ts';
import { loadNodeAssets } from '../assets/node-assets.ts';

/** Loads every requested mesh, resolving paths against the scene file's folder; with `roots`, only from inside those folders. */
export function loadMeshes(requests: readonly MeshRequest[], sceneFile: string, roots?: readonly string[]): Promise<Map<string, MeshLoad>> {
  return loadNodeAssets({ noun: 'meshes', maxBytes: MAX_MESH_FILE_BYTES, decode: readObjFile }, requests, sceneFile, roots);
}
