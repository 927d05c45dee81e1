/**
 * Builds a triangle mesh's own hierarchy, in object space, when the scene is packed: a wide
 * hierarchy (`MeshNodeField`, four child slots a node), in the way of HLBVH (Pantaleoni and
 * Luebke, 2010; Garanzha, Pantaleoni and McAllister, 2011):
 *
 * 1. The triangles are sorted once by the Morton code of their centroid (a radix sort), in the
 *    cube around the mesh, so that every cell of the code's grid is a contiguous run of them.
 * 2. The runs are cut into clusters where the codes' highest differing bit changes (Karras, 2012),
 *    each a small cell of space of at most `count / TOP_CLUSTERS` triangles (at least 1, at most
 *    `CLUSTER_SIZE`).
 * 3. The top of the hierarchy is built over the clusters by binned surface area heuristic (pbrt-v4's
 *    `BVHAggregate::buildRecursive`, with its bucketing of centroids, each cluster weighing its
 *    triangles), on the axis where the centroids spread most.
 * 4. Inside a cluster, a part is halved where its codes' highest bit changes: the sorted order
 *    gives that split with no pass to choose it, and a cluster's boxes are in cache.
 *
 * A node's four children are what a binary tree's node would have two levels down: its range is
 * split, then the child of the largest area is split again, until there are four or only leaves
 * are left (Wald, Benthin and Boulos, 2008, collapse a binary tree so; here the splits are made in
 * that order as the tree is built, with no binary tree in between).
 *
 * Everything lives in typed arrays (an f32 box per triangle and per cluster), so a million
 * triangles build without an object per triangle. Those boxes make the nodes' boxes too, stepped
 * outward (`stepDown`). Only a cluster's box and index move while the top is partitioned; the
 * triangles stay in code order.
 *
 * The nodes are depth first, each after its parent. The triangles are written in leaf order as
 * the leaves are made (`writeNode`): a leaf is the contiguous range `[Child, Child + Count)` of the
 * packed triangles, with no index list between.
 *
 * A mesh drawn by several items, or packed again after an edit, is built once: hierarchies are
 * kept by the `TriangleMesh` object (a WeakMap, so a mesh no scene holds is let go).
 */

import type { TriangleMesh } from '../../scene-lang/index.ts';
import { boxesInCodeOrder, codeSplit, cutClusters, sortByMortonCode, triangleBoxes } from './mesh-morton.ts';
import { MAX_MESH_DEPTH, MESH_INNER_CHILD, MESH_NODE_BYTES, MESH_NODE_WIDTH, MeshNodeField } from '../layout.ts';

/** Triangles a leaf holds at most (unless the depth bound forces a larger one). */
export const MESH_LEAF_SIZE = 4;
/** Buckets of the binned SAH along the split axis. */
const BIN_COUNT = 16;
/** A node visit's cost against one triangle test, for the SAH's leaf-or-split decision. */
const TRAVERSAL_COST = 3;
/**
 * Triangles a cluster holds at most (unless they share one Morton code): the SAH chooses the
 * splits above clusters, the codes below. Larger clusters build faster and cull a little worse
 * (the terrain's: 4 % more SAH cost at 128 than the SAH over every triangle).
 */
const CLUSTER_SIZE = 128;
/**
 * Clusters aimed at: a mesh of fewer than this many triangles gets clusters of one (the SAH over
 * every triangle, which costs little at that size), a larger one clusters of about
 * `count / TOP_CLUSTERS` (up to `CLUSTER_SIZE`), so that the SAH's passes stay short.
 */
const TOP_CLUSTERS = 8192;
/**
 * The mesh's object-space box (which the scene's hierarchy culls the item by, in f64) is widened
 * by this fraction of its largest coordinate, so that the scene's slab test's rounding never
 * culls a hit on its face.
 */
const BOX_PAD = 1e-9;
/** 32-bit words of a node. */
const NODE_WORDS = MESH_NODE_BYTES / 4;
// The layout's numbers as local constants: a bundler that compiles one file at a time reads an
// imported enum's member through the module on every use.
const WIDTH = MESH_NODE_WIDTH;
const INNER = MESH_INNER_CHILD;
const MIN_X = MeshNodeField.MinX, MIN_Y = MeshNodeField.MinY, MIN_Z = MeshNodeField.MinZ;
const MAX_X = MeshNodeField.MaxX, MAX_Y = MeshNodeField.MaxY, MAX_Z = MeshNodeField.MaxZ;
const CHILD = MeshNodeField.Child, COUNT = MeshNodeField.Count;
/** The deepest a split is made (a binary tree's depth), which bounds the wide tree's depth below `MAX_MESH_DEPTH`. */
const SPLIT_DEPTH_LIMIT = MAX_MESH_DEPTH - 2;

