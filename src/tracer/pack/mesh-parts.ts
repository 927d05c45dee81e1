/**
 * The parts a mesh hierarchy's nodes are split into as it is built (`mesh-bvh.ts`), and the
 * choice of each part's split: binned SAH over clusters above them (pbrt-v4's bucketing of
 * centroids, each cluster weighing its triangles), the Morton code split inside one, a leaf
 * where testing the triangles costs no more than splitting them.
 */

import { codeSplit, scanBox } from './mesh-morton.ts';
import { MAX_MESH_DEPTH, MESH_NODE_WIDTH } from '../layout.ts';

/** Triangles a leaf holds at most (unless the depth bound forces a larger one). */
export const MESH_LEAF_SIZE = 4;
/** Buckets of the binned SAH along the split axis. */
export const BIN_COUNT = 16;
/** A node visit's cost against one triangle test, for the SAH's leaf-or-split decision. */
const TRAVERSAL_COST = 3;
/** The deepest a split is made (a binary tree's depth), which bounds the wide tree's depth below `MAX_MESH_DEPTH`. */
export const SPLIT_DEPTH_LIMIT = MAX_MESH_DEPTH - 2;

/*
 * A part: a range that is on its way to becoming a child slot, with its boxes and the split
 * chosen for it. Either a range of clusters (positions in the clusters' order, above the
 * clusters) or a range of triangles (positions in code order, inside one cluster). Numbers (f64)
 * from its start:
 */
export const P_BOX = 0; // its box: min xyz, max xyz (6)
export const P_CENTRES = 6; // of clusters: the box of their doubled centroids (6)
export const P_FROM = 12;
export const P_TO = 13;
/** The split depth it was made at (its binary depth). */
export const P_DEPTH = 14;
/** The split chosen: a bucket (split after it), `MEDIAN_SPLIT`, `CODE_SPLIT`, or `NO_SPLIT` (a leaf). */
export const P_SPLIT = 15;
const P_AXIS = 16;
/** The bucketing: the doubled centroids' low end on the axis, buckets per unit, bucket count. */
const P_LOW = 17;
const P_SCALE = 18;
const P_BINS = 19;
/** With a bucket split (or a code split of a leaf's triangles at most, to cost it): the box of the first side and of the second (6 + 6). */
const P_FIRST_BOX = 20;
const P_SECOND_BOX = 26;
/** `CLUSTERS` or `TRIANGLES`: what [from, to) counts. */
export const P_KIND = 32;
/** Its triangles. */
export const P_TRIANGLES = 33;
/** With a bucket split, the first side's triangles; with a code split, where the second side starts. */
const P_FIRST = 34;
/** Of triangles: the cluster they are, when they are a whole one (its halves' boxes are known), else −1. */
export const P_CLUSTER = 35;
export const PART = 36;
export const NO_SPLIT = -3;
const MEDIAN_SPLIT = -2;
/** A part of triangles halved where its codes' highest differing bit changes (or at its middle, where they are equal). */
const CODE_SPLIT = -1;
export const CLUSTERS = 0;
export const TRIANGLES = 1;
/** Parts per node while it is being split: its slots and one spare. */
export const PARTS = MESH_NODE_WIDTH + 1;

/** The arrays a build works on, made once per mesh. */
export interface Build {
  /** Per position in code order: the triangle's index in the mesh, its code. */
  readonly sorted: Int32Array;
  readonly codes: Uint32Array;
  /** Per triangle, in the mesh's order: its f32 box (6). */
  readonly boxes: Float32Array;
  /** Per cluster (by index): its first position in code order and its end. */
  readonly clusterFrom: Int32Array;
  readonly clusterTo: Int32Array;
  /** Per position in the clusters' order (partitioned by the top's splits): the cluster, its f32 box (6). */
  readonly clusters: Int32Array;
  readonly clusterBoxes: Float32Array;
  /** Per cluster (by index): the boxes of its two halves at its code split (6 + 6). */
  readonly halfBoxes: Float32Array;
  readonly binCounts: Int32Array;
  readonly binBoxes: Float64Array;
  readonly rightBoxes: Float64Array;
  readonly rightCounts: Int32Array;
}


