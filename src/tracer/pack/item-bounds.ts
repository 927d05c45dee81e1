/**
 * The items' world boxes, and the scene hierarchy built of them (`scene-bvh.ts`): what lets a ray
 * skip the items it cannot hit.
 */

import type { SceneItems } from '../../scene-lang/index.ts';
import { NODE_STRIDE, ShapeTag } from '../layout.ts';
import { TAG_OF_SHAPE_INDEX } from './item-shape.ts';
import { meshOfItem, type MeshPlan } from './meshes.ts';
import { buildBvh, refitBvh, type BuiltBvh, type BvhLayout } from './scene-bvh.ts';

/** Scratch for `worldBox`: the object box, [min, max] per axis. */
const objectBox = new Float64Array(6);

/**
 * Writes the world box of item i (min xyz, max xyz) into `out` and returns true, or returns false
 * when the item is unbounded: its object box's eight corners go through worldFromObject.
 */
function worldBox(items: SceneItems, i: number, meshes: MeshPlan, out: Float64Array): boolean {
  const r = items.radius[i];
  const shape = TAG_OF_SHAPE_INDEX[items.shape[i]];
  const box = objectBox;
  if (shape === ShapeTag.Mesh) return meshWorldBox(items, i, meshes, out);
  // The shape's own extent per axis, Infinity where it has none.
  const flat = shape === ShapeTag.Plane || shape === ShapeTag.Portal;
  const round = shape === ShapeTag.Sphere || shape === ShapeTag.Cylinder;
  const reachX = round ? r : shape === ShapeTag.Portal ? r : Infinity;
  const reachY = round ? r : shape === ShapeTag.Portal ? r / Math.SQRT2 : Infinity;
  const reachZ = shape === ShapeTag.Sphere ? r : flat ? 0 : Infinity;
  box[0] = -reachX; box[1] = reachX;
  box[2] = -reachY; box[3] = reachY;
  box[4] = -reachZ; box[5] = reachZ;
  // Limits cut the extent; for a cone, cut z bounds its radius too (√k·|z|).
  const limits = items.limits;
  for (let axis = 0; axis < 3; axis++) {
    const min = limits[i * 6 + axis * 2], max = limits[i * 6 + axis * 2 + 1];
    if (!(min < max)) continue;
    if (min > box[axis * 2]) box[axis * 2] = min;
    if (max < box[axis * 2 + 1]) box[axis * 2 + 1] = max;
  }
  if (shape === ShapeTag.Cone && Number.isFinite(box[4]) && Number.isFinite(box[5])) {
    const reach = Math.sqrt(Math.max(0, r)) * Math.max(Math.abs(box[4]), Math.abs(box[5]));
    box[0] = Math.max(box[0], -reach);
    box[1] = Math.min(box[1], reach);
    box[2] = Math.max(box[2], -reach);
    box[3] = Math.min(box[3], reach);
  }
  for (let k = 0; k < 6; k++) if (!Number.isFinite(box[k])) return false;
  transformBox(items, i, out);
  return true;
}

/**
 * The world box of mesh item i: its mesh's object box, cut by its limits, through worldFromObject.
 * An item whose mesh index names no mesh draws nothing: a point at its origin.
 */
function meshWorldBox(items: SceneItems, i: number, meshes: MeshPlan, out: Float64Array): boolean {
  const box = objectBox;
  const mesh = meshOfItem(items, i, meshes);
  const bounds = mesh >= 0 ? meshes.hierarchies[mesh].bounds : null;
  for (let axis = 0; axis < 3; axis++) {
    let min = bounds ? bounds[axis] : 0;
    let max = bounds ? bounds[axis + 3] : 0;
    const limitMin = items.limits[i * 6 + axis * 2], limitMax = items.limits[i * 6 + axis * 2 + 1];
    if (limitMin < limitMax) {
      if (limitMin > min) min = limitMin;
      if (limitMax < max) max = limitMax;
      // Limits that miss the mesh leave nothing: an empty box still needs a place.
      if (max < min) max = min;
    }
    box[axis * 2] = min;
    box[axis * 2 + 1] = max;
  }
  transformBox(items, i, out);
  return true;
}