export interface MeshHierarchy {
  /** `MESH_NODE_BYTES` per node (`MeshNodeField`); empty for a mesh with no triangles. */
  readonly nodes: ArrayBuffer;
  readonly nodeCount: number;
  /** Three vertex indices per triangle, in leaf order. */
  readonly triangles: Int32Array;
  /** The mesh's object-space box (min xyz, max xyz) in f64, padded by `BOX_PAD`. */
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

/**
 * The f32 a step (one or two units in the last place) below f32 x, or above: x·2⁻²³ is at least a
 * unit and under two, and the tiny term steps off zero. The triangles' boxes are rounded to the
 * nearest f32 (a union of them is the nearest f32 of the union, rounding being monotonic), so
 * that step rounds a slot's box outward from the triangles' own. ±∞ stays.
 */
function stepDown(x: number): number {
  return x === -Infinity || x === Infinity ? x : Math.fround(x - Math.abs(x) * 1.1920928955078125e-7 - 1.401298464324817e-45);
}
function stepUp(x: number): number {
  return x === -Infinity || x === Infinity ? x : Math.fround(x + Math.abs(x) * 1.1920928955078125e-7 + 1.401298464324817e-45);
}

/*
 * A part: a range that is on its way to becoming a child slot, with its boxes and the split
 * chosen for it. Either a range of clusters (positions in the clusters' order, above the
 * clusters) or a range of triangles (positions in code order, inside one cluster). Numbers (f64)
 * from its start:
 */
const P_BOX = 0; // its box: min xyz, max xyz (6)
const P_CENTRES = 6; // of clusters: the box of their doubled centroids (6)
const P_FROM = 12;
const P_TO = 13;
/** The split depth it was made at (its binary depth). */
const P_DEPTH = 14;
/** The split chosen: a bucket (split after it), `MEDIAN_SPLIT`, `CODE_SPLIT`, or `NO_SPLIT` (a leaf). */
const P_SPLIT = 15;
const P_AXIS = 16;
/** The bucketing: the doubled centroids' low end on the axis, buckets per unit, bucket count. */
const P_LOW = 17;
const P_SCALE = 18;
const P_BINS = 19;
/** With a bucket split (or a code split of a leaf's triangles at most, to cost it): the box of the first side and of the second (6 + 6). */
const P_FIRST_BOX = 20;
const P_SECOND_BOX = 26;
/** `CLUSTERS` or `TRIANGLES`: what [from, to) counts. */
const P_KIND = 32;
/** Its triangles. */
const P_TRIANGLES = 33;
/** With a bucket split, the first side's triangles; with a code split, where the second side starts. */
const P_FIRST = 34;
/** Of triangles: the cluster they are, when they are a whole one (its halves' boxes are known), else −1. */
const P_CLUSTER = 35;
const PART = 36;
const NO_SPLIT = -3;
const MEDIAN_SPLIT = -2;
/** A part of triangles halved where its codes' highest differing bit changes (or at its middle, where they are equal). */
const CODE_SPLIT = -1;
const CLUSTERS = 0;
const TRIANGLES = 1;
/** Parts per node while it is being split: its slots and one spare. */
const PARTS = WIDTH + 1;

/** The arrays a build works on, made once per mesh. */
interface Build {
  /** Per position in code order: the triangle's index in the mesh, its code, its f32 box (6). */
  readonly sorted: Int32Array;
  readonly codes: Uint32Array;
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

/** Builds the hierarchy of `mesh` afresh (see `meshHierarchy`, which keeps it). */
export function buildMeshHierarchy(mesh: TriangleMesh): MeshHierarchy {
  const positions = mesh.positions;
  const source = mesh.triangles;
  const count = (source.length / 3) | 0;
  // Per triangle, in the mesh's order: its box, min xyz then max xyz, in f32 (see `stepDown`).
  const meshBoxes = new Float32Array(count * 6);
  const bounds = new Float64Array(6);
  const largest = triangleBoxes(positions, source, count, meshBoxes, bounds);
  const triangles = new Int32Array(count * 3);
  if (count === 0) return { nodes: new ArrayBuffer(0), nodeCount: 0, triangles, bounds };
  const sorted = new Int32Array(count);
  const codes = sortByMortonCode(meshBoxes, count, bounds, sorted);
  const pad = BOX_PAD * (Number.isFinite(largest) ? largest : 0);
  for (let k = 0; k < 3; k++) {
    bounds[k] -= pad;
    bounds[k + 3] += pad;
  }
  const clusterSize = Math.min(CLUSTER_SIZE, Math.ceil(count / TOP_CLUSTERS));
  const { clusterFrom, clusterTo } = cutClusters(codes, count, clusterSize);
  const clusterCount = clusterFrom.length;
  const clusters = new Int32Array(clusterCount);
  for (let c = 0; c < clusterCount; c++) clusters[c] = c;
  const boxes = new Float32Array(count * 6);
  const clusterBoxes = new Float32Array(clusterCount * 6);
  const halfBoxes = new Float32Array(clusterCount * 12);
  boxesInCodeOrder(meshBoxes, sorted, codes, clusterFrom, clusterTo, boxes, clusterBoxes, halfBoxes);
  const b: Build = {
    sorted, codes, boxes, clusterFrom, clusterTo, clusters, clusterBoxes, halfBoxes,
    binCounts: new Int32Array(BIN_COUNT),
    binBoxes: new Float64Array(BIN_COUNT * 6),
    rightBoxes: new Float64Array(BIN_COUNT * 6),
    rightCounts: new Int32Array(BIN_COUNT),
  };

  // A node per three leaves or so; grown if need be.
  let capacity = Math.max(1, Math.ceil(count / 6));
  let words = new Int32Array(capacity * NODE_WORDS);
  let floats = new Float32Array(words.buffer);
  let nodeCount = 0;
  // Triangles written into `triangles` (in leaf order) so far.
  let leafEnd = 0;
  // Per wide level: its node's parts.
  const parts = new Float64Array((MAX_MESH_DEPTH + 1) * PARTS * PART);
  // Per wide level: its node's slots' `Child` and `Count`.
  const slotChild = new Int32Array((MAX_MESH_DEPTH + 1) * WIDTH);
  const slotCount = new Int32Array((MAX_MESH_DEPTH + 1) * WIDTH);
  // Per wide level: a cell node's slots' ranges in code order and boxes (6 each).
  const cellFrom = new Int32Array((MAX_MESH_DEPTH + 1) * WIDTH);
  const cellTo = new Int32Array((MAX_MESH_DEPTH + 1) * WIDTH);
  const cellBoxes = new Float64Array((MAX_MESH_DEPTH + 1) * WIDTH * 6 + 6);
  // Where a cell node built for a part writes its box, which the part has already.
  const CELL_SCRATCH = (MAX_MESH_DEPTH + 1) * WIDTH * 6;

  /**
   * Appends the triangles at positions [from, to) in code order to the leaf order: every leaf's
   * triangles go through here, as its slot is made, so a leaf is a contiguous range of them.
   */
  const appendToLeaves = (from: number, to: number): void => {
    for (let i = from; i < to; i++) {
      const t = sorted[i] * 3, at = leafEnd++ * 3;
      triangles[at] = source[t];
      triangles[at + 1] = source[t + 1];
      triangles[at + 2] = source[t + 2];
    }
  };

  /** Appends the part at `parts[p]`'s triangles to the leaf order, returning where they start. */
  const makeLeaf = (p: number): number => {
    const start = leafEnd;
    const from = parts[p + P_FROM], to = parts[p + P_TO];
    if (parts[p + P_KIND] === TRIANGLES) {
      appendToLeaves(from, to);
    } else {
      for (let k = from; k < to; k++) appendToLeaves(clusterFrom[clusters[k]], clusterTo[clusters[k]]);
    }
    return start;
  };

  /** A new node's index. */
  const newNode = (): number => {
    if (nodeCount === capacity) {
      capacity *= 2;
      const grown = new Int32Array(capacity * NODE_WORDS);
      grown.set(words);
      words = grown;
      floats = new Float32Array(words.buffer);
    }
    return nodeCount++;
  };

  /**
   * Builds the node of the triangles at positions [from, to) in code order (one cluster's, or part
   * of one, more than a leaf holds), made at binary depth `depth`, returning its index. Its range
   * is halved at the code split and each half that is more than a leaf halved again: the sorted
   * codes give those splits with no pass, so a triangle is read once per wide level, for its
   * slot's box.
   */
  const buildCell = (from: number, to: number, level: number, depth: number, boxAt: number): number => {
    const node = newNode();
    const at = level * WIDTH;
    let slots = 0;
    const middle = codeSplit(codes, from, to);
    if (middle - from > MESH_LEAF_SIZE) {
      const quarter = codeSplit(codes, from, middle);
      cellFrom[at] = from; cellTo[at] = quarter;
      cellFrom[at + 1] = quarter; cellTo[at + 1] = middle;
      slots = 2;
    } else {
      cellFrom[at] = from; cellTo[at] = middle;
      slots = 1;
    }
    if (to - middle > MESH_LEAF_SIZE) {
      const quarter = codeSplit(codes, middle, to);
      cellFrom[at + slots] = middle; cellTo[at + slots] = quarter;
      cellFrom[at + slots + 1] = quarter; cellTo[at + slots + 1] = to;
      slots += 2;
    } else {
      cellFrom[at + slots] = middle; cellTo[at + slots] = to;
      slots++;
    }
    for (let k = 0; k < slots; k++) {
      const start = cellFrom[at + k], end = cellTo[at + k];
      if (end - start <= MESH_LEAF_SIZE || depth + 2 >= SPLIT_DEPTH_LIMIT) {
        scanBox(boxes, start, end, cellBoxes, (at + k) * 6);
        slotChild[at + k] = leafEnd;
        slotCount[at + k] = end - start;
        appendToLeaves(start, end);
      } else {
        slotChild[at + k] = buildCell(start, end, level + 1, depth + 2, (at + k) * 6);
        slotCount[at + k] = INNER;
      }
    }
    writeNode(words, floats, node, cellBoxes, at * 6, 6, slots, slotChild, slotCount, at);
    unionBoxes(cellBoxes, at * 6, slots, boxAt);
    return node;
  };

  /** Builds the node whose range is the part at `parts[at]` (already decided), returning its index. */
  const build = (at: number, level: number): number => {
    const node = newNode();
    const base = level * PARTS * PART;
    parts.copyWithin(base, at, at + PART);
    let slots = 1;
    // Split the part of the largest area that still splits, until the node's slots are full.
    while (slots < WIDTH) {
      let widest = -1;
      let widestArea = -1;
      for (let k = 0; k < slots; k++) {
        const p = base + k * PART;
        if (parts[p + P_SPLIT] === NO_SPLIT) continue;
        const area = boxHalfArea(parts, p + P_BOX);
        if (area > widestArea) {
          widestArea = area;
          widest = k;
        }
      }
      if (widest < 0) break;
      const p = base + widest * PART;
      const spare = base + WIDTH * PART;
      const second = base + slots * PART;
      splitPart(parts, p, spare, second, b);
      parts.copyWithin(p, spare, spare + PART);
      decide(parts, p, b);
      decide(parts, second, b);
      slots++;
    }
    const slotAt = level * WIDTH;
    for (let k = 0; k < slots; k++) {
      const p = base + k * PART;
      if (parts[p + P_SPLIT] === NO_SPLIT) {
        slotChild[slotAt + k] = makeLeaf(p);
        slotCount[slotAt + k] = parts[p + P_TRIANGLES];
      } else {
        slotChild[slotAt + k] = parts[p + P_KIND] === TRIANGLES
          ? buildCell(parts[p + P_FROM], parts[p + P_TO], level + 1, parts[p + P_DEPTH], CELL_SCRATCH)
          : build(p, level + 1);
        slotCount[slotAt + k] = INNER;
      }
    }
    writeNode(words, floats, node, parts, base + P_BOX, PART, slots, slotChild, slotCount, slotAt);
    return node;
  };

  // The root's part: every cluster.
  const root = (MAX_MESH_DEPTH + 1) * PARTS * PART - PART * PARTS;
  scanBoxes(clusterBoxes, 0, clusterCount, parts, root);
  parts[root + P_KIND] = CLUSTERS;
  parts[root + P_FROM] = 0;
  parts[root + P_TO] = clusterCount;
  parts[root + P_TRIANGLES] = count;
  parts[root + P_DEPTH] = 0;
  // Too few to split, the root holds one leaf.
  decide(parts, root, b);
  build(root, 0);
  return { nodes: words.buffer.slice(0, nodeCount * MESH_NODE_BYTES), nodeCount, triangles, bounds };
}

/**
 * Writes node `node`, the one place the packed nodes are written: its `slots` filled slots, with
 * the boxes (min xyz, max xyz) at `boxes[boxAt]`, one every `boxStride` numbers, stepped outward,
 * and `slotChild`/`slotCount` from `slotAt` (an inner node's index and `MESH_INNER_CHILD`, or a
 * leaf's first triangle in leaf order and its count); the rest empty.
 */
function writeNode(
  words: Int32Array, floats: Float32Array, node: number, boxes: Float64Array, boxAt: number, boxStride: number, slots: number,
  slotChild: Int32Array, slotCount: Int32Array, slotAt: number,
): void {
  const w = node * NODE_WORDS;
  for (let k = 0; k < WIDTH; k++) {
    if (k >= slots) {
      floats[w + MIN_X + k] = floats[w + MIN_Y + k] = floats[w + MIN_Z + k] = Infinity;
      floats[w + MAX_X + k] = floats[w + MAX_Y + k] = floats[w + MAX_Z + k] = -Infinity;
      words[w + CHILD + k] = 0;
      words[w + COUNT + k] = 0;
      continue;
    }
    const q = boxAt + k * boxStride;
    floats[w + MIN_X + k] = stepDown(boxes[q]);
    floats[w + MIN_Y + k] = stepDown(boxes[q + 1]);
    floats[w + MIN_Z + k] = stepDown(boxes[q + 2]);
    floats[w + MAX_X + k] = stepUp(boxes[q + 3]);
    floats[w + MAX_Y + k] = stepUp(boxes[q + 4]);
    floats[w + MAX_Z + k] = stepUp(boxes[q + 5]);
    words[w + CHILD + k] = slotChild[slotAt + k];
    words[w + COUNT + k] = slotCount[slotAt + k];
  }
}

/** Writes the union of the `count` boxes at `boxes[from..]` (6 each) into `boxes[at..at + 6)`. */
function unionBoxes(boxes: Float64Array, from: number, count: number, at: number): void {
  let x0 = Infinity, y0 = Infinity, z0 = Infinity, x1 = -Infinity, y1 = -Infinity, z1 = -Infinity;
  for (let o = from; o < from + count * 6; o += 6) {
    if (boxes[o] < x0) x0 = boxes[o];
    if (boxes[o + 1] < y0) y0 = boxes[o + 1];
    if (boxes[o + 2] < z0) z0 = boxes[o + 2];
    if (boxes[o + 3] > x1) x1 = boxes[o + 3];
    if (boxes[o + 4] > y1) y1 = boxes[o + 4];
    if (boxes[o + 5] > z1) z1 = boxes[o + 5];
  }
  boxes[at] = x0; boxes[at + 1] = y0; boxes[at + 2] = z0; boxes[at + 3] = x1; boxes[at + 4] = y1; boxes[at + 5] = z1;
}

/** Writes the box of positions [from, to) of `boxes` into `out[at..at + 6)`. */
function scanBox(boxes: Float32Array, from: number, to: number, out: Float64Array, at: number): void {
  let x0 = Infinity, y0 = Infinity, z0 = Infinity, x1 = -Infinity, y1 = -Infinity, z1 = -Infinity;
  for (let o = from * 6; o < to * 6; o += 6) {
    const minX = boxes[o], minY = boxes[o + 1], minZ = boxes[o + 2], maxX = boxes[o + 3], maxY = boxes[o + 4], maxZ = boxes[o + 5];
    if (minX < x0) x0 = minX;
    if (minY < y0) y0 = minY;
    if (minZ < z0) z0 = minZ;
    if (maxX > x1) x1 = maxX;
    if (maxY > y1) y1 = maxY;
    if (maxZ > z1) z1 = maxZ;
  }
  out[at] = x0; out[at + 1] = y0; out[at + 2] = z0; out[at + 3] = x1; out[at + 4] = y1; out[at + 5] = z1;
}

/** Writes the box and doubled-centroid box of positions [from, to) into `out[at..at + 12)`. */
function scanBoxes(boxes: Float32Array, from: number, to: number, out: Float64Array, at: number): void {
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
function boxHalfArea(box: Float64Array, at: number): number {
  return halfArea(box[at + 3] - box[at], box[at + 4] - box[at + 1], box[at + 5] - box[at + 2]);
}

/**
 * Chooses the part at `parts[p]`'s split: a leaf when it is small enough that testing its
 * triangles costs no more than splitting them (or at the depth bound); else, for clusters, the
 * SAH's bucket, or halves by position when the centroids do not spread; for triangles, the code
 * split. A part of one cluster becomes the part of its triangles first.
 */
function decide(parts: Float64Array, p: number, b: Build): void {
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
      scanBox(b.boxes, from, middle, parts, p + P_FIRST_BOX);
      scanBox(b.boxes, middle, to, parts, p + P_SECOND_BOX);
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
function splitPart(parts: Float64Array, p: number, first: number, second: number, b: Build): void {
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
      scanBox(b.boxes, from, middle, parts, first + P_BOX);
      scanBox(b.boxes, middle, to, parts, second + P_BOX);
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