/** Writes the box and doubled-centroid box of positions [from, to) into `out[at..at + 12)`. */
export function scanBoxes(boxes: Float32Array, from: number, to: number, out: Float64Array, at: number): void {
  let x0 = Infinity, y0 = Infinity, z0 = Infinity, x1 = -Infinity, y1 = -Infinity, z1 = -Infinity;
  let cx0 = Infinity, cy0 = Infinity, cz0 = Infinity, cx1 = -Infinity, cy1 = -Infinity, cz1 = -Infinity;
  for (let o = from * 6; o < to * 6; o += 6) {
    const minX = boxes[o], minY = boxes[o + 1], minZ = boxes[o + 2], maxX = boxes[o + 3], maxY = boxes[o + 4], maxZ = boxes[o + 5];
    if (minX < x0) x0 = minX;
    if (minY < y0) y0 = minY;
    if (minZ < z0) z0 = minZ;
    if (maxX > x1) x1 = maxX;
    if (maxY > y1) y1 = maxY;
    if (maxZ > z1) z1 = maxZ;
    const cx = minX + maxX, cy = minY + maxY, cz = minZ + maxZ;
    if (cx < cx0) cx0 = cx;
    if (cx > cx1) cx1 = cx;
    if (cy < cy0) cy0 = cy;
    if (cy > cy1) cy1 = cy;
    if (cz < cz0) cz0 = cz;
    if (cz > cz1) cz1 = cz;
  }
  out[at] = x0; out[at + 1] = y0; out[at + 2] = z0; out[at + 3] = x1; out[at + 4] = y1; out[at + 5] = z1;
  out[at + 6] = cx0; out[at + 7] = cy0; out[at + 8] = cz0; out[at + 9] = cx1; out[at + 10] = cy1; out[at + 11] = cz1;
}

/** Half the surface area of the box at `box[at..at + 6)` (the SAH compares areas, so the factor 2 is dropped). */
export function boxHalfArea(box: Float64Array, at: number): number {
  return halfArea(box[at + 3] - box[at], box[at + 4] - box[at + 1], box[at + 5] - box[at + 2]);
}

/**
 * Chooses the part at `parts[p]`'s split: a leaf when it is small enough that testing its
 * triangles costs no more than splitting them (or at the depth bound); else, for clusters, the
 * SAH's bucket, or halves by position when the centroids do not spread; for triangles, the code
 * split. A part of one cluster becomes the part of its triangles first.
 */
export function decide(parts: Float64Array, p: number, b: Build): void {
  if (parts[p + P_KIND] === CLUSTERS && parts[p + P_TO] - parts[p + P_FROM] === 1) {
    const c = b.clusters[parts[p + P_FROM]];
    parts[p + P_KIND] = TRIANGLES;
    parts[p + P_CLUSTER] = c;
    parts[p + P_FROM] = b.clusterFrom[c];
    parts[p + P_TO] = b.clusterTo[c];
  }
  const from = parts[p + P_FROM] | 0, to = parts[p + P_TO] | 0;
  const n = parts[p + P_TRIANGLES];
  if (n <= 1 || parts[p + P_DEPTH] >= SPLIT_DEPTH_LIMIT) {
    parts[p + P_SPLIT] = NO_SPLIT;
    return;
  }
  if (parts[p + P_KIND] === TRIANGLES) {
    // The halves' boxes are scanned when the part is split (`splitPart`), here only when the
    // split's cost decides whether to make it.
    const middle = codeSplit(b.codes, from, to);
    parts[p + P_FIRST] = middle;
    parts[p + P_SPLIT] = CODE_SPLIT;
    if (n <= MESH_LEAF_SIZE) {
      scanBox(b.boxes, b.sorted, from, middle, parts, p + P_FIRST_BOX);
      scanBox(b.boxes, b.sorted, middle, to, parts, p + P_SECOND_BOX);
      const cost = boxHalfArea(parts, p + P_FIRST_BOX) * (middle - from) + boxHalfArea(parts, p + P_SECOND_BOX) * (to - middle);
      if (n <= TRAVERSAL_COST + cost / boxHalfArea(parts, p + P_BOX)) parts[p + P_SPLIT] = NO_SPLIT;
    }
    return;
  }
  const c = p + P_CENTRES;
  const spreadX = parts[c + 3] - parts[c], spreadY = parts[c + 4] - parts[c + 1], spreadZ = parts[c + 5] - parts[c + 2];
  const axis = spreadX >= spreadY && spreadX >= spreadZ ? 0 : spreadY >= spreadZ ? 1 : 2;
  const low = parts[c + axis];
  const spread = axis === 0 ? spreadX : axis === 1 ? spreadY : spreadZ;
  // A small part gets as many buckets as clusters: more could not separate them better. The
  // bucket of a doubled centroid is the same expression when binning and when partitioning.
  const bins = (to - from < BIN_COUNT ? to - from : BIN_COUNT) | 0;
  const scale = spread > 0 && spread < Infinity ? bins / spread : 0;
  parts[p + P_AXIS] = axis;
  parts[p + P_LOW] = low;
  parts[p + P_SCALE] = scale;
  parts[p + P_BINS] = bins;
  if (scale > 0) {
    binClusters(b, from, to, axis, low, scale, bins);
    const cost = bestSplit(bins, b, parts, p + P_FIRST_BOX);
    const split = cost.split;
    if (n <= MESH_LEAF_SIZE && (split < 0 || n <= TRAVERSAL_COST + cost.cost / boxHalfArea(parts, p + P_BOX))) {
      parts[p + P_SPLIT] = NO_SPLIT;
      return;
    }
    parts[p + P_SPLIT] = split < 0 ? MEDIAN_SPLIT : split;
    if (split >= 0) {
      for (let k = 0; k < 6; k++) parts[p + P_SECOND_BOX + k] = b.rightBoxes[split * 6 + k];
      parts[p + P_FIRST] = n - b.rightCounts[split];
    }
    return;
  }
  parts[p + P_SPLIT] = n <= MESH_LEAF_SIZE ? NO_SPLIT : MEDIAN_SPLIT;
}

