/**
 * Builds a triangle mesh's own hierarchy, in object space, when the scene is packed: a wide
 * hierarchy (`MeshNodeField`, four child slots a node) made by binned surface area heuristic
 * (pbrt-v4's `BVHAggregate::buildRecursive`, with its bucketing of centroids) over the triangles'
 * boxes, on the axis where the centroids spread most. A node's four children are what a binary
 * SAH tree's node would have two levels down: its range is split, then the child of the largest
 * area is split again, until there are four or only leaves are left (Wald, Benthin and Boulos,
 * 2008, collapse a binary tree so; here the splits are made in that order as the tree is built,
 * with no binary tree in between).
 *
 * Everything lives in typed arrays (an f32 box per triangle, moved with its index while
 * partitioning), so a million triangles build without an object per triangle, in half the bytes
 * an f64 box would move. Those boxes make the nodes' boxes too, stepped outward (`stepDown`).
 *
 * The nodes are depth first, each after its parent. The triangles are reordered into leaf order:
 * a leaf is the contiguous range `[Child, Child + Count)` of the packed triangles, with no index
 * list between.
 *
 * A mesh drawn by several items, or packed again after an edit, is built once: hierarchies are
 * kept by the `TriangleMesh` object (a WeakMap, so a mesh no scene holds is let go).
 */

import type { TriangleMesh } from '../../scene-lang/index.ts';
import { MAX_MESH_DEPTH, MESH_INNER_CHILD, MESH_NODE_BYTES, MESH_NODE_WIDTH, MeshNodeField } from '../layout.ts';

/** Triangles a leaf holds at most (unless the depth bound forces a larger one). */
export const MESH_LEAF_SIZE = 4;
/** Buckets of the binned SAH along the split axis. */
const BIN_COUNT = 16;
/** A node visit's cost against one triangle test, for the SAH's leaf-or-split decision. */
const TRAVERSAL_COST = 3;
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
 * A part: a range of triangles (positions in `order`) that is on its way to becoming a child
 * slot, with its boxes and the split the SAH chose for it. Numbers (f64) from its start:
 */
const P_BOX = 0; // its box: min xyz, max xyz (6)
const P_CENTRES = 6; // the box of its doubled centroids (6)
const P_FROM = 12;
const P_TO = 13;
/** The split depth it was made at (its binary depth). */
const P_DEPTH = 14;
/** The split chosen: a bucket (split after it), `MEDIAN_SPLIT`, or `NO_SPLIT` (a leaf). */
const P_SPLIT = 15;
const P_AXIS = 16;
/** The bucketing: the doubled centroids' low end on the axis, buckets per unit, bucket count. */
const P_LOW = 17;
const P_SCALE = 18;
const P_BINS = 19;
/** With a bucket split: the box of the first side and of the second (6 + 6). */
const P_FIRST_BOX = 20;
const P_SECOND_BOX = 26;
const PART = 32;
const NO_SPLIT = -2;
const MEDIAN_SPLIT = -1;
/** Parts per node while it is being split: its slots and one spare. */
const PARTS = WIDTH + 1;

