/**
 * Finding what a ray hits: the nearest hit (for camera, reflected and transmitted rays) and the
 * any-hit query of shadow rays, over the unbounded items and the hierarchy. The hierarchy is
 * walked nearer child first, by the ray's sign on the node's split axis.
 *
 * The nearest hit is handed on as a record of named globals (`hit*`), written once the search is
 * over, from the kept candidate alone: the candidates that lose never compute a point.
 */

import { ItemField, MatrixField, NodeField } from '../../layout';
import { anyInPairs, nearestInPairs } from './pairs';
import * as query from './query';
import { rayDX, rayDY, rayDZ, rayOX, rayOY, rayOZ } from './query';
import { ITEM_BYTES, NODE_BYTES, bvhStack, f64At, items, lastBlocker, leaves, nodeCount, nodes, unbounded, unboundedCount, unpaired, unpairedCount } from './bound-scene';
import { intersect } from './shapes';

/** Shadow rays traced so far, for the host's ray counts. */
export let shadowRays: f64 = 0;

// The hit record of the last `findNearest` that found one: the item's address, the distance
// along the world ray, the object-space ray and the object-space point.
export let hitItem: usize = 0;
export let hitT: f64 = 0;
export let hitObjectOX: f64 = 0;
export let hitObjectOY: f64 = 0;
export let hitObjectOZ: f64 = 0;
export let hitObjectDX: f64 = 0;
export let hitObjectDY: f64 = 0;
export let hitObjectDZ: f64 = 0;
export let hitX: f64 = 0;
export let hitY: f64 = 0;
export let hitZ: f64 = 0;

/** Tests item `at` and, when it is the nearest so far, makes it the one to beat. */
// @ts-ignore: decorator
@inline function tryNearest(at: usize): void {
  if (intersect(at)) {
    query.limitT = query.rootT;
    query.limitItem = at;
  }
}

/** The nearest of the unbounded items, two at a time where they pair (`pairs.ts`), else one by one. */
// @ts-ignore: decorator
@inline export function nearestUnbounded(): void {
  nearestInPairs();
  for (let i = 0; i < unpairedCount; i++) tryNearest(items + <usize>load<i32>(unpaired + (<usize>i << 2)) * ITEM_BYTES);
}

/** The nearest of the unbounded items, one by one in drawn order: what the pairs are benchmarked against. */
export function nearestUnboundedOneByOne(): void {
  for (let i = 0; i < unboundedCount; i++) tryNearest(items + <usize>load<i32>(unbounded + (<usize>i << 2)) * ITEM_BYTES);
}

/** Finds the nearest hit along the ray in `query.ray*` and fills the hit record; returns whether there is one. */
// @ts-ignore: decorator
@inline export function findNearest(): bool {
  query.anyHit = false;
  query.limitT = Infinity;
  query.limitItem = 0;
  nearestUnbounded();
  if (nodeCount > 0) walk(false, 0, 0);
  const at = query.limitItem;
  if (at == 0) return false;
  const t = query.limitT;
  hitItem = at;
  hitT = t;
  // The kept hit's object-space ray, with the very expressions of its hit test.
  const o = at + (<usize>ItemField.ObjectFromWorld << 3);
  const ox = rayOX, oy = rayOY, oz = rayOZ, dx = rayDX, dy = rayDY, dz = rayDZ;
  hitObjectOX = load<f64>(o, MatrixField.XX << 3) * ox + load<f64>(o, MatrixField.XY << 3) * oy + load<f64>(o, MatrixField.XZ << 3) * oz + load<f64>(o, MatrixField.XW << 3);
  hitObjectOY = load<f64>(o, MatrixField.YX << 3) * ox + load<f64>(o, MatrixField.YY << 3) * oy + load<f64>(o, MatrixField.YZ << 3) * oz + load<f64>(o, MatrixField.YW << 3);
  hitObjectOZ = load<f64>(o, MatrixField.ZX << 3) * ox + load<f64>(o, MatrixField.ZY << 3) * oy + load<f64>(o, MatrixField.ZZ << 3) * oz + load<f64>(o, MatrixField.ZW << 3);
  hitObjectDX = load<f64>(o, MatrixField.XX << 3) * dx + load<f64>(o, MatrixField.XY << 3) * dy + load<f64>(o, MatrixField.XZ << 3) * dz;
  hitObjectDY = load<f64>(o, MatrixField.YX << 3) * dx + load<f64>(o, MatrixField.YY << 3) * dy + load<f64>(o, MatrixField.YZ << 3) * dz;
  hitObjectDZ = load<f64>(o, MatrixField.ZX << 3) * dx + load<f64>(o, MatrixField.ZY << 3) * dy + load<f64>(o, MatrixField.ZZ << 3) * dz;
  hitX = hitObjectOX + t * hitObjectDX;
  hitY = hitObjectOY + t * hitObjectDY;
  hitZ = hitObjectOZ + t * hitObjectDZ;
  return true;
}

