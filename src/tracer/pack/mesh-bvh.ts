/**
 * Builds a triangle mesh's own hierarchy, in object space, when the scene is packed: a four-wide
 * tree (`MeshNodeField`, four child slots a node), in the way of HLBVH (Pantaleoni and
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
 *    gives that split with no pass to choose it. A cell's node (`buildCell`) takes its slots'
 *    boxes from its children's (a union of their slots'), so a triangle's box is read once there,
 *    for its leaf; a cluster's halves are boxed with the cluster (`clusterBoxesOf`), for the top's
 *    nodes that split it.
 *
 * `mesh-morton.ts` makes the triangles' boxes, codes, order and clusters; `mesh-parts.ts` chooses
 * each part's split (steps 3 and 4, and leaf or split); this file orders the splits into nodes
 * and writes them.
 *
 * A node's four children are what a binary tree's node would have two levels down: its range is
 * split, then the child of the largest area is split again, until there are four or only leaves
 * are left (Wald, Benthin and Boulos, 2008, collapse a binary tree so; here the splits are made in
 * that order as the tree is built, with no binary tree in between).
 *
 * Everything lives in typed arrays (an f32 box per triangle and per cluster), so a million
 * triangles build without an object per triangle. Those boxes make the nodes' boxes too, stepped
 * outward (`stepDown`). The triangles' boxes stay in the mesh's order, read through the code
 * order (the terrain's tree builds no faster from a mesh already in code order, so copying them
 * into it would only add a pass); only a cluster's box and index move while the top is
 * partitioned. The build's state is one `TreeBuild` object that module functions work on, not
 * closures made per build, whose compiled code each new build's closures would throw away.
 *
 * 5. The four-wide tree is collapsed into nodes of up to `MESH_NODE_BLOCKS` blocks of four slots
 *    (`mesh-collapse.ts`), with the same boxes and leaves.
 *
 * The nodes are depth first, each after its parent. The triangles are written in leaf order as
 * the leaves are made (`writeNode`): a leaf is the contiguous range `[Child, Child + Count)` of the
 * packed triangles, with no index list between.
 *
 * A mesh drawn by several items, or packed again after an edit, is built once: hierarchies are
 * kept by the `TriangleMesh` object (a WeakMap, so a mesh no scene holds is let go).
 */

import type { TriangleMesh } from '../../scene-lang/index.ts';
import { clusterBoxesOf, codeSplit, cutClusters, sortByMortonCode, triangleBoxes } from './mesh-morton.ts';
import {
  BIN_COUNT, CLUSTERS, MESH_LEAF_SIZE, NO_SPLIT, PART, PARTS, P_BOX, P_DEPTH, P_FROM, P_KIND, P_SPLIT, P_TO, P_TRIANGLES, SPLIT_DEPTH_LIMIT, TRIANGLES,
  decide, scanBoxes, splitPart, boxHalfArea, type Build,
} from './mesh-parts.ts';
import { MAX_MESH_DEPTH, MESH_INNER_CHILD, MESH_NODE_BYTES, MESH_NODE_WIDTH, MeshNodeField } from '../layout.ts';
import { collapseTree, writeEmptySlot } from './mesh-collapse.ts';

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
// The layout's numbers (and mesh-parts.ts's the cells use) as local constants: a bundler that
// compiles one file at a time reads an imported enum's member through the module on every use.
const WIDTH = MESH_NODE_WIDTH;
const INNER = MESH_INNER_CHILD;
const MIN_X = MeshNodeField.MinX, MIN_Y = MeshNodeField.MinY, MIN_Z = MeshNodeField.MinZ;
const MAX_X = MeshNodeField.MaxX, MAX_Y = MeshNodeField.MaxY, MAX_Z = MeshNodeField.MaxZ;
const CHILD = MeshNodeField.Child, COUNT = MeshNodeField.Count;
const LEAF_SIZE = MESH_LEAF_SIZE;
const DEPTH_LIMIT = SPLIT_DEPTH_LIMIT;

export { MESH_LEAF_SIZE };