/** Builds the hierarchy of `mesh` afresh (see `meshHierarchy`, which keeps it). */
export function buildMeshHierarchy(mesh: TriangleMesh): MeshHierarchy {
  const positions = mesh.positions;
  const source = mesh.triangles;
  const count = (source.length / 3) | 0;
  // Per position in `order`: the triangle's box, min xyz then max xyz, in f32 (see `stepDown`), moved with it.
  const boxes = new Float32Array(count * 6);
  const order = new Int32Array(count);
  const bounds = new Float64Array(6);
  const largest = triangleBoxes(positions, source, count, boxes, order, bounds);
  const pad = BOX_PAD * (Number.isFinite(largest) ? largest : 0);
  for (let k = 0; k < 3; k++) {
    bounds[k] -= pad;
    bounds[k + 3] += pad;
  }

  // A node per three leaves or so; grown if need be.
  let capacity = Math.max(1, Math.ceil(count / 6));
  let words = new Int32Array(capacity * NODE_WORDS);
  let floats = new Float32Array(words.buffer);
  let nodeCount = 0;
  const scratch: BuildScratch = {
    binCounts: new Int32Array(BIN_COUNT),
    binBoxes: new Float64Array(BIN_COUNT * 6),
    rightBoxes: new Float64Array(BIN_COUNT * 6),
    rightCounts: new Int32Array(BIN_COUNT),
  };
  // Per wide level: its node's parts.
  const parts = new Float64Array((MAX_MESH_DEPTH + 1) * PARTS * PART);
  // Per wide level: its node's slots' child nodes (−1 for a leaf).
  const childNodes = new Int32Array((MAX_MESH_DEPTH + 1) * WIDTH);

  /** Builds the node whose range is the part at `parts[at]` (already decided), returning its index. */
  const build = (at: number, level: number): number => {
    if (nodeCount === capacity) {
      capacity *= 2;
      const grown = new Int32Array(capacity * NODE_WORDS);
      grown.set(words);
      words = grown;
      floats = new Float32Array(words.buffer);
    }
    const node = nodeCount++;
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
      splitPart(parts, p, spare, second, boxes, order);
      parts.copyWithin(p, spare, spare + PART);
      decide(parts, p, boxes, scratch);
      decide(parts, second, boxes, scratch);
      slots++;
    }
    const children = level * WIDTH;
    for (let k = 0; k < slots; k++) {
      const p = base + k * PART;
      childNodes[children + k] = parts[p + P_SPLIT] === NO_SPLIT ? -1 : build(p, level + 1);
    }
    const w = node * NODE_WORDS;
    for (let k = 0; k < WIDTH; k++) {
      const p = base + k * PART;
      if (k >= slots) {
        floats[w + MIN_X + k] = floats[w + MIN_Y + k] = floats[w + MIN_Z + k] = Infinity;
        floats[w + MAX_X + k] = floats[w + MAX_Y + k] = floats[w + MAX_Z + k] = -Infinity;
        words[w + CHILD + k] = 0;
        words[w + COUNT + k] = 0;
        continue;
      }
      floats[w + MIN_X + k] = stepDown(parts[p + P_BOX]);
      floats[w + MIN_Y + k] = stepDown(parts[p + P_BOX + 1]);
      floats[w + MIN_Z + k] = stepDown(parts[p + P_BOX + 2]);
      floats[w + MAX_X + k] = stepUp(parts[p + P_BOX + 3]);
      floats[w + MAX_Y + k] = stepUp(parts[p + P_BOX + 4]);
      floats[w + MAX_Z + k] = stepUp(parts[p + P_BOX + 5]);
      if (childNodes[children + k] >= 0) {
        words[w + CHILD + k] = childNodes[children + k];
        words[w + COUNT + k] = INNER;
      } else {
        words[w + CHILD + k] = parts[p + P_FROM];
        words[w + COUNT + k] = parts[p + P_TO] - parts[p + P_FROM];
      }
    }
    return node;
  };

  const triangles = new Int32Array(count * 3);
  if (count > 0) {
    // The root's part: every triangle.
    const root = (MAX_MESH_DEPTH + 1) * PARTS * PART - PART * PARTS;
    scanBoxes(boxes, 0, count, parts, root);
    parts[root + P_FROM] = 0;
    parts[root + P_TO] = count;
    parts[root + P_DEPTH] = 0;
    // Too few to split, the root holds one leaf.
    decide(parts, root, boxes, scratch);
    build(root, 0);
    for (let k = 0; k < count; k++) {
      const t = order[k] * 3;
      triangles[k * 3] = source[t];
      triangles[k * 3 + 1] = source[t + 1];
      triangles[k * 3 + 2] = source[t + 2];
    }
  }
  return { nodes: words.buffer.slice(0, nodeCount * MESH_NODE_BYTES), nodeCount, triangles, bounds };
}

