/**
 * Builds the bounding volume hierarchy over the items that have a finite extent (spheres,
 * portals, and any shape whose limits close it), when the scene is packed. Unbounded items (a
 * plane without limits, an uncut cylinder or cone) are listed apart and tested on every ray.
 *
 * Median splits on the axis where the items' centres spread most, leaves of up to `LEAF_SIZE`
 * items; the nodes are written depth first in the `NodeField` layout, each inner node followed
 * by its lower child, so a walk can take the child nearer the ray first by the sign of the ray
 * on the split axis. The build sorts the items once per axis by centre (a radix sort of the
 * centres' bits) and then splits each node by partitioning the three sorted lists stably, in
 * place (no objects per item): linear work per level, where a selection at every node cost more.
 */

import { MAX_BVH_DEPTH, NODE_STRIDE, NodeField } from '../layout.ts';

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

/** A hierarchy as `buildBvh` builds it, with the centres it split by: 3 per item (x y z), 0 for an unbounded item. */
export interface BuiltBvh extends BvhLayout {
  readonly centres: Float64Array;
}

/**
 * Builds the hierarchy of `count` items. `boxOf(i, out)` writes item i's world box (min xyz, max
 * xyz) into `out[0..5]` and returns true, or returns false when the item is unbounded.
 */
export function buildBvh(count: number, boxOf: (item: number, out: Float64Array) => boolean): BuiltBvh {
  // The working arrays share one buffer: a large scene's heap is spared a full collection per array.
  const scratch = new ArrayBuffer(count * 6 * 8 + count * 5 * 4);
  const boxes = new Float64Array(scratch, 0, count * 6);
  const lists = [0, 1, 2].map((axis) => new Int32Array(scratch, count * 6 * 8 + axis * count * 4, count)) as unknown as ItemLists;
  const leaves = new Int32Array(scratch, count * 6 * 8 + 3 * count * 4, count);
  const spare = new Int32Array(scratch, count * 6 * 8 + 4 * count * 4, count);
  const centres = new Float64Array(count * 3);
  const bounded = lists[0];
  const unbounded: number[] = [];
  const box = new Float64Array(6);
  let boundedCount = 0;
  let centresCompare = true;
  for (let i = 0; i < count; i++) {
    if (!boxOf(i, box)) {
      unbounded.push(i);
      continue;
    }
    for (let k = 0; k < 6; k++) boxes[i * 6 + k] = box[k];
    for (let k = 0; k < 3; k++) {
      const centre = (box[k] + box[k + 3]) / 2;
      // A NaN centre (a box of infinite extent both ways) is ordered by no sort.
      if (centre !== centre) centresCompare = false;
      centres[i * 3 + k] = centre;
    }
    bounded[boundedCount++] = i;
  }
  const order = lists.map((list) => list.subarray(0, boundedCount)) as unknown as ItemLists;
  const split = centresCompare ? presortedSplit(order, centres, spare) : selectingSplit(order[0], centres);
  const nodes = new Float64Array(boundedCount > 0 ? subtreeNodes(boundedCount, 0) * NODE_STRIDE : 0);
  let nodeCount = 0;
  let leafCount = 0;
  const items = order[0];

  // Builds the subtree of the items at [from, to) of the lists at the next free node. A node's box
  // is the union of its children's (the same numbers as a scan of its items: min and max do not
  // depend on order).
  const build = (from: number, to: number, depth: number): void => {
    const node = nodeCount++;
    const b = node * NODE_STRIDE;
    if (to - from <= LEAF_SIZE || depth >= MAX_BVH_DEPTH - 2) {
      let minX = Infinity, minY = Infinity, minZ = Infinity, maxX = -Infinity, maxY = -Infinity, maxZ = -Infinity;
      for (let k = from; k < to; k++) {
        const o = items[k] * 6;
        if (boxes[o] < minX) minX = boxes[o];
        if (boxes[o + 1] < minY) minY = boxes[o + 1];
        if (boxes[o + 2] < minZ) minZ = boxes[o + 2];
        if (boxes[o + 3] > maxX) maxX = boxes[o + 3];
        if (boxes[o + 4] > maxY) maxY = boxes[o + 4];
        if (boxes[o + 5] > maxZ) maxZ = boxes[o + 5];
      }
      nodes[b + NodeField.Min] = minX;
      nodes[b + NodeField.Min + 1] = minY;
      nodes[b + NodeField.Min + 2] = minZ;
      nodes[b + NodeField.Max] = maxX;
      nodes[b + NodeField.Max + 1] = maxY;
      nodes[b + NodeField.Max + 2] = maxZ;
      // Drawn order within a leaf, as a plain loop over the items would meet them.
      for (let k = from; k < to; k++) {
        const item = items[k];
        let at = leafCount + (k - from);
        while (at > leafCount && leaves[at - 1] > item) {
          leaves[at] = leaves[at - 1];
          at--;
        }
        leaves[at] = item;
      }
      nodes[b + NodeField.Next] = leafCount;
      nodes[b + NodeField.Kind] = to - from;
      leafCount += to - from;
      return;
    }
    const half = (from + to) >> 1;
    nodes[b + NodeField.Kind] = -1 - split(from, to, half);
    build(from, half, depth + 1);
    const second = nodeCount;
    nodes[b + NodeField.Next] = second;
    build(half, to, depth + 1);
    const first = (node + 1) * NODE_STRIDE;
    const other = second * NODE_STRIDE;
    for (let k = 0; k < 3; k++) {
      const min = nodes[other + NodeField.Min + k], max = nodes[other + NodeField.Max + k];
      nodes[b + NodeField.Min + k] = min < nodes[first + NodeField.Min + k] ? min : nodes[first + NodeField.Min + k];
      nodes[b + NodeField.Max + k] = max > nodes[first + NodeField.Max + k] ? max : nodes[first + NodeField.Max + k];
    }
  };
  if (boundedCount > 0) build(0, boundedCount, 0);
  // (The leaves are a view of the scratch buffer, many times their size: their copy lets it go.)
  return { nodes, leaves: leaves.slice(0, boundedCount), unbounded: Int32Array.from(unbounded), centres };
}

