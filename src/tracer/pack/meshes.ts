/**
 * The scene's triangle meshes in the packed scene: which parts of each are packed and where
 * (the plan), their records and data (the write), and whether two revisions pack the same bytes.
 */

import type { Scene, SceneItems, TriangleMesh } from '../../scene-lang/index.ts';
import { MESH_NODE_BYTES, MESH_STRIDE, MeshField, ShapeTag } from '../layout.ts';
import { TAG_OF_SHAPE_INDEX } from './item-shape.ts';
import { meshHierarchy, type MeshHierarchy } from './mesh-bvh.ts';
import { align16, align8, type SceneViews } from './packed-scene.ts';

/**
 * The scene's meshes as packed: each one's hierarchy (built once per `TriangleMesh`, see
 * `meshHierarchy`), whether its normals and texture coordinates are packed, and where each of its
 * parts lies in the mesh data section.
 */
export interface MeshPlan {
  readonly meshes: readonly TriangleMesh[];
  readonly hierarchies: readonly MeshHierarchy[];
  /** Per mesh: 1 when some item draws it smooth (its normals are packed). */
  readonly withNormals: Uint8Array;
  /** Per mesh: 1 when it has texture coordinates and some item's texture or checkerboard reads them. */
  readonly withUvs: Uint8Array;
  /** Per mesh, `MESH_STRIDE` numbers: its record. */
  readonly records: Float64Array;
  readonly dataBytes: number;
}

/** Plans the packing of the scene's meshes: the parts its items read, and where each goes. */
export function planMeshes(scene: Scene): MeshPlan {
  const meshes = scene.meshes.map((entry) => entry.mesh);
  const hierarchies = meshes.map(meshHierarchy);
  const withNormals = new Uint8Array(meshes.length);
  const withUvs = new Uint8Array(meshes.length);
  const items = scene.items;
  for (let i = 0; i < items.count; i++) {
    const mesh = TAG_OF_SHAPE_INDEX[items.shape[i]] === ShapeTag.Mesh ? items.mesh[i] : -1;
    if (!(mesh >= 0 && mesh < meshes.length)) continue;
    if (items.smooth[i]) withNormals[mesh] = 1;
    if (meshes[mesh].uvs && (items.texture[i] >= 0 || items.checkerSize[i] > 0)) withUvs[mesh] = 1;
  }
  const records = new Float64Array(meshes.length * MESH_STRIDE);
  let at = 0;
  meshes.forEach((mesh, k) => {
    const hierarchy = hierarchies[k];
    const vertexCount = mesh.positions.length / 3;
    const r = k * MESH_STRIDE;
    // The nodes on a 16-byte boundary (the section starts on one), where the kernel's vector loads are aligned.
    at = align16(at);
    records[r + MeshField.NodeCount] = hierarchy.nodeCount;
    records[r + MeshField.NodesAt] = at;
    at += hierarchy.nodeCount * MESH_NODE_BYTES;
    records[r + MeshField.VertexCount] = vertexCount;
    records[r + MeshField.VerticesAt] = at;
    at += vertexCount * 3 * 8;
    records[r + MeshField.NormalsAt] = withNormals[k] ? at : -1;
    if (withNormals[k]) at += vertexCount * 3 * 8;
    records[r + MeshField.UvsAt] = withUvs[k] ? at : -1;
    if (withUvs[k]) at += vertexCount * 2 * 8;
    records[r + MeshField.TriangleCount] = hierarchy.triangles.length / 3;
    records[r + MeshField.TrianglesAt] = at;
    at = align8(at + hierarchy.triangles.length * 4);
    for (let axis = 0; axis < 6; axis++) records[r + MeshField.Min + axis] = hierarchy.bounds[axis];
  });
  return { meshes, hierarchies, withNormals, withUvs, records, dataBytes: at };
}

/** Writes the mesh records and data of `plan`. */
export function writeMeshes(views: SceneViews, plan: MeshPlan): void {
  views.meshes.set(plan.records);
  const data = views.meshData;
  const numbers = new Float64Array(data.buffer, data.byteOffset, data.byteLength >> 3);
  const words = new Int32Array(data.buffer, data.byteOffset, data.byteLength >> 2);
  plan.meshes.forEach((mesh, k) => {
    const r = k * MESH_STRIDE;
    const records = plan.records;
    data.set(new Uint8Array(plan.hierarchies[k].nodes), records[r + MeshField.NodesAt]);
    const vertexCount = records[r + MeshField.VertexCount];
    numbers.set(mesh.positions.subarray(0, vertexCount * 3), records[r + MeshField.VerticesAt] / 8);
    if (plan.withNormals[k]) numbers.set(mesh.normals.subarray(0, vertexCount * 3), records[r + MeshField.NormalsAt] / 8);
    if (plan.withUvs[k]) numbers.set(mesh.uvs!.subarray(0, vertexCount * 2), records[r + MeshField.UvsAt] / 8);
    words.set(plan.hierarchies[k].triangles, records[r + MeshField.TrianglesAt] / 4);
  });
}

/** Whether two mesh plans pack the same bytes: the same mesh objects, with the same parts. */
export function sameMeshes(a: MeshPlan, b: MeshPlan): boolean {
  return (
    a.meshes.length === b.meshes.length &&
    a.meshes.every((mesh, k) => mesh === b.meshes[k] && a.withNormals[k] === b.withNormals[k] && a.withUvs[k] === b.withUvs[k])
  );
}

/** Item i's mesh (an index into the scene's meshes), or −1 when it names none. */
export function meshOfItem(items: SceneItems, i: number, meshes: MeshPlan): number {
  const mesh = items.mesh[i];
  return TAG_OF_SHAPE_INDEX[items.shape[i]] === ShapeTag.Mesh && mesh >= 0 && mesh < meshes.hierarchies.length ? mesh : -1;
}