/** Splits the part at `parts[p]` as `decide` chose, into the parts at `first` and `second` (undecided). */
export function splitPart(parts: Float64Array, p: number, first: number, second: number, b: Build): void {
  const from = parts[p + P_FROM] | 0, to = parts[p + P_TO] | 0;
  const split = parts[p + P_SPLIT] | 0;
  const kind = parts[p + P_KIND];
  let middle: number;
  if (split === CODE_SPLIT) {
    middle = parts[p + P_FIRST];
    const c = parts[p + P_CLUSTER];
    if (c >= 0) {
      for (let k = 0; k < 6; k++) {
        parts[first + P_BOX + k] = b.halfBoxes[c * 12 + k];
        parts[second + P_BOX + k] = b.halfBoxes[c * 12 + 6 + k];
      }
    } else {
      scanBox(b.boxes, b.sorted, from, middle, parts, first + P_BOX);
      scanBox(b.boxes, b.sorted, middle, to, parts, second + P_BOX);
    }
    parts[first + P_TRIANGLES] = middle - from;
    parts[second + P_TRIANGLES] = to - middle;
  } else if (split >= 0) {
    middle = partitionClusters(
      b.clusterBoxes, b.clusters, from, to, parts[p + P_AXIS] | 0, parts[p + P_LOW], parts[p + P_SCALE], parts[p + P_BINS] | 0, split,
      parts, first + P_CENTRES, second + P_CENTRES,
    );
    for (let k = 0; k < 6; k++) {
      parts[first + P_BOX + k] = parts[p + P_FIRST_BOX + k];
      parts[second + P_BOX + k] = parts[p + P_SECOND_BOX + k];
    }
    parts[first + P_TRIANGLES] = parts[p + P_FIRST];
    parts[second + P_TRIANGLES] = parts[p + P_TRIANGLES] - parts[p + P_FIRST];
  } else {
    // Every centroid in one place (or no finite spread): halves by position.
    middle = (from + to) >> 1;
    scanBoxes(b.clusterBoxes, from, middle, parts, first);
    scanBoxes(b.clusterBoxes, middle, to, parts, second);
    let firstTriangles = 0;
    for (let k = from; k < middle; k++) firstTriangles += b.clusterTo[b.clusters[k]] - b.clusterFrom[b.clusters[k]];
    parts[first + P_TRIANGLES] = firstTriangles;
    parts[second + P_TRIANGLES] = parts[p + P_TRIANGLES] - firstTriangles;
  }
  const depth = parts[p + P_DEPTH] + 1;
  parts[first + P_KIND] = kind;
  parts[first + P_CLUSTER] = -1;
  parts[first + P_FROM] = from;
  parts[first + P_TO] = middle;
  parts[first + P_DEPTH] = depth;
  parts[second + P_KIND] = kind;
  parts[second + P_CLUSTER] = -1;
  parts[second + P_FROM] = middle;
  parts[second + P_TO] = to;
  parts[second + P_DEPTH] = depth;
}

/**
 * Counts the triangles of the clusters at positions [from, to) into `bins` buckets by their
 * doubled centroid on `axis`, and takes each bucket's box. (Hot loops live in functions of their
 * own, where the arrays are locals the compiler keeps in registers.)
 */
