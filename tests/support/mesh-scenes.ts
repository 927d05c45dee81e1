/**
 * Mesh scenes for the tracer's tests, built before the language can name a mesh: a `.rt` text's
 * sphere items are turned into mesh items, each drawing the mesh this helper is told, and the
 * scene is given the meshes itself.
 */

import { SHAPE_TYPES, buildSceneWith, type Scene, type TextureLoad, type TriangleMesh } from '../../src/scene-lang/index.ts';
import { packScene, type PackedScene } from '../../src/tracer/index.ts';

const MESH_SHAPE = SHAPE_TYPES.indexOf('mesh');
const SPHERE_SHAPE = SHAPE_TYPES.indexOf('sphere');

export interface MeshItem {
  /** Index into `meshes`. */
  readonly mesh: number;
  readonly smooth?: boolean;
}

/**
 * Compiles `text` and makes its sphere items, in drawn order, the mesh items `meshItems` lists
 * (spheres past the list stay spheres), drawing `meshes`.
 */
export function meshScene(text: string, meshes: readonly TriangleMesh[], meshItems: readonly MeshItem[], textures?: Map<string, TextureLoad>): Scene {
  const built = buildSceneWith(text, textures);
  if (!built.scene) throw new Error(`scene has errors:\n${built.diagnostics.map((d) => `${d.line}:${d.column} ${d.message}`).join('\n')}`);
  const scene = built.scene;
  const items = scene.items;
  let next = 0;
  for (let i = 0; i < items.count && next < meshItems.length; i++) {
    if (items.shape[i] !== SPHERE_SHAPE) continue;
    items.shape[i] = MESH_SHAPE;
    items.mesh[i] = meshItems[next].mesh;
    items.smooth[i] = meshItems[next].smooth ? 1 : 0;
    next++;
  }
  if (next < meshItems.length) throw new Error(`the scene has ${next} sphere items for ${meshItems.length} mesh items`);
  return { ...scene, meshes: meshes.map((mesh, k) => ({ path: `mesh-${k}.obj`, mesh })) };
}

export function packedMeshScene(text: string, meshes: readonly TriangleMesh[], meshItems: readonly MeshItem[], textures?: Map<string, TextureLoad>): { scene: Scene; packed: PackedScene } {
  const scene = meshScene(text, meshes, meshItems, textures);
  return { scene, packed: packScene(scene) };
}

/**
 * A mesh from positions and triangles as given, with each vertex's normal the normalised sum of
 * its faces' (area-weighted) normals and no texture coordinates unless given.
 */
export function triangleMesh(positions: readonly number[], triangles: readonly number[], uvs?: readonly number[]): TriangleMesh {
  const p = Float64Array.from(positions);
  const t = Uint32Array.from(triangles);
  const normals = new Float64Array(p.length);
  for (let k = 0; k < t.length; k += 3) {
    const [a, b, c] = [t[k] * 3, t[k + 1] * 3, t[k + 2] * 3];
    const e1 = [p[b] - p[a], p[b + 1] - p[a + 1], p[b + 2] - p[a + 2]];
    const e2 = [p[c] - p[a], p[c + 1] - p[a + 1], p[c + 2] - p[a + 2]];
    const n = [e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]];
    for (const v of [a, b, c]) for (let j = 0; j < 3; j++) normals[v + j] += n[j];
  }
  for (let v = 0; v < normals.length; v += 3) {
    const length = Math.hypot(normals[v], normals[v + 1], normals[v + 2]) || 1;
    for (let j = 0; j < 3; j++) normals[v + j] /= length;
  }
  return { positions: p, triangles: t, normals, uvs: uvs ? Float64Array.from(uvs) : null };
}

/** A closed octahedron of "radius" r about the origin, wound outwards, with a uv per vertex. */
export function octahedron(r: number): TriangleMesh {
  const positions = [r, 0, 0, -r, 0, 0, 0, r, 0, 0, -r, 0, 0, 0, r, 0, 0, -r];
  const triangles = [0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5];
  const uvs = [0, 0.5, 0.5, 0.5, 0.25, 0.5, 0.75, 0.5, 0.5, 1, 0.5, 0];
  return triangleMesh(positions, triangles, uvs);
}