export interface MeshHierarchy {
  /** `MESH_NODE_BYTES` per block of a node (`MeshNodeField`); empty for a mesh with no triangles. */
  readonly nodes: ArrayBuffer;
  /** Blocks in `nodes`. */
  readonly nodeCount: number;
  /** The blocks of the root node, block 0 on (0 for no triangles). */
  readonly rootBlocks: number;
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

/** Builds the hierarchy of `mesh` afresh (see `meshHierarchy`, which keeps it). */
export function buildMeshHierarchy(mesh: TriangleMesh): MeshHierarchy {
  const positions = mesh.positions;
  const source = mesh.triangles;
  const count = (source.length / 3) | 0;
  // Per triangle, in the mesh's order: its box, min xyz then max xyz, in f32 (see `stepDown`),
  // read through the code order (`sorted`) from here on, never copied into it.
  const boxes = new Float32Array(count * 6);
  const bounds = new Float64Array(6);
  const largest = triangleBoxes(positions, source, count, boxes, bounds);
  const triangles = new Int32Array(count * 3);
  if (count === 0) return { nodes: new ArrayBuffer(0), nodeCount: 0, rootBlocks: 0, triangles, bounds };
  const sorted = new Int32Array(count);
  // `triangles` is filled in leaf order only once the tree is built: till then the sort's scratch.
  const codes = sortByMortonCode(boxes, count, bounds, sorted, triangles);
  const pad = BOX_PAD * (Number.isFinite(largest) ? largest : 0);
  for (let k = 0; k < 3; k++) {
    bounds[k] -= pad;
    bounds[k + 3] += pad;
  }
  const clusterSize = Math.min(CLUSTER_SIZE, Math.ceil(count / TOP_CLUSTERS));
  const { clusterFrom, clusterTo } = cutClusters(codes, count, clusterSize);
  const clusterCount = clusterFrom.length;
  const clusterBoxes = new Float32Array(clusterCount * 6);
  const halfBoxes = new Float32Array(clusterCount * 12);
  clusterBoxesOf(boxes, sorted, codes, clusterFrom, clusterTo, clusterBoxes, halfBoxes);
  const w = new TreeBuild(source, triangles, sorted, codes, boxes, clusterFrom, clusterTo, clusterBoxes, halfBoxes, Math.max(1, Math.ceil(count / 6)));
  // The root's part: every cluster.
  const parts = w.parts;
  const root = ROOT_PART;
  scanBoxes(clusterBoxes, 0, clusterCount, parts, root);
  parts[root + P_KIND] = CLUSTERS;
  parts[root + P_FROM] = 0;
  parts[root + P_TO] = clusterCount;
  parts[root + P_TRIANGLES] = count;
  parts[root + P_DEPTH] = 0;
  // Too few to split, the root holds one leaf.
  decide(parts, root, w);
  buildWide(w, root, 0);
  const collapsed = collapseTree(w.words, w.floats, w.nodeCount);
  return { nodes: collapsed.nodes, nodeCount: collapsed.blocks, rootBlocks: collapsed.rootBlocks, triangles, bounds };
}

/** Levels of the per-level scratch: one per wide level, and the root's. */
const LEVELS = MAX_MESH_DEPTH + 1;
/** Where the root's part lies in `TreeBuild.parts` (the last level's, which no node reaches). */
const ROOT_PART = LEVELS * PARTS * PART - PART * PARTS;
/** Where a cell node built for a part writes its box, which the part has already. */
const CELL_SCRATCH = LEVELS * WIDTH * 6;

/**
 * One build's state as its nodes are written: the arrays the splits read (`Build`), the nodes and
 * leaf-ordered triangles written so far, and per-level scratch. One object whose functions are
 * the module's, not closures made per build, so that their compiled code serves every build.
 */
class TreeBuild implements Build {
  readonly clusters: Int32Array;
  readonly binCounts = new Int32Array(BIN_COUNT);
  readonly binBoxes = new Float64Array(BIN_COUNT * 6);
  readonly rightBoxes = new Float64Array(BIN_COUNT * 6);
  readonly rightCounts = new Int32Array(BIN_COUNT);
  /** The nodes so far (`nodeCount` of `capacity`), as words and as floats; grown if need be. */
  words: Int32Array<ArrayBuffer>;
  floats: Float32Array;
  capacity: number;
  nodeCount = 0;
  /** Triangles written into `triangles` (in leaf order) so far. */
  leafEnd = 0;
  /** Per wide level: its node's parts. */
  readonly parts = new Float64Array(LEVELS * PARTS * PART);
  /** Per wide level: its node's slots' `Child` and `Count`. */
  readonly slotChild = new Int32Array(LEVELS * WIDTH);
  readonly slotCount = new Int32Array(LEVELS * WIDTH);
  /** Per wide level: a cell node's slots' ranges in code order and boxes (6 each), and `CELL_SCRATCH`'s box. */
  readonly cellFrom = new Int32Array(LEVELS * WIDTH);
  readonly cellTo = new Int32Array(LEVELS * WIDTH);
  readonly cellBoxes = new Float64Array(LEVELS * WIDTH * 6 + 6);

