/**
 * The unbounded items that no hierarchy can cull, tested two at a time: each pair of the layout's
 * pairs section (`PairField`) holds two items of one kind, field by field in the two lanes of an
 * f64x2 vector, so one vector instruction does the work of the same instruction in both items'
 * scalar hit tests (`intersect` in `shapes.ts`). Each lane computes exactly what `intersect`
 * computes for its item, operation for operation (WebAssembly has no fused multiply-add, and
 * `f64x2.pmin` is JavaScript's `a < b ? a : b`), so the roots are the same bits.
 *
 * A pair skips its square root and divisions only when both discriminants are negative: the one
 * branch on the data is taken for both lanes at once, and misses are what most rays meet.
 *
 * Built without SIMD (the scalar engine, and the JavaScript that wasm2js makes of it), a pair's
 * two items are tested one after the other by `intersect`, lane 0 first: the same roots, met in
 * the same order, so the same nearest hit and the same ties. `ASC_FEATURE_SIMD` is a compile-time
 * constant, so the branch not taken is not compiled at all (no vector instruction in that build).
 */

import { LINEAR_EPSILON, PairField, PairKind } from '../../layout';
import { ITEM_BYTES, PAIR_BYTES, items, pairCount, pairs } from './bound-scene';
import * as query from './query';
import { rayDX, rayDY, rayDZ, rayOX, rayOY, rayOZ } from './query';
import { intersect } from './shapes';

/** Field `field` of both items of the pair at `pair`, as one vector (lane 0: the first item). */
// @ts-ignore: decorator
@inline function lanes(pair: usize, field: i32): v128 {
  return v128.load(pair + (<usize>field << 4));
}

/** Lane `lane`'s item address. */
// @ts-ignore: decorator
@inline function itemOf(pair: usize, lane: i32): usize {
  return items + <usize>(<i32>load<f64>(pair + (<usize>PairField.Item << 4) + (<usize>lane << 3))) * ITEM_BYTES;
}

/**
 * Row `row` of objectFromWorld applied to the point (x, y, z), for both items: the scalar test's
 * `m0·x + m1·y + m2·z + m3`, in its order.
 */
// @ts-ignore: decorator
@inline function rowOfPoint(pair: usize, row: i32, x: v128, y: v128, z: v128): v128 {
  const m = PairField.ObjectFromWorld + row * 4;
  return f64x2.add(
    f64x2.add(f64x2.add(f64x2.mul(lanes(pair, m), x), f64x2.mul(lanes(pair, m + 1), y)), f64x2.mul(lanes(pair, m + 2), z)),
    lanes(pair, m + 3),
  );
}

/** Row `row` of objectFromWorld applied to the direction (x, y, z), for both items. */
// @ts-ignore: decorator
@inline function rowOfDirection(pair: usize, row: i32, x: v128, y: v128, z: v128): v128 {
  const m = PairField.ObjectFromWorld + row * 4;
  return f64x2.add(f64x2.add(f64x2.mul(lanes(pair, m), x), f64x2.mul(lanes(pair, m + 1), y)), f64x2.mul(lanes(pair, m + 2), z));
}

/**
 * Per lane, the item's nearest root with 0 < t ≤ limitT, or −1. The limit is taken loosely here
 * (a root at limitT is kept whatever the tie rule says) and strictly by the caller, per lane: a
 * root at the limit that loses the tie leaves its item no other (its far root is not nearer).
 */