interface BuildScratch {
  readonly binCounts: Int32Array;
  readonly binBoxes: Float64Array;
  readonly rightBoxes: Float64Array;
  readonly rightCounts: Int32Array;
}

/**
 * Writes each triangle's box, rounded to the nearest f32, and the identity order; writes the mesh's
 * f64 box into `bounds` and returns its largest coordinate's magnitude.
 */
function triangleBoxes(positions: Float64Array, source: Uint32Array, count: number, boxes: Float32Array, order: Int32Array, bounds: Float64Array): number {
  let x0 = Infinity, y0 = Infinity, z0 = Infinity, x1 = -Infinity, y1 = -Infinity, z1 = -Infinity;
  for (let i = 0; i < count; i++) {
    order[i] = i;
    const a = source[i * 3] * 3, b = source[i * 3 + 1] * 3, c = source[i * 3 + 2] * 3;
    const ax = positions[a], ay = positions[a + 1], az = positions[a + 2];
    const bx = positions[b], by = positions[b + 1], bz = positions[b + 2];
    const cx = positions[c], cy = positions[c + 1], cz = positions[c + 2];
    const minX = ax < bx ? (ax < cx ? ax : cx) : bx < cx ? bx : cx;
    const minY = ay < by ? (ay < cy ? ay : cy) : by < cy ? by : cy;
    const minZ = az < bz ? (az < cz ? az : cz) : bz < cz ? bz : cz;
    const maxX = ax > bx ? (ax > cx ? ax : cx) : bx > cx ? bx : cx;
    const maxY = ay > by ? (ay > cy ? ay : cy) : by > cy ? by : cy;
    const maxZ = az > bz ? (az > cz ? az : cz) : bz > cz ? bz : cz;
    const o = i * 6;
    boxes[o] = minX; boxes[o + 1] = minY; boxes[o + 2] = minZ;
    boxes[o + 3] = maxX; boxes[o + 4] = maxY; boxes[o + 5] = maxZ;
    if (minX < x0) x0 = minX;
    if (minY < y0) y0 = minY;
    if (minZ < z0) z0 = minZ;
    if (maxX > x1) x1 = maxX;
    if (maxY > y1) y1 = maxY;
    if (maxZ > z1) z1 = maxZ;
  }
  bounds[0] = x0; bounds[1] = y0; bounds[2] = z0; bounds[3] = x1; bounds[4] = y1; bounds[5] = z1;
  let largest = 0;
  for (let k = 0; k < 6; k++) if (Math.abs(bounds[k]) > largest) largest = Math.abs(bounds[k]);
  return count > 0 ? largest : 0;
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
 * triangles costs no more than splitting them (or at the depth bound), else the SAH's bucket, or
 * halves by position when the centroids do not spread.
 */
function decide(parts: Float64Array, p: number, boxes: Float32Array, scratch: BuildScratch): void {
  const from = parts[p + P_FROM] | 0, to = parts[p + P_TO] | 0;
  const n = to - from;
  if (n <= 1 || parts[p + P_DEPTH] >= SPLIT_DEPTH_LIMIT) {
    parts[p + P_SPLIT] = NO_SPLIT;
    return;
  }
  const c = p + P_CENTRES;
  const spreadX = parts[c + 3] - parts[c], spreadY = parts[c + 4] - parts[c + 1], spreadZ = parts[c + 5] - parts[c + 2];
  const axis = spreadX >= spreadY && spreadX >= spreadZ ? 0 : spreadY >= spreadZ ? 1 : 2;
  const low = parts[c + axis];
  const spread = axis === 0 ? spreadX : axis === 1 ? spreadY : spreadZ;
  // A small part gets as many buckets as triangles: more could not separate them better, and the
  // buckets' own cost dominates the lowest levels. The bucket of a doubled centroid is the same
  // expression when binning and when partitioning.
  const bins = (n < BIN_COUNT ? n : BIN_COUNT) | 0;
  const scale = spread > 0 && spread < Infinity ? bins / spread : 0;
  parts[p + P_AXIS] = axis;
  parts[p + P_LOW] = low;
  parts[p + P_SCALE] = scale;
  parts[p + P_BINS] = bins;
  if (scale > 0) {
    binTriangles(boxes, from, to, axis, low, scale, bins, scratch.binCounts, scratch.binBoxes);
    const cost = bestSplit(bins, scratch, parts, p + P_FIRST_BOX);
    const split = cost.split;
    if (n <= MESH_LEAF_SIZE && (split < 0 || n <= TRAVERSAL_COST + cost.cost / boxHalfArea(parts, p + P_BOX))) {
      parts[p + P_SPLIT] = NO_SPLIT;
      return;
    }
    parts[p + P_SPLIT] = split < 0 ? MEDIAN_SPLIT : split;
    if (split >= 0) for (let k = 0; k < 6; k++) parts[p + P_SECOND_BOX + k] = scratch.rightBoxes[split * 6 + k];
    return;
  }
  parts[p + P_SPLIT] = n <= MESH_LEAF_SIZE ? NO_SPLIT : MEDIAN_SPLIT;
}

/** Splits the part at `parts[p]` as `decide` chose, into the parts at `first` and `second` (undecided). */
function splitPart(parts: Float64Array, p: number, first: number, second: number, boxes: Float32Array, order: Int32Array): void {
  const from = parts[p + P_FROM] | 0, to = parts[p + P_TO] | 0;
  const split = parts[p + P_SPLIT] | 0;
  let middle: number;
  if (split >= 0) {
    middle = partitionTriangles(
      boxes, order, from, to, parts[p + P_AXIS] | 0, parts[p + P_LOW], parts[p + P_SCALE], parts[p + P_BINS] | 0, split,
      parts, first + P_CENTRES, second + P_CENTRES,
    );
    for (let k = 0; k < 6; k++) {
      parts[first + P_BOX + k] = parts[p + P_FIRST_BOX + k];
      parts[second + P_BOX + k] = parts[p + P_SECOND_BOX + k];
    }
  } else {
    // Every centroid in one place (or no finite spread): halves by position, which ends the recursion.
    middle = (from + to) >> 1;
    scanBoxes(boxes, from, middle, parts, first);
    scanBoxes(boxes, middle, to, parts, second);
  }
  const depth = parts[p + P_DEPTH] + 1;
  parts[first + P_FROM] = from;
  parts[first + P_TO] = middle;
  parts[first + P_DEPTH] = depth;
  parts[second + P_FROM] = middle;
  parts[second + P_TO] = to;
  parts[second + P_DEPTH] = depth;
}

/**
 * Counts the triangles at positions [from, to) into `bins` buckets by their doubled centroid on
 * `axis`, and takes each bucket's box. (Hot loops live in functions of their own, where the
 * arrays are locals the compiler keeps in registers.)
 */
function binTriangles(
  boxes: Float32Array, from: number, to: number, axis: number, low: number, scale: number, bins: number,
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

/** What `bestSplit` found: the bucket to split after (−1 when every triangle fell in one) and its SAH cost. */
const found = { split: -1, cost: Infinity };

/**
 * The split of the SAH's least cost among the `bins` buckets' (after bucket b), with the box of
 * the buckets before it written into `leftBox[leftAt..leftAt + 6)`; `scratch.rightCounts` and
 * `scratch.rightBoxes` hold, for a split after bucket b, the count and box of buckets (b, bins).
 */
function bestSplit(bins: number, scratch: BuildScratch, leftBox: Float64Array, leftAt: number): typeof found {
  const { binCounts, binBoxes, rightCounts, rightBoxes } = scratch;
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
  found.split = split;
  found.cost = bestCost;
  return found;
}

/**
 * Moves the triangles at positions [from, to) whose bucket is at most `split` before the others
 * (their boxes and indices together), writing the doubled-centroid box of the first side and of
 * the second into `out[firstAt..]` and `out[secondAt..]` (6 each). Returns where the second side starts.
 */
function partitionTriangles(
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
