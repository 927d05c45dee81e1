/**
 * Builds a triangle mesh's own hierarchy, in object space, when the scene is packed: binned
 * surface area heuristic (pbrt-v4's `BVHAggregate::buildRecursive`, with its bucketing of
 * centroids) over the triangles' boxes, on the axis where the centroids spread most. Everything
 * lives in typed arrays (a box per triangle, moved with its index while partitioning), so a
 * million triangles build without an object per triangle.
 *
 * The nodes are in the `NodeField` layout, depth first, each inner node followed by its first
 * child (the lower one on its split axis), so the tracers walk the nearer child first as in the
 * scene's hierarchy. The triangles are reordered into leaf order: a leaf is the contiguous range
 * `[Next, Next + Kind)` of the packed triangles, with no index list between.
 *
 * A mesh drawn by several items, or packed again after an edit, is built once: hierarchies are
 * kept by the `TriangleMesh` object (a WeakMap, so a mesh no scene holds is let go).
 */

import type { TriangleMesh } from '../scene-lang/index.ts';
import { MAX_BVH_DEPTH, NODE_STRIDE, NodeField } from './layout.ts';

/** Triangles a leaf holds at most (unless the depth bound forces a larger one). */
export const MESH_LEAF_SIZE = 4;
/** Buckets of the binned SAH along the split axis. */
const BIN_COUNT = 16;
/** A node visit's cost against one triangle test, for the SAH's leaf-or-split decision. */
const TRAVERSAL_COST = 1;
/**
 * Node boxes are widened by this fraction of the mesh's largest coordinate, so that the slab
 * test's rounding never culls a triangle whose hit lies on the face of its leaf's box (an edge
 * between two leaves must not slip through either).
 */
const BOX_PAD = 1e-9;

export interface MeshHierarchy {
  /** `NODE_STRIDE` numbers per node; empty for a mesh with no triangles. */
  readonly nodes: Float64Array;
  readonly nodeCount: number;
  /** Three vertex indices per triangle, in leaf order. */
  readonly triangles: Int32Array;
  /** The mesh's object-space box (min xyz, max xyz): the root's, padded as it is. */
  readonly bounds: Float64Array;
}

const built = new WeakMap<TriangleMesh, MeshHierarchy>();

/** The hierarchy of `mesh`, built the first time it is asked for. */
export function meshHierarchy(mesh: TriangleMesh): MeshHierarchy {
  let hierarchy = built.get(mesh);
  if (!hierarchy) {
    hierarchy = buildMeshHierarchy(mesh);
    built.set(mesh, hierarchy);
  }
  return hierarchy;
}

