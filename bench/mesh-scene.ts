/** The mesh benchmark's scene: the generated terrain of a million triangles, seen at a slant. */

import { SHAPE_TYPES, buildSceneWith, type Scene, type TriangleMesh } from '../src/scene-lang/index.ts';

/** The terrain seen from above at a slant, lit from one side. */
export const TERRAIN_SCENE = `global
{
  width 640
  height 480
  distscreen 500
}
eye
{
  coords -620 0 330
  rot 0 28 0
}
light
{
  coords -300 500 600
}
item
{
  type sphere
  color 7FA060
}
`;

/** The terrain scene drawing `mesh` (its one sphere made the mesh item). */
export function terrainScene(mesh: TriangleMesh): Scene {
  const built = buildSceneWith(TERRAIN_SCENE);
  const scene = built.scene!;
  scene.items.shape[0] = SHAPE_TYPES.indexOf('mesh');
  scene.items.mesh[0] = 0;
  return { ...scene, meshes: [{ path: 'terrain.obj', mesh }] };
}