/**
 * The world box (into `out`) of the object box in `objectBox` of item i: its eight corners through
 * worldFromObject, widened by a hair. Each row's lowest corner is the one that takes, term by term,
 * the lower of the two products: a rounded product and sum do not decrease as a term grows, so
 * that corner's sum, in the same order of operations, is the least of the eight, bit for bit (but
 * for the sign of a zero, which the widening takes away). Only where a sum meets ∞ − ∞ are the
 * corners gone through one by one, as that argument needs no NaN.
 */
function transformBox(items: SceneItems, i: number, out: Float64Array): void {
  const box = objectBox;
  const m = items.worldFromObject;
  const at = i * 16;
  for (let row = 0; row < 3; row++) {
    const xl = m[at + row] * box[0], xh = m[at + row] * box[1];
    const yl = m[at + 4 + row] * box[2], yh = m[at + 4 + row] * box[3];
    const zl = m[at + 8 + row] * box[4], zh = m[at + 8 + row] * box[5];
    const low = (xl < xh ? xl : xh) + (yl < yh ? yl : yh) + (zl < zh ? zl : zh) + m[at + 12 + row];
    const high = (xl > xh ? xl : xh) + (yl > yh ? yl : yh) + (zl > zh ? zl : zh) + m[at + 12 + row];
    if (low !== low || high !== high) {
      cornersBox(m, at, out);
      break;
    }
    out[row] = low;
    out[row + 3] = high;
  }
  // Widen by a hair so that hits exactly on a box face (a flat portal, say) are never culled.
  for (let axis = 0; axis < 3; axis++) {
    const pad = 1e-7 * Math.max(1, Math.abs(out[axis]), Math.abs(out[axis + 3]));
    out[axis] -= pad;
    out[axis + 3] += pad;
  }
}

/** The box (into `out`) of the eight corners of `objectBox` through the matrix at `m[at]`, corner by corner (NaN corners left out). */
function cornersBox(m: Float64Array, at: number, out: Float64Array): void {
  const box = objectBox;
  for (let axis = 0; axis < 3; axis++) {
    out[axis] = Infinity;
    out[axis + 3] = -Infinity;
  }
  for (let corner = 0; corner < 8; corner++) {
    const x = box[corner & 1 ? 1 : 0];
    const y = box[corner & 2 ? 3 : 2];
    const z = box[corner & 4 ? 5 : 4];
    for (let row = 0; row < 3; row++) {
      const v = m[at + row] * x + m[at + 4 + row] * y + m[at + 8 + row] * z + m[at + 12 + row];
      if (v < out[row]) out[row] = v;
      if (v > out[row + 3]) out[row + 3] = v;
    }
  }
}

/**
 * The hierarchies built last, by the items they were built of (a scene's items are not changed
 * once compiled): what `refitHierarchy` starts from, the centres it split by among it. A WeakMap,
 * so a scene let go lets its entry go.
 */
const builtOf = new WeakMap<SceneItems, BuiltBvh>();

/** The hierarchy of the scene's items, or (`hierarchy` false) every item listed as unbounded. */
export function buildHierarchy(items: SceneItems, meshes: MeshPlan, hierarchy: boolean): BvhLayout {
  const bvh = buildBvh(items.count, hierarchy ? (i, out) => worldBox(items, i, meshes, out) : () => false);
  // A hierarchy of one leaf (a few bounded items) saves less than its box test costs every ray:
  // its items join the unbounded ones, where the kernel pairs them. Which list holds an item
  // changes no hit, only the order of the tests.
  if (bvh.nodes.length === NODE_STRIDE) return buildBvh(items.count, () => false);
  if (hierarchy) builtOf.set(items, bvh);
  return bvh;
}

/**
 * The hierarchy of `items` as `buildHierarchy` would build it, from `earlier` (the one it built of
 * `before`, an earlier revision's items, as many) where only the items marked in `moved` may have
 * moved: `earlier` itself when none did, else refitted when every split stands (`refitBvh`); null
 * when a build would differ, or when what `before`'s build split by is not at hand.
 */
export function refitHierarchy(earlier: BvhLayout, before: SceneItems, items: SceneItems, meshes: MeshPlan, moved: Uint8Array): BvhLayout | null {
  const built = builtOf.get(before);
  if (!moved.includes(1)) {
    if (built) builtOf.set(items, built);
    return earlier;
  }
  const refitted = built ? refitBvh(built, items.count, (i, out) => worldBox(items, i, meshes, out), moved) : null;
  if (refitted) builtOf.set(items, refitted);
  return refitted;
}
