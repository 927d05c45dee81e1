/**
 * Loads a scene's meshes in a browser, in the page or in the language worker, by the same rules
 * and with the same kind of cache by URL as textures (`browserAssetLoader`): a mesh named again by
 * the next build of an edited scene is the same `TriangleMesh` object, so the tracer's hierarchy of
 * it, kept by identity, is not built again for an edit of a colour.
 */

import { browserAssetLoader } from '../assets/browser-assets.ts';
import type { MeshLoad } from '../scene-lang/index.ts';
import { MAX_MESH_FILE_BYTES, readObjFile } from './obj.ts';

/** Loads every requested mesh of the scene at project path `scenePath`, keyed by the path as written. */
export const loadBrowserMeshes = browserAssetLoader<MeshLoad>({ noun: 'meshes', maxBytes: MAX_MESH_FILE_BYTES, decode: readObjFile });
