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
 * Compiles `text` and makes its sphere items, in drawn order from the `firstSphere`-th on, the
 * mesh items `meshItems` lists (spheres before and past them stay spheres), drawing `meshes`.
 */
export function meshScene(
  text: string,
  meshes: readonly TriangleMesh[],
  meshItems: readonly MeshItem[],
  textures?: ReadonlyMap<string, TextureLoad>,
  firstSphere = 0,
): Scene {
  const built = buildSceneWith(text, textures);
  if (!built.scene) throw new Error(`scene has errors:\n${built.diagnostics.map((d) => `${d.line}:${d.column} ${d.message}`).join('\n')}`);
  const scene = built.scene;
  const items = scene.items;
  let next = 0;
  let spheres = 0;
  for (let i = 0; i < items.count && next < meshItems.length; i++) {
    if (items.shape[i] !== SPHERE_SHAPE || spheres++ < firstSphere) continue;
    items.shape[i] = MESH_SHAPE;
    items.mesh[i] = meshItems[next].mesh;
    items.smooth[i] = meshItems[next].smooth ? 1 : 0;
    next++;
  }
  if (next < meshItems.length) throw new Error(`the scene has ${next} sphere items for ${meshItems.length} mesh items`);
  return { ...scene, meshes: meshes.map((mesh, k) => ({ path: `mesh-${k}.obj`, mesh })) };
}

export function packedMeshScene(text: string, meshes: readonly TriangleMesh[], meshItems: readonly MeshItem[], textures?: ReadonlyMap<string, TextureLoad>): { scene: Scene; packed: PackedScene } {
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

/** Lines of an item block from `;`-separated entries (a test's scenes stay one line each). */
const meshItem = (entries: string) => `item\n{\n type sphere\n ${entries.split(';').join('\n ')}\n}\n`;

const MESH_STAGE =
  'global\n{\n width 96\n height 72\n distscreen 120\n max_reflect 3\n}\neye\n{\n coords -60 0 25\n rot 0 20 0\n}\n' +
  'light\n{\n coords -40 30 60\n}\nlight\n{\n coords -20 -40 30\n color 8080ff\n}\n' +
  'item\n{\n type plane\n coords 0 0 -12\n color c0c0c0\n checkerboard 8\n}\n';

/** A 4×4 texture: colours in a pattern, and (in `holed`) a transparent column. */
export const MESH_TEXTURES = new Map([
  ['grid.png', { width: 4, height: 4, rgba: Uint8Array.from({ length: 64 }, (_, k) => (k % 4 === 3 ? 255 : ((k * 73) % 256))) }],
  ['holed.png', { width: 4, height: 4, rgba: Uint8Array.from({ length: 64 }, (_, k) => (k % 4 === 3 ? ((k >> 2) % 4 === 1 ? 0 : 255) : ((k * 41) % 256))) }],
]);

/**
 * Mesh scenes each of which exercises one thing the tracers must agree on, built from the
 * generated meshes `make` gives: flat and smooth shading, texture coordinates, checkerboards
 * (by texture coordinates, and by the sphere's mapping for a mesh without them), noise, limits,
 * texture holes, a group drawing one mesh twice, and reflection and transparency.
 */
export function meshTestScenes(make: { knot: TriangleMesh; terrain: TriangleMesh; sphere: TriangleMesh }): Record<string, () => Scene> {
  const { knot, terrain, sphere } = make;
  const stage = (items: string) => MESH_STAGE + items;
  return {
    flat: () => meshScene(stage(meshItem('coords 0 0 5;rot 30 0 20;color ff8040')), [knot], [{ mesh: 0 }]),
    smooth: () => meshScene(stage(meshItem('coords 0 0 5;rot 30 0 20;color 40a0ff')), [knot], [{ mesh: 0, smooth: true }]),
    textured: () => meshScene(stage(meshItem('coords 0 0 -6;rot 0 0 30;tex grid.png;tex_rep 1;tex_coef 1')), [terrain], [{ mesh: 0, smooth: true }], MESH_TEXTURES),
    checkerboard: () =>
      meshScene(stage(meshItem('coords 0 0 -6;checkerboard 25;color ffffff;color2 204080') + meshItem('coords 0 0 6;checkerboard 40')), [terrain, sphere], [{ mesh: 0 }, { mesh: 1, smooth: true }]),
    noise: () => meshScene(stage(meshItem('coords 0 0 5;color ffe0a0;color2 603010;pnoise 2;pnoise_freq 0.3;pnoise_octave 3;pnoise_pers 0.5')), [sphere], [{ mesh: 0 }]),
    limits: () => meshScene(stage(meshItem('coords 0 0 5;rot 0 40 0;limits -20 20 -3 20 -20 6;opacity 100')), [sphere], [{ mesh: 0, smooth: true }]),
    holes: () => meshScene(stage(meshItem('coords 0 0 -4;rot 0 0 -20;tex holed.png;tex_rep 1')), [terrain], [{ mesh: 0 }], MESH_TEXTURES),
    group: () =>
      meshScene(
        stage(meshItem('group_id 1;rot 0 0 15;color 80ff80') + 'group\n{\n id 1\n coords 0 -14 2\n}\ngroup\n{\n id 1\n coords 10 16 0\n rot 0 0 90\n size_mul 1.5\n}\n'),
        [knot],
        [{ mesh: 0 }, { mesh: 0, smooth: true }],
      ),
    'reflective and transparent': () =>
      meshScene(stage(meshItem('coords 0 -12 4;reflect 60;color 303030') + meshItem('coords 0 12 4;opacity 40;color ff4040') + meshItem('coords 25 0 4;radius 6;color 40ff40')), [sphere, knot], [{ mesh: 0, smooth: true }, { mesh: 1 }]),
  };
}
