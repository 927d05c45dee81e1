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
 * A mesh's vertices renumbered in the order its leaf-ordered triangles first use them, so that
 * the vertices of a leaf, and of the leaves packed beside it, lie beside each other in the packed
 * data as the triangles do: a walk reads a leaf's triangles and then their corners, and in the
 * mesh's own order (a terrain's rows) a leaf's corners lie rows apart, a cache line each. Vertices
 * no triangle uses follow, in the mesh's order. Only where the values lie moves: a triangle's
 * corners are the same numbers, so every hit is the same bits.
 */
interface VertexOrder {
  /** Per packed vertex, its index in the mesh. */
  readonly meshVertex: Int32Array;
  /** The hierarchy's triangles with their corners renumbered. */
  readonly triangles: Int32Array;
}

const vertexOrders = new WeakMap<MeshHierarchy, VertexOrder>();

/** The vertex order of `hierarchy`'s mesh (of `vertexCount` vertices), made the first time it is asked for. */
function vertexOrder(hierarchy: MeshHierarchy, vertexCount: number): VertexOrder {
  let order = vertexOrders.get(hierarchy);
  if (order) return order;
  const corners = hierarchy.triangles;
  const packedVertex = new Int32Array(vertexCount).fill(-1);
  const meshVertex = new Int32Array(vertexCount);
  const triangles = new Int32Array(corners.length);
  let next = 0;
  for (let k = 0; k < corners.length; k++) {
    const vertex = corners[k];
    let packed = packedVertex[vertex];
    if (packed < 0) {
      packed = packedVertex[vertex] = next;
      meshVertex[next++] = vertex;
    }
    triangles[k] = packed;
  }
  for (let vertex = 0; vertex < vertexCount; vertex++) if (packedVertex[vertex] < 0) meshVertex[next++] = vertex;
  order = { meshVertex, triangles };
  vertexOrders.set(hierarchy, order);
  return order;
}

/** Writes `width` numbers per vertex of `source` into `target` from `at`, in `meshVertex`'s order. */
function writeReordered(target: Float64Array, at: number, source: Float64Array, width: number, meshVertex: Int32Array): void {
  for (let v = 0; v < meshVertex.length; v++) {
    const from = meshVertex[v] * width;
    for (let c = 0; c < width; c++) target[at++] = source[from + c];
  }
}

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
    records[r + MeshField.RootBlocks] = hierarchy.rootBlocks;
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
    const order = vertexOrder(plan.hierarchies[k], records[r + MeshField.VertexCount]);
    writeReordered(numbers, records[r + MeshField.VerticesAt] / 8, mesh.positions, 3, order.meshVertex);
    if (plan.withNormals[k]) writeReordered(numbers, records[r + MeshField.NormalsAt] / 8, mesh.normals, 3, order.meshVertex);
    if (plan.withUvs[k]) writeReordered(numbers, records[r + MeshField.UvsAt] / 8, mesh.uvs!, 2, order.meshVertex);
    words.set(order.triangles, records[r + MeshField.TrianglesAt] / 4);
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
