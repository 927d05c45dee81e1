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

import type { TriangleMesh } from '../../scene-lang/index.ts';
import { MAX_BVH_DEPTH, NODE_STRIDE, NodeField } from '../layout.ts';

/** Triangles a leaf holds at most (unless the depth bound forces a larger one). */
export const MESH_LEAF_SIZE = 4;
/** Buckets of the binned SAH along the split axis. */
const BIN_COUNT = 16;
/** A node visit's cost against one triangle test, for the SAH's leaf-or-split decision. */
const TRAVERSAL_COST = 2;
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

  // Room for about as many nodes as triangles (a tree with leaves of one or two has as many), grown if need be.
  let nodes = new Float64Array((count + (count >> 3) + 1) * NODE_STRIDE);
  let nodeCount = 0;
  const binCounts = new Int32Array(BIN_COUNT);
  const binBoxes = new Float64Array(BIN_COUNT * 6);
  // For a split after bin b: the box and count of bins (b, BIN_COUNT).
  const rightBoxes = new Float64Array(BIN_COUNT * 6);
  const rightCounts = new Int32Array(BIN_COUNT);
  // The SAH cost of the split `bestSplit` chose.
  const splitCost = new Float64Array(1);
  // Per depth: the box (6) and doubled-centroid box (6) of the node being built there, and of
  // its second child while the first is built.
  const nodeBoxes = new Float64Array(MAX_BVH_DEPTH * 12);
  const secondBoxes = new Float64Array(MAX_BVH_DEPTH * 12);

  /** Writes the box and doubled-centroid box of positions [from, to) into `out[at..at + 12)`. */
  const scanBoxes = (from: number, to: number, out: Float64Array, at: number): void => {
    for (let k = 0; k < 6; k++) out[at + k] = out[at + 6 + k] = k < 3 ? Infinity : -Infinity;
    for (let i = from; i < to; i++) {
      for (let k = 0; k < 3; k++) {
        const min = boxes[i * 6 + k], max = boxes[i * 6 + 3 + k], centre = min + max;
        if (min < out[at + k]) out[at + k] = min;
        if (max > out[at + 3 + k]) out[at + 3 + k] = max;
        if (centre < out[at + 6 + k]) out[at + 6 + k] = centre;
        if (centre > out[at + 9 + k]) out[at + 9 + k] = centre;
      }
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
    const own = depth * 12;
    const minX = nodeBoxes[own], minY = nodeBoxes[own + 1], minZ = nodeBoxes[own + 2];
    const maxX = nodeBoxes[own + 3], maxY = nodeBoxes[own + 4], maxZ = nodeBoxes[own + 5];
    nodes[at + NodeField.Min] = minX - pad;
    nodes[at + NodeField.Min + 1] = minY - pad;
    nodes[at + NodeField.Min + 2] = minZ - pad;
    nodes[at + NodeField.Max] = maxX + pad;
    nodes[at + NodeField.Max + 1] = maxY + pad;
    nodes[at + NodeField.Max + 2] = maxZ + pad;
    const n = to - from;
    if (n <= 1 || depth >= MAX_BVH_DEPTH - 2) {
      nodes[at + NodeField.Next] = from;
      nodes[at + NodeField.Kind] = n;
      return;
    }

    const spreadX = nodeBoxes[own + 9] - nodeBoxes[own + 6];
    const spreadY = nodeBoxes[own + 10] - nodeBoxes[own + 7];
    const spreadZ = nodeBoxes[own + 11] - nodeBoxes[own + 8];
    const axis = spreadX >= spreadY && spreadX >= spreadZ ? 0 : spreadY >= spreadZ ? 1 : 2;
    const low = nodeBoxes[own + 6 + axis];
    const spread = axis === 0 ? spreadX : axis === 1 ? spreadY : spreadZ;
    // A small node gets as many buckets as triangles: more could not separate them better, and
    // the buckets' own cost dominates the lowest levels. The bucket of a doubled centroid is the
    // same expression when binning and when partitioning.
    const bins = n < BIN_COUNT ? n : BIN_COUNT;
    const scale = spread > 0 && spread < Infinity ? bins / spread : 0;
    const child = (depth + 1) * 12;
    let split = -1;
    if (scale > 0) {
      binTriangles(boxes, from, to, axis, low, scale, bins, binCounts, binBoxes);
      split = bestSplit(bins, binCounts, binBoxes, rightCounts, rightBoxes, nodeBoxes, child, splitCost);
      const bestCost = splitCost[0];
      const area = halfArea(maxX - minX, maxY - minY, maxZ - minZ);
      // A small node stays a leaf when testing its triangles costs no more than splitting it.
      if (n <= MESH_LEAF_SIZE && (split < 0 || n <= TRAVERSAL_COST + bestCost / area)) split = -2;
    } else if (n <= MESH_LEAF_SIZE) {
      split = -2;
    }
    if (split === -2) {
      nodes[at + NodeField.Next] = from;
      nodes[at + NodeField.Kind] = n;
      return;
    }

    let middle: number;
    const second = depth * 12;
    if (split >= 0) {
      middle = partitionTriangles(boxes, order, from, to, axis, low, scale, bins, split, nodeBoxes, child + 6, secondBoxes, second + 6);
      const r = split * 6;
      for (let k = 0; k < 6; k++) secondBoxes[second + k] = rightBoxes[r + k];
    } else {
      // Every centroid in one place (or no finite spread): halves by position, which ends the recursion.
      middle = (from + to) >> 1;
      scanBoxes(from, middle, nodeBoxes, child);
      scanBoxes(middle, to, secondBoxes, second);
    }
    nodes[at + NodeField.Kind] = -1 - axis;
    build(from, middle, depth + 1);
    nodes[at + NodeField.Next] = nodeCount;
    for (let k = 0; k < 12; k++) nodeBoxes[child + k] = secondBoxes[second + k];
    build(middle, to, depth + 1);
  };

  const triangles = new Int32Array(count * 3);
  const bounds = new Float64Array(6);
  if (count > 0) {
    scanBoxes(0, count, nodeBoxes, 0);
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

/**
 * Counts the triangles at positions [from, to) into `bins` buckets by their doubled centroid on
 * `axis`, and takes each bucket's box. (Hot loops live in functions of their own, where the
 * arrays are locals the compiler keeps in registers, not variables of a closure.)
 */
function binTriangles(
  boxes: Float64Array, from: number, to: number, axis: number, low: number, scale: number, bins: number,
  binCounts: Int32Array, binBoxes: Float64Array,
): void {
  for (let b = 0; b < bins; b++) {
    binCounts[b] = 0;
    const q = b * 6;
    binBoxes[q] = Infinity;
    binBoxes[q + 1] = Infinity;
    binBoxes[q + 2] = Infinity;
    binBoxes[q + 3] = -Infinity;
    binBoxes[q + 4] = -Infinity;
    binBoxes[q + 5] = -Infinity;
  }
  for (let o = from * 6; o < to * 6; o += 6) {
    let bin = ((boxes[o + axis] + boxes[o + 3 + axis] - low) * scale) | 0;
    if (bin >= bins) bin = bins - 1;
    binCounts[bin]++;
    const q = bin * 6;
    const x0 = boxes[o], y0 = boxes[o + 1], z0 = boxes[o + 2], x1 = boxes[o + 3], y1 = boxes[o + 4], z1 = boxes[o + 5];
    if (x0 < binBoxes[q]) binBoxes[q] = x0;
    if (y0 < binBoxes[q + 1]) binBoxes[q + 1] = y0;
    if (z0 < binBoxes[q + 2]) binBoxes[q + 2] = z0;
    if (x1 > binBoxes[q + 3]) binBoxes[q + 3] = x1;
    if (y1 > binBoxes[q + 4]) binBoxes[q + 4] = y1;
    if (z1 > binBoxes[q + 5]) binBoxes[q + 5] = z1;
  }
}

/**
 * The split of the SAH's least cost among the `bins` buckets' (after bucket b, for the b it
 * returns, or −1 when every triangle fell in one bucket): writes its cost into `cost[0]` and the
 * box of the buckets before it into `leftBox[leftAt..leftAt + 6)`. `rightCounts` and `rightBoxes`
 * are scratch.
 */
function bestSplit(
  bins: number, binCounts: Int32Array, binBoxes: Float64Array, rightCounts: Int32Array, rightBoxes: Float64Array,
  leftBox: Float64Array, leftAt: number, cost: Float64Array,
): number {
  // Sweep from the right: the box and count of buckets (b, bins) for a split after bucket b.
  let rx0 = Infinity, ry0 = Infinity, rz0 = Infinity, rx1 = -Infinity, ry1 = -Infinity, rz1 = -Infinity;
  let right = 0;
  for (let b = bins - 1; b > 0; b--) {
    const q = b * 6;
    if (binBoxes[q] < rx0) rx0 = binBoxes[q];
    if (binBoxes[q + 1] < ry0) ry0 = binBoxes[q + 1];
    if (binBoxes[q + 2] < rz0) rz0 = binBoxes[q + 2];
    if (binBoxes[q + 3] > rx1) rx1 = binBoxes[q + 3];
    if (binBoxes[q + 4] > ry1) ry1 = binBoxes[q + 4];
    if (binBoxes[q + 5] > rz1) rz1 = binBoxes[q + 5];
    right += binCounts[b];
    const r = (b - 1) * 6;
    rightCounts[b - 1] = right;
    rightBoxes[r] = rx0; rightBoxes[r + 1] = ry0; rightBoxes[r + 2] = rz0;
    rightBoxes[r + 3] = rx1; rightBoxes[r + 4] = ry1; rightBoxes[r + 5] = rz1;
  }
  let lx0 = Infinity, ly0 = Infinity, lz0 = Infinity, lx1 = -Infinity, ly1 = -Infinity, lz1 = -Infinity;
  let left = 0;
  let bestCost = Infinity;
  let split = -1;
  for (let b = 0; b < bins - 1; b++) {
    const q = b * 6;
    if (binBoxes[q] < lx0) lx0 = binBoxes[q];
    if (binBoxes[q + 1] < ly0) ly0 = binBoxes[q + 1];
    if (binBoxes[q + 2] < lz0) lz0 = binBoxes[q + 2];
    if (binBoxes[q + 3] > lx1) lx1 = binBoxes[q + 3];
    if (binBoxes[q + 4] > ly1) ly1 = binBoxes[q + 4];
    if (binBoxes[q + 5] > lz1) lz1 = binBoxes[q + 5];
    left += binCounts[b];
    if (left === 0 || rightCounts[b] === 0) continue;
    const r = b * 6;
    const x = lx1 - lx0, y = ly1 - ly0, z = lz1 - lz0;
    const rx = rightBoxes[r + 3] - rightBoxes[r], ry = rightBoxes[r + 4] - rightBoxes[r + 1], rz = rightBoxes[r + 5] - rightBoxes[r + 2];
    const splitCost = (x * y + y * z + z * x) * left + (rx * ry + ry * rz + rz * rx) * rightCounts[b];
    if (splitCost < bestCost) {
      bestCost = splitCost;
      split = b;
      leftBox[leftAt] = lx0; leftBox[leftAt + 1] = ly0; leftBox[leftAt + 2] = lz0;
      leftBox[leftAt + 3] = lx1; leftBox[leftAt + 4] = ly1; leftBox[leftAt + 5] = lz1;
    }
  }
  cost[0] = bestCost;
  return split;
}

/**
 * Moves the triangles at positions [from, to) whose bucket is at most `split` before the others
 * (their boxes and indices together), writing the doubled-centroid box of the first side and of
 * the second into `first[firstAt..]` and `second[secondAt..]` (6 each). Returns where the second side starts.
 */
function partitionTriangles(
  boxes: Float64Array, order: Int32Array, from: number, to: number, axis: number, low: number, scale: number, bins: number,
  split: number, first: Float64Array, firstAt: number, second: Float64Array, secondAt: number,
): number {
  let lcx0 = Infinity, lcy0 = Infinity, lcz0 = Infinity, lcx1 = -Infinity, lcy1 = -Infinity, lcz1 = -Infinity;
  let rcx0 = Infinity, rcy0 = Infinity, rcz0 = Infinity, rcx1 = -Infinity, rcy1 = -Infinity, rcz1 = -Infinity;
  let i = from;
  let j = to - 1;
  while (i <= j) {
    const o = i * 6;
    const cx = boxes[o] + boxes[o + 3], cy = boxes[o + 1] + boxes[o + 4], cz = boxes[o + 2] + boxes[o + 5];
    let bin = (((axis === 0 ? cx : axis === 1 ? cy : cz) - low) * scale) | 0;
    if (bin >= bins) bin = bins - 1;
    if (bin <= split) {
      if (cx < lcx0) lcx0 = cx;
      if (cx > lcx1) lcx1 = cx;
      if (cy < lcy0) lcy0 = cy;
      if (cy > lcy1) lcy1 = cy;
      if (cz < lcz0) lcz0 = cz;
      if (cz > lcz1) lcz1 = cz;
      i++;
      continue;
    }
    if (cx < rcx0) rcx0 = cx;
    if (cx > rcx1) rcx1 = cx;
    if (cy < rcy0) rcy0 = cy;
    if (cy > rcy1) rcy1 = cy;
    if (cz < rcz0) rcz0 = cz;
    if (cz > rcz1) rcz1 = cz;
    const p = j * 6;
    const x0 = boxes[o], y0 = boxes[o + 1], z0 = boxes[o + 2], x1 = boxes[o + 3], y1 = boxes[o + 4], z1 = boxes[o + 5];
    boxes[o] = boxes[p]; boxes[o + 1] = boxes[p + 1]; boxes[o + 2] = boxes[p + 2];
    boxes[o + 3] = boxes[p + 3]; boxes[o + 4] = boxes[p + 4]; boxes[o + 5] = boxes[p + 5];
    boxes[p] = x0; boxes[p + 1] = y0; boxes[p + 2] = z0;
    boxes[p + 3] = x1; boxes[p + 4] = y1; boxes[p + 5] = z1;
    const swap = order[i];
    order[i] = order[j];
    order[j] = swap;
    j--;
  }
  first[firstAt] = lcx0; first[firstAt + 1] = lcy0; first[firstAt + 2] = lcz0;
  first[firstAt + 3] = lcx1; first[firstAt + 4] = lcy1; first[firstAt + 5] = lcz1;
  second[secondAt] = rcx0; second[secondAt + 1] = rcy0; second[secondAt + 2] = rcz0;
  second[secondAt + 3] = rcx1; second[secondAt + 4] = rcy1; second[secondAt + 5] = rcz1;
  return i;
}

/** Half the surface area of a box of these sides (the SAH compares areas, so the factor 2 is dropped). */
function halfArea(x: number, y: number, z: number): number {
  return x * y + y * z + z * x;
}
