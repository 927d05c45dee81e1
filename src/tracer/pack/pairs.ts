/**
 * The pairs of unbounded items of one kind, which the kernel tests two at a time, and the list
 * of the unpaired rest.
 */

import type { SceneItems } from '../../scene-lang/index.ts';
import { ITEM_STRIDE, ItemField, PAIR_STRIDE, PairField, PairKind, ShapeTag } from '../layout.ts';
import { TAG_OF_SHAPE_INDEX, limitAxes, uniformScale } from './item-shape.ts';
import type { SceneViews } from './packed-scene.ts';

/** Pairs of unbounded items of one kind: `kind[p]`, and the items at `items[2p]`, `items[2p + 1]`. */
export interface Pairs {
  readonly count: number;
  readonly kind: Uint8Array;
  readonly items: Int32Array;
  readonly unpaired: Int32Array;
}

/**
 * Splits the unbounded items into pairs of one kind, which the kernel tests two at a time, and
 * the rest (other shapes, items with limits or texture holes, a kind's odd one out), in drawn
 * order. A nearest hit is the nearest root with ties to the first drawn, and an any-hit query a
 * yes or no, whatever order the items are tested in: so items may be regrouped freely.
 */
export function pairUnbounded(items: SceneItems, unbounded: Int32Array, holes: Uint8Array): Pairs {
  const byKind = new Map<PairKind, number[]>();
  const unpaired: number[] = [];
  for (const i of unbounded) {
    const shape = TAG_OF_SHAPE_INDEX[items.shape[i]];
    let kind: PairKind | null = null;
    // Refracting see-through items are tested one by one: the shadow-ray search passes them over (`letsShadowsThrough`).
    const shadowClear = items.refractIndex[i] > 0 && items.opacity[i] < 1;
    if (limitAxes(items, i) === 0 && !holes[i] && !shadowClear) {
      if (shape === ShapeTag.Plane) kind = PairKind.Plane;
      else if (shape === ShapeTag.Cylinder) kind = PairKind.Cylinder;
      else if (shape === ShapeTag.Sphere && uniformScale(items.worldFromObject, i) > 0) kind = PairKind.WorldSphere;
    }
    if (kind === null) unpaired.push(i);
    else if (byKind.has(kind)) byKind.get(kind)!.push(i);
    else byKind.set(kind, [i]);
  }
  let count = 0;
  for (const members of byKind.values()) count += members.length >> 1;
  const kinds = new Uint8Array(count);
  const pairItems = new Int32Array(count * 2);
  let p = 0;
  for (const [kind, members] of byKind) {
    for (let k = 0; k + 1 < members.length; k += 2, p++) {
      kinds[p] = kind;
      pairItems[p * 2] = members[k];
      pairItems[p * 2 + 1] = members[k + 1];
    }
    if (members.length % 2 === 1) unpaired.push(members[members.length - 1]);
  }
  return { count, kind: kinds, items: pairItems, unpaired: Int32Array.from(unpaired).sort() };
}

/** Writes the pairs (copies of their items' records, which must be written first) and the unpaired list. */
export function writePairs(views: SceneViews, pairs: Pairs): void {
  const records = views.items;
  const out = views.pairs;
  for (let p = 0; p < pairs.count; p++) {
    const kind = pairs.kind[p];
    const at = p * PAIR_STRIDE;
    const radiusSquared = kind === PairKind.WorldSphere ? ItemField.WorldRadiusSquared : ItemField.RadiusSquared;
    for (let lane = 0; lane < 2; lane++) {
      const item = pairs.items[p * 2 + lane];
      const record = item * ITEM_STRIDE;
      out[at + PairField.Kind * 2 + lane] = kind;
      out[at + PairField.Item * 2 + lane] = item;
      for (let k = 0; k < 12; k++) out[at + (PairField.ObjectFromWorld + k) * 2 + lane] = records[record + ItemField.ObjectFromWorld + k];
      out[at + PairField.RadiusSquared * 2 + lane] = records[record + radiusSquared];
      for (let k = 0; k < 3; k++) out[at + (PairField.WorldCentre + k) * 2 + lane] = records[record + ItemField.WorldCentre + k];
    }
  }
  views.unpaired.set(pairs.unpaired);
}