  constructor(
    readonly source: Uint32Array, readonly triangles: Int32Array, readonly sorted: Int32Array, readonly codes: Uint32Array,
    readonly boxes: Float32Array, readonly clusterFrom: Int32Array, readonly clusterTo: Int32Array,
    readonly clusterBoxes: Float32Array, readonly halfBoxes: Float32Array, capacity: number,
  ) {
    const clusters = new Int32Array(clusterFrom.length);
    for (let c = 0; c < clusters.length; c++) clusters[c] = c;
    this.clusters = clusters;
    // A node per three leaves or so (`capacity`).
    this.capacity = capacity;
    this.words = new Int32Array(capacity * NODE_WORDS);
    this.floats = new Float32Array(this.words.buffer);
  }
}

/**
 * Appends the triangles at positions [from, to) in code order to the leaf order: every leaf's
 * triangles go through here, as its slot is made, so a leaf is a contiguous range of them.
 */
function appendToLeaves(w: TreeBuild, from: number, to: number): void {
  const { sorted, source, triangles } = w;
  let at = w.leafEnd * 3;
  for (let i = from; i < to; i++) {
    const t = sorted[i] * 3;
    triangles[at] = source[t];
    triangles[at + 1] = source[t + 1];
    triangles[at + 2] = source[t + 2];
    at += 3;
  }
  w.leafEnd += to - from;
}

/**
 * Appends a cell's leaf, the triangles at positions [from, to) in code order, to the leaf order
 * (as `appendToLeaves` does) and writes their box (as `scanBox` would) into `cellBoxes[at..]`:
 * one pass over a leaf's triangles for both, the build's most frequent loop.
 */
function appendCellLeaf(w: TreeBuild, from: number, to: number, at: number): void {
  const { sorted, source, triangles, boxes } = w;
  let x0 = Infinity, y0 = Infinity, z0 = Infinity, x1 = -Infinity, y1 = -Infinity, z1 = -Infinity;
  let written = w.leafEnd * 3;
  for (let i = from; i < to; i++) {
    const t = sorted[i];
    const o = t * 6, c = t * 3;
    const minX = boxes[o], minY = boxes[o + 1], minZ = boxes[o + 2], maxX = boxes[o + 3], maxY = boxes[o + 4], maxZ = boxes[o + 5];
    if (minX < x0) x0 = minX;
    if (minY < y0) y0 = minY;
    if (minZ < z0) z0 = minZ;
    if (maxX > x1) x1 = maxX;
    if (maxY > y1) y1 = maxY;
    if (maxZ > z1) z1 = maxZ;
    triangles[written] = source[c];
    triangles[written + 1] = source[c + 1];
    triangles[written + 2] = source[c + 2];
    written += 3;
  }
  w.leafEnd += to - from;
  const out = w.cellBoxes;
  out[at] = x0; out[at + 1] = y0; out[at + 2] = z0; out[at + 3] = x1; out[at + 4] = y1; out[at + 5] = z1;
}

/** Appends the part at `parts[p]`'s triangles to the leaf order, returning where they start. */
function makeLeaf(w: TreeBuild, p: number): number {
  const start = w.leafEnd;
  const parts = w.parts;
  const from = parts[p + P_FROM] | 0, to = parts[p + P_TO] | 0;
  if (parts[p + P_KIND] === TRIANGLES) {
    appendToLeaves(w, from, to);
  } else {
    const { clusters, clusterFrom, clusterTo } = w;
    for (let k = from; k < to; k++) appendToLeaves(w, clusterFrom[clusters[k]], clusterTo[clusters[k]]);
  }
  return start;
}

/** A new node's index. */
function newNode(w: TreeBuild): number {
  if (w.nodeCount === w.capacity) {
    w.capacity *= 2;
    const grown = new Int32Array(w.capacity * NODE_WORDS);
    grown.set(w.words);
    w.words = grown;
    w.floats = new Float32Array(grown.buffer);
  }
  return w.nodeCount++;
}

/**
 * Builds the node of the triangles at positions [from, to) in code order (one cluster's, or part
 * of one, more than a leaf holds), made at binary depth `depth`, returning its index. Its range
 * is halved at the code split and each half that is more than a leaf halved again: the sorted
 * codes give those splits with no pass, so a triangle is read once per wide level, for its
 * slot's box.
 */
function buildCell(w: TreeBuild, from: number, to: number, level: number, depth: number, boxAt: number): number {
  const node = newNode(w);
  const { codes, cellFrom, cellTo, cellBoxes, slotChild, slotCount } = w;
  const at = level * WIDTH;
  let slots = 0;
  const middle = codeSplit(codes, from, to);
  if (middle - from > LEAF_SIZE) {
    const quarter = codeSplit(codes, from, middle);
    cellFrom[at] = from; cellTo[at] = quarter;
    cellFrom[at + 1] = quarter; cellTo[at + 1] = middle;
    slots = 2;
  } else {
    cellFrom[at] = from; cellTo[at] = middle;
    slots = 1;
  }
  if (to - middle > LEAF_SIZE) {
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
    if (end - start <= LEAF_SIZE || depth + 2 >= DEPTH_LIMIT) {
      slotChild[at + k] = w.leafEnd;
      slotCount[at + k] = end - start;
      appendCellLeaf(w, start, end, (at + k) * 6);
    } else {
      slotChild[at + k] = buildCell(w, start, end, level + 1, depth + 2, (at + k) * 6);
      slotCount[at + k] = INNER;
    }
  }
  writeNode(w.words, w.floats, node, cellBoxes, at * 6, 6, slots, slotChild, slotCount, at);
  unionBoxes(cellBoxes, at * 6, slots, boxAt);
  return node;
}

/** Builds the node whose range is the part at `parts[at]` (already decided), returning its index. */
function buildWide(w: TreeBuild, at: number, level: number): number {
  const node = newNode(w);
  const parts = w.parts;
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
    splitPart(parts, p, spare, second, w);
    parts.copyWithin(p, spare, spare + PART);
    decide(parts, p, w);
    decide(parts, second, w);
    slots++;
  }
  const { slotChild, slotCount } = w;
  const slotAt = level * WIDTH;
  for (let k = 0; k < slots; k++) {
    const p = base + k * PART;
    if (parts[p + P_SPLIT] === NO_SPLIT) {
      slotChild[slotAt + k] = makeLeaf(w, p);
      slotCount[slotAt + k] = parts[p + P_TRIANGLES];
    } else {
      slotChild[slotAt + k] = parts[p + P_KIND] === TRIANGLES
        ? buildCell(w, parts[p + P_FROM] | 0, parts[p + P_TO] | 0, level + 1, parts[p + P_DEPTH] | 0, CELL_SCRATCH)
        : buildWide(w, p, level + 1);
      slotCount[slotAt + k] = INNER;
    }
  }
  writeNode(w.words, w.floats, node, parts, base + P_BOX, PART, slots, slotChild, slotCount, slotAt);
  return node;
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
      writeEmptySlot(words, floats, w + k);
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