/** Item indices, one list per axis (x, y, z). */
type ItemLists = readonly [Int32Array, Int32Array, Int32Array];

/**
 * Splits a node: arranges its items, at [from, to) of the lists, so that [from, half) holds the
 * lower half on the axis of widest spread of their centres (by centre on it, then by index, a total
 * order), and returns that axis.
 */
type Split = (from: number, to: number, half: number) => number;

/**
 * The split of a build whose lists start sorted, each by centre on its axis then by index, and
 * stay so within each node: a node's spread on an axis is its last centre less its first, its
 * lower half the first half of that axis's list, and the other two lists are partitioned stably
 * by it. One sort per axis, then linear work per level, in place of a selection at every node.
 * `centres` are 3 per item; the lists hold the bounded items (in index order in the first) and
 * are sorted here; `spare` holds as many items.
 */
function presortedSplit(lists: ItemLists, centres: Float64Array, spare: Int32Array): Split {
  const count = lists[0].length;
  const words = new Uint32Array(count * 4);
  for (let axis = 2; axis >= 0; axis--) sortByCentre(lists[0], centres, axis, lists[axis], words, spare);
  // Per item, the last split that put it in a lower half: a node's mark needs no clearing.
  const lowerAt = new Int32Array(centres.length / 3).fill(-1);
  let splits = 0;
  return (from, to, half) => {
    const axis = widestAxis(
      centres[lists[0][to - 1] * 3] - centres[lists[0][from] * 3],
      centres[lists[1][to - 1] * 3 + 1] - centres[lists[1][from] * 3 + 1],
      centres[lists[2][to - 1] * 3 + 2] - centres[lists[2][from] * 3 + 2],
    );
    const mark = splits++;
    const chosen = lists[axis];
    for (let k = from; k < half; k++) lowerAt[chosen[k]] = mark;
    for (let other = 0; other < 3; other++) {
      if (other === axis) continue;
      const list = lists[other];
      let lower = from, upper = 0;
      for (let k = from; k < to; k++) {
        const item = list[k];
        if (lowerAt[item] === mark) list[lower++] = item;
        else spare[upper++] = item;
      }
      for (let k = 0; k < upper; k++) list[half + k] = spare[k];
    }
    return axis;
  };
}