function binClusters(b: Build, from: number, to: number, axis: number, low: number, scale: number, bins: number): void {
  const { clusterBoxes: boxes, clusters, clusterFrom, clusterTo, binCounts, binBoxes } = b;
  for (let k = 0; k < bins; k++) {
    binCounts[k] = 0;
    const q = k * 6;
    binBoxes[q] = Infinity;
    binBoxes[q + 1] = Infinity;
    binBoxes[q + 2] = Infinity;
    binBoxes[q + 3] = -Infinity;
    binBoxes[q + 4] = -Infinity;
    binBoxes[q + 5] = -Infinity;
  }
  for (let i = from; i < to; i++) {
    const o = i * 6;
    let bin = ((boxes[o + axis] + boxes[o + 3 + axis] - low) * scale) | 0;
    if (bin >= bins) bin = bins - 1;
    const c = clusters[i];
    binCounts[bin] += clusterTo[c] - clusterFrom[c];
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

/** What `bestSplit` found: the bucket to split after (−1 when every cluster fell in one) and its SAH cost. */
const found = { split: -1, cost: Infinity };

/**
 * The split of the SAH's least cost among the `bins` buckets' (after bucket b), with the box of
 * the buckets before it written into `leftBox[leftAt..leftAt + 6)`; `rightCounts` and
 * `rightBoxes` hold, for a split after bucket b, the triangles and box of buckets (b, bins).
 */
function bestSplit(bins: number, b: Build, leftBox: Float64Array, leftAt: number): typeof found {
  const { binCounts, binBoxes, rightCounts, rightBoxes } = b;
  let rx0 = Infinity, ry0 = Infinity, rz0 = Infinity, rx1 = -Infinity, ry1 = -Infinity, rz1 = -Infinity;
  let right = 0;
  for (let k = bins - 1; k > 0; k--) {
    const q = k * 6;
    if (binBoxes[q] < rx0) rx0 = binBoxes[q];
    if (binBoxes[q + 1] < ry0) ry0 = binBoxes[q + 1];
    if (binBoxes[q + 2] < rz0) rz0 = binBoxes[q + 2];
    if (binBoxes[q + 3] > rx1) rx1 = binBoxes[q + 3];
    if (binBoxes[q + 4] > ry1) ry1 = binBoxes[q + 4];
    if (binBoxes[q + 5] > rz1) rz1 = binBoxes[q + 5];
    right += binCounts[k];
    const r = (k - 1) * 6;
    rightCounts[k - 1] = right;
    rightBoxes[r] = rx0; rightBoxes[r + 1] = ry0; rightBoxes[r + 2] = rz0;
    rightBoxes[r + 3] = rx1; rightBoxes[r + 4] = ry1; rightBoxes[r + 5] = rz1;
  }
  let lx0 = Infinity, ly0 = Infinity, lz0 = Infinity, lx1 = -Infinity, ly1 = -Infinity, lz1 = -Infinity;
  let left = 0;
  let bestCost = Infinity;
  let split = -1;
  for (let k = 0; k < bins - 1; k++) {
    const q = k * 6;
    if (binBoxes[q] < lx0) lx0 = binBoxes[q];
    if (binBoxes[q + 1] < ly0) ly0 = binBoxes[q + 1];
    if (binBoxes[q + 2] < lz0) lz0 = binBoxes[q + 2];
    if (binBoxes[q + 3] > lx1) lx1 = binBoxes[q + 3];
    if (binBoxes[q + 4] > ly1) ly1 = binBoxes[q + 4];
    if (binBoxes[q + 5] > lz1) lz1 = binBoxes[q + 5];
    left += binCounts[k];
    if (left === 0 || rightCounts[k] === 0) continue;
    const r = k * 6;
    const x = lx1 - lx0, y = ly1 - ly0, z = lz1 - lz0;
    const rx = rightBoxes[r + 3] - rightBoxes[r], ry = rightBoxes[r + 4] - rightBoxes[r + 1], rz = rightBoxes[r + 5] - rightBoxes[r + 2];
    const splitCost = (x * y + y * z + z * x) * left + (rx * ry + ry * rz + rz * rx) * rightCounts[k];
    if (splitCost < bestCost) {
      bestCost = splitCost;
      split = k;
      leftBox[leftAt] = lx0; leftBox[leftAt + 1] = ly0; leftBox[leftAt + 2] = lz0;
      leftBox[leftAt + 3] = lx1; leftBox[leftAt + 4] = ly1; leftBox[leftAt + 5] = lz1;
    }
  }
  found.split = split;
  found.cost = bestCost;
  return found;
}

/**
 * Moves the clusters at positions [from, to) whose bucket is at most `split` before the others
 * (their boxes and indices together), writing the doubled-centroid box of the first side and of
 * the second into `out[firstAt..]` and `out[secondAt..]` (6 each). Returns where the second side starts.
 */
function partitionClusters(
  boxes: Float32Array, order: Int32Array, from: number, to: number, axis: number, low: number, scale: number, bins: number,
  split: number, out: Float64Array, firstAt: number, secondAt: number,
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
  out[firstAt] = lcx0; out[firstAt + 1] = lcy0; out[firstAt + 2] = lcz0;
  out[firstAt + 3] = lcx1; out[firstAt + 4] = lcy1; out[firstAt + 5] = lcz1;
  out[secondAt] = rcx0; out[secondAt + 1] = rcy0; out[secondAt + 2] = rcz0;
  out[secondAt + 3] = rcx1; out[secondAt + 4] = rcy1; out[secondAt + 5] = rcz1;
  return i;
}

/** Half the surface area of a box of these sides. */
function halfArea(x: number, y: number, z: number): number {
  return x * y + y * z + z * x;
}