/**
 * Whether item `at` lets shadow rays through whatever the ray meets: a see-through refracting
 * item, whose light does not bend towards the point (no caustics) but is not blocked either.
 */
// @ts-ignore: decorator
@inline function letsShadowsThrough(at: usize): bool {
  return f64At(at, ItemField.RefractIndex) > 0 && f64At(at, ItemField.Opacity) < 1;
}

/**
 * Whether anything lies on the ray in `query.ray*` before `query.limitT`, towards light `light`.
 * A hit on a see-through refracting item does not count (`letsShadowsThrough`, asked after the hit
 * test, so that the misses most tests are pay nothing for it); the packer keeps such items out of
 * pairs, and a last blocker is only ever an item that blocked.
 */
export function occluded(light: i32): bool {
  shadowRays++;
  query.anyHit = true;
  query.limitItem = 0;
  // Neighbouring shadow rays towards one light are mostly stopped by the same item: ask it first.
  const slot = lastBlocker + (<usize>light << 2);
  const cached = load<usize>(slot);
  if (cached != 0 && intersect(cached)) return true;
  // Which item blocks does not change the answer, only which is asked first next time.
  if (anyInPairs(slot)) return true;
  for (let i = 0; i < unpairedCount; i++) {
    const at = items + <usize>load<i32>(unpaired + (<usize>i << 2)) * ITEM_BYTES;
    if (at != cached && intersect(at) && !letsShadowsThrough(at)) {
      store<usize>(slot, at);
      return true;
    }
  }
  return nodeCount > 0 && walk(true, slot, cached);
}

/**
 * Visits the nodes whose box the ray enters before `query.limitT`, testing their items: for the
 * nearest hit, or until the first hit when `anyHit` (remembering the blocker at `blockerSlot`),
 * leaving out item `asked`, which the any-hit query tested first and found not blocking (0 for
 * none): the same test on the same ray answers the same, and a mesh's is a walk of its own.
 * Returns whether an any-hit query was answered yes.
 */
function walk(anyHit: bool, blockerSlot: usize, asked: usize): bool {
  const ox = rayOX, oy = rayOY, oz = rayOZ;
  // Reciprocal directions for the slab test; a zero component gives ±Infinity, and a NaN from
  // 0·Infinity compares false below, which leaves that axis out.
  const ix = 1 / rayDX, iy = 1 / rayDY, iz = 1 / rayDZ;
  const lowerFirstX = rayDX >= 0, lowerFirstY = rayDY >= 0, lowerFirstZ = rayDZ >= 0;
  const stack = bvhStack;
  let top: usize = 0;
  store<i32>(stack, 0);
  top = 1;
  while (top > 0) {
    top--;
    const node = load<i32>(stack + (top << 2));
    const b = nodes + <usize>node * NODE_BYTES;
    let enter: f64 = 0;
    let leave = query.limitT;
    let t1 = (f64At(b, NodeField.Min) - ox) * ix, t2 = (f64At(b, NodeField.Max) - ox) * ix;
    if (t1 > t2) { const swap = t1; t1 = t2; t2 = swap; }
    if (t1 > enter) enter = t1;
    if (t2 < leave) leave = t2;
    t1 = (f64At(b, NodeField.Min + 1) - oy) * iy; t2 = (f64At(b, NodeField.Max + 1) - oy) * iy;
    if (t1 > t2) { const swap = t1; t1 = t2; t2 = swap; }
    if (t1 > enter) enter = t1;
    if (t2 < leave) leave = t2;
    t1 = (f64At(b, NodeField.Min + 2) - oz) * iz; t2 = (f64At(b, NodeField.Max + 2) - oz) * iz;
    if (t1 > t2) { const swap = t1; t1 = t2; t2 = swap; }
    if (t1 > enter) enter = t1;
    if (t2 < leave) leave = t2;
    if (enter > leave) continue;
    const kind = <i32>f64At(b, NodeField.Kind);
    const next = <i32>f64At(b, NodeField.Next);
    if (kind > 0) {
      for (let k = 0; k < kind; k++) {
        const at = items + <usize>load<i32>(leaves + (<usize>(next + k) << 2)) * ITEM_BYTES;
        if (anyHit) {
          if (at != asked && intersect(at) && !letsShadowsThrough(at)) {
            store<usize>(blockerSlot, at);
            return true;
          }
        } else {
          tryNearest(at);
        }
      }
    } else {
      // The lower child follows its parent; go into the one on the ray's side first.
      const axis = -1 - kind;
      const lowerFirst = axis == 0 ? lowerFirstX : axis == 1 ? lowerFirstY : lowerFirstZ;
      store<i32>(stack + (top << 2), lowerFirst ? next : node + 1);
      store<i32>(stack + ((top + 1) << 2), lowerFirst ? node + 1 : next);
      top += 2;
    }
  }
  return false;
}
