/**
 * Builds the bounding volume hierarchy over the items that have a finite extent (spheres,
 * portals, and any shape whose limits close it), when the scene is packed. Unbounded items (a
 * plane without limits, an uncut cylinder or cone) are listed apart and tested on every ray.
 *
 * Median splits on the axis where the items' centres spread most, leaves of up to `LEAF_SIZE`
 * items; the nodes are written depth first in the `NodeField` layout, each inner node followed
 * by its lower child, so a walk can take the child nearer the ray first by the sign of the ray
 * on the split axis. The build partitions index arrays in place (no objects per item), so a
 * million items build in well under a second.
 */

import { MAX_BVH_DEPTH, NODE_STRIDE, NodeField } from './layout.ts';

/** Items per leaf at most; below this a split costs more than it saves. */
const LEAF_SIZE = 4;

export interface BvhLayout {
  /** `NODE_STRIDE` numbers per node, as `NodeField` lays them out. */
  readonly nodes: Float64Array;
  /** Item indices of the leaves, in drawn order within each leaf. */
  readonly leaves: Int32Array;
  /** Item indices of the unbounded items, in drawn order. */
  readonly unbounded: Int32Array;
}

/**
 * Builds the hierarchy of `count` items. `boxOf(i, out)` writes item i's world box (min xyz, max
 * xyz) into `out[0..5]` and returns true, or returns false when the item is unbounded.
 */
export function buildBvh(count: number, boxOf: (item: number, out: Float64Array) => boolean): BvhLayout {
  const boxes = new Float64Array(count * 6);
  const centres = new Float64Array(count * 3);
  const bounded = new Int32Array(count);
  const unbounded: number[] = [];
  const box = new Float64Array(6);
  let boundedCount = 0;
  for (let i = 0; i < count; i++) {
    if (!boxOf(i, box)) {
      unbounded.push(i);
      continue;
    }
    for (let k = 0; k < 6; k++) boxes[i * 6 + k] = box[k];
    for (let k = 0; k < 3; k++) centres[i * 3 + k] = (box[k] + box[k + 3]) / 2;
    bounded[boundedCount++] = i;
  }

  const order = bounded.subarray(0, boundedCount);
  let nodes = new Float64Array(Math.max(1, Math.ceil(boundedCount / 2)) * NODE_STRIDE);
  let nodeCount = 0;
  const leaves = new Int32Array(boundedCount);
  let leafCount = 0;

  // Builds the subtree of order[from, to) at the next free node.
  const build = (from: number, to: number, depth: number): void => {
    const node = nodeCount++;
    if (nodeCount * NODE_STRIDE > nodes.length) {
      const grown = new Float64Array(nodes.length * 2);
      grown.set(nodes);
      nodes = grown;
    }
    const b = node * NODE_STRIDE;
    let minX = Infinity, minY = Infinity, minZ = Infinity, maxX = -Infinity, maxY = -Infinity, maxZ = -Infinity;
    let lowX = Infinity, lowY = Infinity, lowZ = Infinity, highX = -Infinity, highY = -Infinity, highZ = -Infinity;
    for (let k = from; k < to; k++) {
      const i = order[k];
      const o = i * 6;
      if (boxes[o] < minX) minX = boxes[o];
      if (boxes[o + 1] < minY) minY = boxes[o + 1];
      if (boxes[o + 2] < minZ) minZ = boxes[o + 2];
      if (boxes[o + 3] > maxX) maxX = boxes[o + 3];
      if (boxes[o + 4] > maxY) maxY = boxes[o + 4];
      if (boxes[o + 5] > maxZ) maxZ = boxes[o + 5];
      const c = i * 3;
      if (centres[c] < lowX) lowX = centres[c];
      if (centres[c] > highX) highX = centres[c];
      if (centres[c + 1] < lowY) lowY = centres[c + 1];
      if (centres[c + 1] > highY) highY = centres[c + 1];
      if (centres[c + 2] < lowZ) lowZ = centres[c + 2];
      if (centres[c + 2] > highZ) highZ = centres[c + 2];
    }
    nodes[b + NodeField.Min] = minX;
    nodes[b + NodeField.Min + 1] = minY;
    nodes[b + NodeField.Min + 2] = minZ;
    nodes[b + NodeField.Max] = maxX;
    nodes[b + NodeField.Max + 1] = maxY;
    nodes[b + NodeField.Max + 2] = maxZ;
    if (to - from <= LEAF_SIZE || depth >= MAX_BVH_DEPTH - 2) {
      // Drawn order within a leaf, as a plain loop over the items would meet them.
      const leaf = order.subarray(from, to).sort();
      nodes[b + NodeField.Next] = leafCount;
      nodes[b + NodeField.Kind] = leaf.length;
      leaves.set(leaf, leafCount);
      leafCount += leaf.length;
      return;
    }
    const spreadX = highX - lowX, spreadY = highY - lowY, spreadZ = highZ - lowZ;
    const axis = spreadX >= spreadY && spreadX >= spreadZ ? 0 : spreadY >= spreadZ ? 1 : 2;
    const half = (from + to) >> 1;
    selectMedian(order, centres, axis, from, to, half);
    nodes[b + NodeField.Kind] = -1 - axis;
    build(from, half, depth + 1);
    nodes[b + NodeField.Next] = nodeCount;
    build(half, to, depth + 1);
  };
  if (boundedCount > 0) build(0, boundedCount, 0);
  return { nodes: nodes.slice(0, nodeCount * NODE_STRIDE), leaves, unbounded: Int32Array.from(unbounded) };
}

/** Whether item a comes before item b along `axis` (by centre, then by index, so the order is total). */
function before(centres: Float64Array, axis: number, a: number, b: number): boolean {
  const ca = centres[a * 3 + axis];
  const cb = centres[b * 3 + axis];
  return ca < cb || (ca === cb && a < b);
}

/**
 * Reorders order[from, to) so that order[k] is the item a full sort would put there, with every
 * item before it coming before it (Hoare's selection, in place).
 */
function selectMedian(order: Int32Array, centres: Float64Array, axis: number, from: number, to: number, k: number): void {
  let low = from;
  let high = to - 1;
  while (low < high) {
    const pivot = order[(low + high) >> 1];
    let i = low;
    let j = high;
    while (i <= j) {
      while (before(centres, axis, order[i], pivot)) i++;
      while (before(centres, axis, pivot, order[j])) j--;
      if (i <= j) {
        const swap = order[i];
        order[i] = order[j];
        order[j] = swap;
        i++;
        j--;
      }
    }
    if (k <= j) high = j;
    else if (k >= i) low = i;
    else return;
  }
}
