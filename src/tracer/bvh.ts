/**
 * A bounding volume hierarchy over the items that have a finite extent (spheres, portals, and any
 * shape whose limits close it), built when the scene is packed. Unbounded items (a plane without
 * limits, an uncut cylinder or cone) are listed apart and tested on every ray.
 */

import { ITEM_STRIDE, ItemField } from './pack.ts';

const SHAPE_PLANE = 0;
const SHAPE_SPHERE = 1;
const SHAPE_CYLINDER = 2;
const SHAPE_CONE = 3;
const SHAPE_PORTAL = 4;

/** Numbers per node in `BvhLayout.nodes`: box min xyz, box max xyz, first, count. */
export const NODE_STRIDE = 8;
/** Items per leaf at most; below this a split costs more than it saves. */
const LEAF_SIZE = 4;
/** The deepest a traversal stack can get: median splits halve the items each level. */
export const MAX_BVH_DEPTH = 64;

export interface BvhLayout {
  /**
   * `NODE_STRIDE` numbers per node. An inner node has count 0 and its children at index + 1 and
   * at `first`; a leaf has count > 0 and its items at `leafItems[first … first + count)`.
   */
  readonly nodes: Float64Array;
  /** Item offsets (into `PackedScene.items`) of the leaves, in drawn order within each leaf. */
  readonly leafItems: Int32Array;
  /** Item offsets of the unbounded items, in drawn order. */
  readonly unbounded: Int32Array;
}

/** The object-space box of an item, or null when it is unbounded. */
function objectBox(items: Float64Array, at: number): number[] | null {
  const shape = items[at + ItemField.Shape];
  const r = items[at + ItemField.Radius];
  // The shape's own extent per axis ([min, max] × 3), Infinity where it has none.
  let box: number[];
  switch (shape) {
    case SHAPE_SPHERE:
      box = [-r, r, -r, r, -r, r];
      break;
    case SHAPE_PORTAL:
      box = [-r, r, -r / Math.SQRT2, r / Math.SQRT2, 0, 0];
      break;
    case SHAPE_PLANE:
      box = [-Infinity, Infinity, -Infinity, Infinity, 0, 0];
      break;
    case SHAPE_CYLINDER:
      box = [-r, r, -r, r, -Infinity, Infinity];
      break;
    default:
      box = [-Infinity, Infinity, -Infinity, Infinity, -Infinity, Infinity];
  }
  // Limits cut the extent; for a cone, cut z bounds its radius too (√k·|z|).
  const axes = items[at + ItemField.LimitAxes];
  for (let axis = 0; axis < 3; axis++) {
    if ((axes & (1 << axis)) === 0) continue;
    box[axis * 2] = Math.max(box[axis * 2], items[at + ItemField.Limits + axis * 2]);
    box[axis * 2 + 1] = Math.min(box[axis * 2 + 1], items[at + ItemField.Limits + axis * 2 + 1]);
  }
  if (shape === SHAPE_CONE && Number.isFinite(box[4]) && Number.isFinite(box[5])) {
    const reach = Math.sqrt(Math.max(0, r)) * Math.max(Math.abs(box[4]), Math.abs(box[5]));
    box[0] = Math.max(box[0], -reach);
    box[1] = Math.min(box[1], reach);
    box[2] = Math.max(box[2], -reach);
    box[3] = Math.min(box[3], reach);
  }
  return box.every(Number.isFinite) ? box : null;
}

/** The world box (min xyz, max xyz) of an object box's eight corners through worldFromObject. */
function worldBox(items: Float64Array, at: number, box: number[]): number[] {
  const w = at + ItemField.WorldFromObject;
  const out = [Infinity, Infinity, Infinity, -Infinity, -Infinity, -Infinity];
  for (let corner = 0; corner < 8; corner++) {
    const x = box[corner & 1 ? 1 : 0];
    const y = box[corner & 2 ? 3 : 2];
    const z = box[corner & 4 ? 5 : 4];
    for (let row = 0; row < 3; row++) {
      const v = items[w + row * 4] * x + items[w + row * 4 + 1] * y + items[w + row * 4 + 2] * z + items[w + row * 4 + 3];
      out[row] = Math.min(out[row], v);
      out[row + 3] = Math.max(out[row + 3], v);
    }
  }
  // Widen by a hair so that hits exactly on a box face (a flat portal, say) are never culled.
  for (let axis = 0; axis < 3; axis++) {
    const pad = 1e-7 * Math.max(1, Math.abs(out[axis]), Math.abs(out[axis + 3]));
    out[axis] -= pad;
    out[axis + 3] += pad;
  }
  return out;
}

interface Entry {
  readonly at: number;
  readonly box: number[];
  readonly centre: [number, number, number];
}

export function buildBvh(items: Float64Array, itemCount: number): BvhLayout {
  const bounded: Entry[] = [];
  const unbounded: number[] = [];
  for (let i = 0; i < itemCount; i++) {
    const at = i * ITEM_STRIDE;
    const box = objectBox(items, at);
    if (!box) {
      unbounded.push(at);
      continue;
    }
    const world = worldBox(items, at, box);
    bounded.push({ at, box: world, centre: [(world[0] + world[3]) / 2, (world[1] + world[4]) / 2, (world[2] + world[5]) / 2] });
  }

  const nodes: number[] = [];
  const leafItems: number[] = [];
  // Builds the subtree of `entries` at the next free node; returns nothing, writes in place.
  const build = (entries: Entry[], depth: number): void => {
    const index = nodes.length / NODE_STRIDE;
    const bounds = [Infinity, Infinity, Infinity, -Infinity, -Infinity, -Infinity];
    for (const e of entries) {
      for (let k = 0; k < 3; k++) {
        bounds[k] = Math.min(bounds[k], e.box[k]);
        bounds[k + 3] = Math.max(bounds[k + 3], e.box[k + 3]);
      }
    }
    nodes.push(...bounds, 0, 0);
    if (entries.length <= LEAF_SIZE || depth >= MAX_BVH_DEPTH - 2) {
      // Drawn order within a leaf keeps ties between coincident surfaces as the item list has them.
      const sorted = [...entries].sort((a, b) => a.at - b.at);
      nodes[index * NODE_STRIDE + 6] = leafItems.length;
      nodes[index * NODE_STRIDE + 7] = sorted.length;
      for (const e of sorted) leafItems.push(e.at);
      return;
    }
    // Split at the median centre along the axis where the centres spread most.
    let axis = 0;
    let widest = -1;
    for (let k = 0; k < 3; k++) {
      let low = Infinity, high = -Infinity;
      for (const e of entries) {
        low = Math.min(low, e.centre[k]);
        high = Math.max(high, e.centre[k]);
      }
      if (high - low > widest) {
        widest = high - low;
        axis = k;
      }
    }
    const sorted = [...entries].sort((a, b) => a.centre[axis] - b.centre[axis] || a.at - b.at);
    const half = sorted.length >> 1;
    build(sorted.slice(0, half), depth + 1);
    nodes[index * NODE_STRIDE + 6] = nodes.length / NODE_STRIDE;
    build(sorted.slice(half), depth + 1);
  };
  if (bounded.length > 0) build(bounded, 0);
  return { nodes: new Float64Array(nodes), leafItems: new Int32Array(leafItems), unbounded: new Int32Array(unbounded) };
}