/** Bits of a digit of the radix sort by centre: a 64-bit key in six passes of at most 11 bits. */
const DIGIT_BITS = 11;
const DIGITS = 6;
const DIGIT_VALUES = 1 << DIGIT_BITS;
const DIGIT_MASK = DIGIT_VALUES - 1;

/**
 * Writes into `out` the items of `items` (ascending indices) sorted by centre on `axis`, then by
 * index: a stable radix sort (least significant digit first) of the centres' bits made to order
 * as the numbers do (the sign bit flipped, or every bit for a negative number; −0 as 0, as the
 * comparisons of a build treat them), passing over digits that all keys share. The keys' two
 * words move with the items, so that each pass reads in order. `out` may be `items`; `words`
 * (4 per item) and `spare` (as many as `items`) are scratch.
 */
function sortByCentre(items: Int32Array, centres: Float64Array, axis: number, out: Int32Array, words: Uint32Array, spare: Int32Array): void {
  const count = items.length;
  const keys = new Float64Array(words.buffer, words.byteOffset, count);
  for (let k = 0; k < count; k++) keys[k] = centres[items[k] * 3 + axis] + 0;
  const counts = new Int32Array(DIGITS * DIGIT_VALUES);
  // The keys' words, as [low, high] per item, here and in the second half of `words`, read from
  // one and written to the other by turns; the items with them, from `out` and `spare`.
  let words0 = words.subarray(0, count * 2), words1 = words.subarray(count * 2, count * 4);
  let items0 = spare.subarray(0, count), items1 = out;
  for (let k = 0; k < count; k++) {
    // Little-endian: the low word first.
    let low = words0[k * 2], high = words0[k * 2 + 1];
    if (high >>> 31) {
      low = ~low >>> 0;
      high = ~high >>> 0;
    } else high = (high | 0x80000000) >>> 0;
    words0[k * 2] = low;
    words0[k * 2 + 1] = high;
    // The six digits: 11, 11 and 10 bits of each word, the low word's first.
    counts[low & DIGIT_MASK]++;
    counts[DIGIT_VALUES + ((low >>> DIGIT_BITS) & DIGIT_MASK)]++;
    counts[2 * DIGIT_VALUES + (low >>> (2 * DIGIT_BITS))]++;
    counts[3 * DIGIT_VALUES + (high & DIGIT_MASK)]++;
    counts[4 * DIGIT_VALUES + ((high >>> DIGIT_BITS) & DIGIT_MASK)]++;
    counts[5 * DIGIT_VALUES + (high >>> (2 * DIGIT_BITS))]++;
  }
  items0.set(items);
  for (let d = 0; d < DIGITS; d++) {
    const at = d * DIGIT_VALUES;
    const word = d < 3 ? 0 : 1;
    const shift = (d % 3) * DIGIT_BITS;
    if (counts[at + ((words0[word] >>> shift) & DIGIT_MASK)] === count) continue;
    let start = 0;
    for (let v = 0; v < DIGIT_VALUES; v++) {
      const n = counts[at + v];
      counts[at + v] = start;
      start += n;
    }
    for (let k = 0; k < count; k++) {
      const low = words0[k * 2], high = words0[k * 2 + 1];
      const to = counts[at + (((word === 0 ? low : high) >>> shift) & DIGIT_MASK)]++;
      words1[to * 2] = low;
      words1[to * 2 + 1] = high;
      items1[to] = items0[k];
    }
    [words0, words1] = [words1, words0];
    [items0, items1] = [items1, items0];
  }
  if (items0 !== out) out.set(items0);
}

/**
 * The split of a build whose centres do not all compare (some is NaN): a scan of the node's
 * centres for their spread, and a selection of its lower half in `order` in place.
 */
function selectingSplit(order: Int32Array, centres: Float64Array): Split {
  return (from, to, half) => {
    let lowX = Infinity, lowY = Infinity, lowZ = Infinity, highX = -Infinity, highY = -Infinity, highZ = -Infinity;
    for (let k = from; k < to; k++) {
      const c = order[k] * 3;
      const x = centres[c], y = centres[c + 1], z = centres[c + 2];
      if (x < lowX) lowX = x;
      if (x > highX) highX = x;
      if (y < lowY) lowY = y;
      if (y > highY) highY = y;
      if (z < lowZ) lowZ = z;
      if (z > highZ) highZ = z;
    }
    const axis = widestAxis(highX - lowX, highY - lowY, highZ - lowZ);
    selectMedian(order, centres, axis, from, to, half);
    return axis;
  };
}