function pairRoots(pair: usize): v128 {
  const kind = <i32>load<f64>(pair);
  const zero = f64x2.splat(0);
  const none = f64x2.splat(-1);
  const limit = f64x2.splat(query.limitT);
  const ox = f64x2.splat(rayOX), oy = f64x2.splat(rayOY), oz = f64x2.splat(rayOZ);
  const dx = f64x2.splat(rayDX), dy = f64x2.splat(rayDY), dz = f64x2.splat(rayDZ);
  let near: v128, far: v128;
  if (kind == PairKind.Plane) {
    const pz = rowOfPoint(pair, 2, ox, oy, oz);
    const vz = rowOfDirection(pair, 2, dx, dy, dz);
    near = f64x2.div(f64x2.neg(pz), vz);
    const hit = v128.and(v128.and(f64x2.ne(vz, zero), f64x2.gt(near, zero)), f64x2.le(near, limit));
    return v128.bitselect(near, none, hit);
  }
  if (kind == PairKind.Cylinder) {
    // Coefficients of a·t² + b·t + c = 0 in object space, where the cylinder is x² + y² = r².
    const px = rowOfPoint(pair, 0, ox, oy, oz);
    const py = rowOfPoint(pair, 1, ox, oy, oz);
    const vx = rowOfDirection(pair, 0, dx, dy, dz);
    const vy = rowOfDirection(pair, 1, dx, dy, dz);
    const a = f64x2.add(f64x2.mul(vx, vx), f64x2.mul(vy, vy));
    const b = f64x2.mul(f64x2.splat(2), f64x2.add(f64x2.mul(px, vx), f64x2.mul(py, vy)));
    const c = f64x2.sub(f64x2.add(f64x2.mul(px, px), f64x2.mul(py, py)), lanes(pair, PairField.RadiusSquared));
    if (v128.any_true(f64x2.lt(f64x2.abs(a), f64x2.splat(LINEAR_EPSILON)))) {
      // A ray along a cylinder's axis: the scalar test's linear case, item by item (rare).
      const first = intersect(itemOf(pair, 0)) ? query.rootT : -1;
      const second = intersect(itemOf(pair, 1)) ? query.rootT : -1;
      return f64x2.replace_lane(f64x2.splat(first), 1, second);
    }
    const discriminant = f64x2.sub(f64x2.mul(b, b), f64x2.mul(f64x2.mul(f64x2.splat(4), a), c));
    if (!v128.any_true(f64x2.ge(discriminant, zero))) return none;
    // A lane with a negative discriminant gets NaN roots, which count nowhere below.
    const root = f64x2.sqrt(discriminant);
    const twoA = f64x2.mul(f64x2.splat(2), a);
    const t1 = f64x2.div(f64x2.sub(f64x2.neg(b), root), twoA);
    const t2 = f64x2.div(f64x2.add(f64x2.neg(b), root), twoA);
    // t1 < t2 ? t1 : t2, and t1 < t2 ? t2 : t1.
    near = f64x2.pmin(t2, t1);
    far = f64x2.pmax(t1, t2);
  } else {
    // A sphere in world space: |o + t·d − c|² = R², with |d| = 1.
    const cx = f64x2.sub(ox, lanes(pair, PairField.WorldCentre));
    const cy = f64x2.sub(oy, lanes(pair, PairField.WorldCentre + 1));
    const cz = f64x2.sub(oz, lanes(pair, PairField.WorldCentre + 2));
    const half = f64x2.add(f64x2.add(f64x2.mul(cx, dx), f64x2.mul(cy, dy)), f64x2.mul(cz, dz));
    const distanceSquared = f64x2.add(f64x2.add(f64x2.mul(cx, cx), f64x2.mul(cy, cy)), f64x2.mul(cz, cz));
    const discriminant = f64x2.sub(f64x2.mul(half, half), f64x2.sub(distanceSquared, lanes(pair, PairField.RadiusSquared)));
    if (!v128.any_true(f64x2.ge(discriminant, zero))) return none;
    const root = f64x2.sqrt(discriminant);
    near = f64x2.sub(f64x2.neg(half), root);
    far = f64x2.add(f64x2.neg(half), root);
  }
  const nearCounts = v128.and(f64x2.gt(near, zero), f64x2.le(near, limit));
  const farCounts = v128.and(f64x2.gt(far, zero), f64x2.le(far, limit));
  return v128.bitselect(near, v128.bitselect(far, none, farCounts), nearCounts);
}

/** Whether root t of lane `lane` counts under the tie rule (`counts` of `query.ts`). */
// @ts-ignore: decorator
@inline function laneCounts(t: f64, pair: usize, lane: i32): bool {
  return t > 0 && (t < query.limitT || (t == query.limitT && itemOf(pair, lane) < query.limitItem));
}

/** Tests every pair for the nearest hit, making each nearer hit the one to beat. */
// @ts-ignore: decorator
@inline export function nearestInPairs(): void {
  if (!ASC_FEATURE_SIMD) {
    for (let p = 0; p < pairCount; p++) {
      const pair = pairs + <usize>p * PAIR_BYTES;
      for (let lane = 0; lane < 2; lane++) {
        const at = itemOf(pair, lane);
        if (intersect(at)) {
          query.limitT = query.rootT;
          query.limitItem = at;
        }
      }
    }
    return;
  }
  for (let p = 0; p < pairCount; p++) {
    const pair = pairs + <usize>p * PAIR_BYTES;
    const roots = pairRoots(pair);
    // Lane by lane, as if tested one after the other: the second lane meets the first's hit.
    const first = f64x2.extract_lane(roots, 0);
    if (laneCounts(first, pair, 0)) {
      query.limitT = first;
      query.limitItem = itemOf(pair, 0);
    }
    const second = f64x2.extract_lane(roots, 1);
    if (laneCounts(second, pair, 1)) {
      query.limitT = second;
      query.limitItem = itemOf(pair, 1);
    }
  }
}

/** Whether some pair's item lies on the ray before `query.limitT`; its address goes to `blockerSlot`. */
export function anyInPairs(blockerSlot: usize): bool {
  if (!ASC_FEATURE_SIMD) {
    for (let p = 0; p < pairCount; p++) {
      const pair = pairs + <usize>p * PAIR_BYTES;
      for (let lane = 0; lane < 2; lane++) {
        const at = itemOf(pair, lane);
        if (intersect(at)) {
          store<usize>(blockerSlot, at);
          return true;
        }
      }
    }
    return false;
  }
  for (let p = 0; p < pairCount; p++) {
    const pair = pairs + <usize>p * PAIR_BYTES;
    const roots = pairRoots(pair);
    if (laneCounts(f64x2.extract_lane(roots, 0), pair, 0)) {
      store<usize>(blockerSlot, itemOf(pair, 0));
      return true;
    }
    if (laneCounts(f64x2.extract_lane(roots, 1), pair, 1)) {
      store<usize>(blockerSlot, itemOf(pair, 1));
      return true;
    }
  }
  return false;
}