/** Builds the hierarchy of `mesh` afresh (see `meshHierarchy`, which keeps it). */
export function buildMeshHierarchy(mesh: TriangleMesh): MeshHierarchy {
  const positions = mesh.positions;
  const source = mesh.triangles;
  const count = (source.length / 3) | 0;
  // Per position in `order`: the triangle's box, min xyz then max xyz, moved with it.
  const boxes = new Float64Array(count * 6);
  const order = new Int32Array(count);
  let largest = 0;
  for (let i = 0; i < count; i++) {
    order[i] = i;
    const a = source[i * 3] * 3, b = source[i * 3 + 1] * 3, c = source[i * 3 + 2] * 3;
    for (let axis = 0; axis < 3; axis++) {
      const pa = positions[a + axis], pb = positions[b + axis], pc = positions[c + axis];
      const min = pa < pb ? (pa < pc ? pa : pc) : pb < pc ? pb : pc;
      const max = pa > pb ? (pa > pc ? pa : pc) : pb > pc ? pb : pc;
      boxes[i * 6 + axis] = min;
      boxes[i * 6 + 3 + axis] = max;
      if (Math.abs(min) > largest) largest = Math.abs(min);
      if (Math.abs(max) > largest) largest = Math.abs(max);
    }
  }
  const pad = BOX_PAD * (Number.isFinite(largest) ? largest : 0);

  let nodes = new Float64Array(Math.max(1, count) * NODE_STRIDE);
  let nodeCount = 0;
  const binCounts = new Int32Array(BIN_COUNT);
  const binBoxes = new Float64Array(BIN_COUNT * 6);
  const rightArea = new Float64Array(BIN_COUNT);
  const rightCount = new Int32Array(BIN_COUNT);

  const swap = (i: number, j: number): void => {
    const t = order[i];
    order[i] = order[j];
    order[j] = t;
    for (let k = 0; k < 6; k++) {
      const v = boxes[i * 6 + k];
      boxes[i * 6 + k] = boxes[j * 6 + k];
      boxes[j * 6 + k] = v;
    }
  };

  const build = (from: number, to: number, depth: number): void => {
    if (nodeCount === nodes.length / NODE_STRIDE) {
      const grown = new Float64Array(nodes.length * 2);
      grown.set(nodes);
      nodes = grown;
    }
    const node = nodeCount++;
    const at = node * NODE_STRIDE;
    // The node's box and its centroids' box (centroids doubled: min + max, halved by nothing).
    let minX = Infinity, minY = Infinity, minZ = Infinity, maxX = -Infinity, maxY = -Infinity, maxZ = -Infinity;
    let lowX = Infinity, lowY = Infinity, lowZ = Infinity, highX = -Infinity, highY = -Infinity, highZ = -Infinity;
    for (let k = from; k < to; k++) {
      const o = k * 6;
      const x0 = boxes[o], y0 = boxes[o + 1], z0 = boxes[o + 2], x1 = boxes[o + 3], y1 = boxes[o + 4], z1 = boxes[o + 5];
      if (x0 < minX) minX = x0;
      if (y0 < minY) minY = y0;
      if (z0 < minZ) minZ = z0;
      if (x1 > maxX) maxX = x1;
      if (y1 > maxY) maxY = y1;
      if (z1 > maxZ) maxZ = z1;
      const cx = x0 + x1, cy = y0 + y1, cz = z0 + z1;
      if (cx < lowX) lowX = cx;
      if (cx > highX) highX = cx;
      if (cy < lowY) lowY = cy;
      if (cy > highY) highY = cy;
      if (cz < lowZ) lowZ = cz;
      if (cz > highZ) highZ = cz;
    }
    nodes[at + NodeField.Min] = minX - pad;
    nodes[at + NodeField.Min + 1] = minY - pad;
    nodes[at + NodeField.Min + 2] = minZ - pad;
    nodes[at + NodeField.Max] = maxX + pad;
    nodes[at + NodeField.Max + 1] = maxY + pad;
    nodes[at + NodeField.Max + 2] = maxZ + pad;
    const n = to - from;
    const leaf = (): void => {
      nodes[at + NodeField.Next] = from;
      nodes[at + NodeField.Kind] = n;
    };
    if (n <= 1 || depth >= MAX_BVH_DEPTH - 2) return leaf();

    const spreadX = highX - lowX, spreadY = highY - lowY, spreadZ = highZ - lowZ;
    const axis = spreadX >= spreadY && spreadX >= spreadZ ? 0 : spreadY >= spreadZ ? 1 : 2;
    const low = axis === 0 ? lowX : axis === 1 ? lowY : lowZ;
    const spread = axis === 0 ? spreadX : axis === 1 ? spreadY : spreadZ;
    // Bucket of a doubled centroid c: the same expression when binning and when partitioning.
    const scale = spread > 0 && spread < Infinity ? BIN_COUNT / spread : 0;
    let split = -1;
    if (scale > 0) {
      binCounts.fill(0);
      for (let b = 0; b < BIN_COUNT; b++) {
        binBoxes[b * 6] = binBoxes[b * 6 + 1] = binBoxes[b * 6 + 2] = Infinity;
        binBoxes[b * 6 + 3] = binBoxes[b * 6 + 4] = binBoxes[b * 6 + 5] = -Infinity;
      }
      for (let k = from; k < to; k++) {
        const o = k * 6;
        let bin = ((boxes[o + axis] + boxes[o + 3 + axis] - low) * scale) | 0;
        if (bin >= BIN_COUNT) bin = BIN_COUNT - 1;
        else if (bin < 0) bin = 0;
        binCounts[bin]++;
        const q = bin * 6;
        for (let j = 0; j < 3; j++) {
          if (boxes[o + j] < binBoxes[q + j]) binBoxes[q + j] = boxes[o + j];
          if (boxes[o + 3 + j] > binBoxes[q + 3 + j]) binBoxes[q + 3 + j] = boxes[o + 3 + j];
        }
      }
      // Sweep from the right: the area and count of bins (b, BIN_COUNT) for a split after bin b.
      let rx0 = Infinity, ry0 = Infinity, rz0 = Infinity, rx1 = -Infinity, ry1 = -Infinity, rz1 = -Infinity;
      let right = 0;
      for (let b = BIN_COUNT - 1; b > 0; b--) {
        const q = b * 6;
        if (binBoxes[q] < rx0) rx0 = binBoxes[q];
        if (binBoxes[q + 1] < ry0) ry0 = binBoxes[q + 1];
        if (binBoxes[q + 2] < rz0) rz0 = binBoxes[q + 2];
        if (binBoxes[q + 3] > rx1) rx1 = binBoxes[q + 3];
        if (binBoxes[q + 4] > ry1) ry1 = binBoxes[q + 4];
        if (binBoxes[q + 5] > rz1) rz1 = binBoxes[q + 5];
        right += binCounts[b];
        rightCount[b - 1] = right;
        rightArea[b - 1] = right > 0 ? halfArea(rx1 - rx0, ry1 - ry0, rz1 - rz0) : 0;
      }
      let lx0 = Infinity, ly0 = Infinity, lz0 = Infinity, lx1 = -Infinity, ly1 = -Infinity, lz1 = -Infinity;
      let left = 0;
      let bestCost = Infinity;
      for (let b = 0; b < BIN_COUNT - 1; b++) {
        const q = b * 6;
        if (binBoxes[q] < lx0) lx0 = binBoxes[q];
        if (binBoxes[q + 1] < ly0) ly0 = binBoxes[q + 1];
        if (binBoxes[q + 2] < lz0) lz0 = binBoxes[q + 2];
        if (binBoxes[q + 3] > lx1) lx1 = binBoxes[q + 3];
        if (binBoxes[q + 4] > ly1) ly1 = binBoxes[q + 4];
        if (binBoxes[q + 5] > lz1) lz1 = binBoxes[q + 5];
        left += binCounts[b];
        if (left === 0 || rightCount[b] === 0) continue;
        const cost = halfArea(lx1 - lx0, ly1 - ly0, lz1 - lz0) * left + rightArea[b] * rightCount[b];
        if (cost < bestCost) {
          bestCost = cost;
          split = b;
        }
      }
      const area = halfArea(maxX - minX, maxY - minY, maxZ - minZ);
      // A small node stays a leaf when testing its triangles costs no more than splitting it.
      if (n <= MESH_LEAF_SIZE && (split < 0 || n <= TRAVERSAL_COST + bestCost / area)) return leaf();
    } else if (n <= MESH_LEAF_SIZE) {
      return leaf();
    }

    let middle: number;
    if (split >= 0) {
      let i = from;
      let j = to - 1;
      while (i <= j) {
        let bin = ((boxes[i * 6 + axis] + boxes[i * 6 + 3 + axis] - low) * scale) | 0;
        if (bin >= BIN_COUNT) bin = BIN_COUNT - 1;
        else if (bin < 0) bin = 0;
        if (bin <= split) i++;
        else swap(i, j--);
      }
      middle = i;
    } else {
      // Every centroid in one place (or no finite spread): halves by position, which ends the recursion.
      middle = (from + to) >> 1;
    }
    nodes[at + NodeField.Kind] = -1 - axis;
    build(from, middle, depth + 1);
    nodes[at + NodeField.Next] = nodeCount;
    build(middle, to, depth + 1);
  };

  const triangles = new Int32Array(count * 3);
  const bounds = new Float64Array(6);
  if (count > 0) {
    build(0, count, 0);
    for (let k = 0; k < count; k++) {
      const t = order[k] * 3;
      triangles[k * 3] = source[t];
      triangles[k * 3 + 1] = source[t + 1];
      triangles[k * 3 + 2] = source[t + 2];
    }
    for (let k = 0; k < 6; k++) bounds[k] = nodes[k];
  }
  return { nodes: nodes.subarray(0, nodeCount * NODE_STRIDE), nodeCount, triangles, bounds };
}

/** Half the surface area of a box of these sides (the SAH compares areas, so the factor 2 is dropped). */
function halfArea(x: number, y: number, z: number): number {
  return x * y + y * z + z * x;
}