/**
 * How many nodes the subtree of `count` items `depth` below the root has: its shape depends on
 * the count alone (a leaf, or halves of ⌊count/2⌋ and the rest), so the nodes are allocated once.
 */
function subtreeNodes(count: number, depth: number): number {
  if (count <= LEAF_SIZE || depth >= MAX_BVH_DEPTH - 2) return 1;
  const lower = count >> 1;
  const first = subtreeNodes(lower, depth + 1);
  // The halves differ by at most one item, so most levels need one count, not two.
  return 1 + first + (count - lower === lower ? first : subtreeNodes(count - lower, depth + 1));
}

/**
 * Reorders order[from, to) so that order[k] is the item a full sort would put there, with every
 * item before it coming before it (Hoare's selection, in place). Items are ordered by centre on
 * `axis` (`centres`, 3 per item), then by index, so the order is total but for NaN centres.
 */
function selectMedian(order: Int32Array, centres: Float64Array, axis: number, from: number, to: number, k: number): void {
  const key = (at: number) => centres[order[at] * 3 + axis];
  let low = from;
  let high = to - 1;
  while (low < high) {
    const middle = (low + high) >> 1;
    const pivot = order[middle];
    const pivotKey = key(middle);
    let i = low;
    let j = high;
    while (i <= j) {
      while (key(i) < pivotKey || (key(i) === pivotKey && order[i] < pivot)) i++;
      while (pivotKey < key(j) || (pivotKey === key(j) && pivot < order[j])) j--;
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

/**
 * The hierarchy `buildBvh(count, boxOf)` would build, made from `earlier` (what it built of the
 * same items before some moved) when it would split every node the same way: refits the boxes of
 * the nodes above the items marked in `moved`, or returns null when a fresh build would differ
 * (a moved item became bounded or unbounded, or at a node above a moved item the axis of widest
 * spread or the lower half on it changed). The tree a build makes depends on its items' centres
 * only through those choices, so a tree that passes is the fresh one, node for node. `earlier` is
 * only read; only the moved items and their leaves' other items are boxed.
 */
export function refitBvh(earlier: BuiltBvh, count: number, boxOf: (item: number, out: Float64Array) => boolean, moved: Uint8Array): BuiltBvh | null {
  // The earlier centres (only read) until one moves, then a copy of them.
  let centres = earlier.centres;
  const box = new Float64Array(6);
  // Whether a moved item's centre moved: the splits depend on the centres alone, so while none
  // did (a sphere's radius changed, say) every split stands and only boxes are refitted.
  let centreMoved = false;
  for (let i = 0; i < count; i++) {
    if (!moved[i]) continue;
    const bounded = boxOf(i, box);
    if (bounded === isUnbounded(earlier.unbounded, i)) return null;
    if (!bounded) continue;
    for (let k = 0; k < 3; k++) {
      const centre = (box[k] + box[k + 3]) / 2;
      if (Object.is(centre, centres[i * 3 + k])) continue;
      if (centre !== centres[i * 3 + k]) centreMoved = true;
      if (centres === earlier.centres) centres = earlier.centres.slice();
      centres[i * 3 + k] = centre;
    }
  }
  const nodes = earlier.nodes.slice();
  const { leaves } = earlier;

  /** The centre of `item` on `axis` precedes that of `other` in the build's order (centre, then index). */
  const precedes = (item: number, other: number, axis: number) => {
    const a = centres[item * 3 + axis], b = centres[other * 3 + axis];
    return a < b || (a === b && item < other);
  };
  /** The first leaf slot of `node`'s subtree and the end of its last (depth first, its leaves are one run). */
  const leafRange = (node: number): [number, number] => {
    let first = node;
    while (nodes[first * NODE_STRIDE + NodeField.Kind] < 0) first++;
    let last = node;
    while (nodes[last * NODE_STRIDE + NodeField.Kind] < 0) last = nodes[last * NODE_STRIDE + NodeField.Next];
    return [nodes[first * NODE_STRIDE + NodeField.Next], nodes[last * NODE_STRIDE + NodeField.Next] + nodes[last * NODE_STRIDE + NodeField.Kind]];
  };
  // Refits the subtree at `node`; returns whether it holds a moved item, or null when a split changes.
  const refit = (node: number): boolean | null => {
    const b = node * NODE_STRIDE;
    const kind = nodes[b + NodeField.Kind];
    if (kind >= 0) {
      const from = nodes[b + NodeField.Next];
      let any = false;
      for (let k = from; k < from + kind; k++) if (moved[leaves[k]]) any = true;
      if (!any) return false;
      // Boxes hold no −0 (each is widened by a pad), so min and max do not depend on order.
      for (let k = 0; k < 3; k++) {
        nodes[b + NodeField.Min + k] = Infinity;
        nodes[b + NodeField.Max + k] = -Infinity;
      }
      for (let s = from; s < from + kind; s++) {
        boxOf(leaves[s], box);
        for (let k = 0; k < 3; k++) {
          if (box[k] < nodes[b + NodeField.Min + k]) nodes[b + NodeField.Min + k] = box[k];
          if (box[k + 3] > nodes[b + NodeField.Max + k]) nodes[b + NodeField.Max + k] = box[k + 3];
        }
      }
      return true;
    }
    const firstChild = node + 1;
    const second = nodes[b + NodeField.Next];
    const lower = refit(firstChild);
    if (lower === null) return null;
    const upper = refit(second);
    if (upper === null) return null;
    if (!lower && !upper) return false;
    if (centreMoved && !splitStands(node, kind)) return null;
    const first = firstChild * NODE_STRIDE, other = second * NODE_STRIDE;
    for (let k = 0; k < 3; k++) {
      const min = nodes[other + NodeField.Min + k], max = nodes[other + NodeField.Max + k];
      nodes[b + NodeField.Min + k] = min < nodes[first + NodeField.Min + k] ? min : nodes[first + NodeField.Min + k];
      nodes[b + NodeField.Max + k] = max > nodes[first + NodeField.Max + k] ? max : nodes[first + NodeField.Max + k];
    }
    return true;
  };
  // Whether a build would split inner node `node` (of kind `kind`) as it is: its axis is the one
  // of widest spread of its items' centres, and its lower child's items all come first on it.
  const splitStands = (node: number, kind: number): boolean => {
    const [from, to] = leafRange(node);
    const low = [Infinity, Infinity, Infinity], high = [-Infinity, -Infinity, -Infinity];
    for (let s = from; s < to; s++) {
      const c = leaves[s] * 3;
      for (let k = 0; k < 3; k++) {
        const x = centres[c + k];
        if (x < low[k]) low[k] = x;
        if (x > high[k]) high[k] = x;
      }
    }
    if (widestAxis(high[0] - low[0], high[1] - low[1], high[2] - low[2]) !== -1 - kind) return false;
    const axis = -1 - kind;
    const [, half] = leafRange(node + 1);
    let lastLower = leaves[from], firstUpper = leaves[half];
    for (let s = from; s < half; s++) if (precedes(lastLower, leaves[s], axis)) lastLower = leaves[s];
    for (let s = half; s < to; s++) if (precedes(leaves[s], firstUpper, axis)) firstUpper = leaves[s];
    return precedes(lastLower, firstUpper, axis);
  };
  if (nodes.length > 0 && refit(0) === null) return null;
  return { nodes, leaves, unbounded: earlier.unbounded, centres };
}

/** Whether `item` is in `unbounded` (ascending item indices). */
function isUnbounded(unbounded: Int32Array, item: number): boolean {
  let low = 0, high = unbounded.length;
  while (low < high) {
    const middle = (low + high) >> 1;
    if (unbounded[middle] < item) low = middle + 1;
    else high = middle;
  }
  return low < unbounded.length && unbounded[low] === item;
}

/** The axis a node is split on, by its centres' spread per axis: the widest, x before y before z on a tie. */
function widestAxis(spreadX: number, spreadY: number, spreadZ: number): number {
  return spreadX >= spreadY && spreadX >= spreadZ ? 0 : spreadY >= spreadZ ? 1 : 2;
}
