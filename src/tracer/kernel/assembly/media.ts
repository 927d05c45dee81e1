/**
 * The medium stack: the refracting items a ray is inside, innermost last (in the worker's
 * scratch), and the one rule both integrators read it by, which indices of refraction a ray
 * meets at a refracting item's surface.
 */

import { ItemField } from '../../layout';
import { f64At, mediumStack } from './bound-scene';

/** The item (address) at place `k` of the medium stack. */
// @ts-ignore: decorator
@inline export function mediumAt(k: i32): usize {
  return load<u32>(mediumStack + (<usize>k << 2));
}

// @ts-ignore: decorator
@inline export function setMediumAt(k: i32, at: usize): void {
  store<u32>(mediumStack + (<usize>k << 2), <u32>at);
}

// The answer of the last `interfaceAt`.
/** The place of the item in the stack (for a ray leaving an item not in it, the top), or −1. */
export let stackPosition: i32 = -1;
/** The index of refraction on the ray's side, and beyond the surface. */
export let indexHere: f64 = 1;
export let indexBeyond: f64 = 1;

/**
 * The indices a ray meets at refracting item `at` (of index `refractIndex`), `entering` it or
 * not, with `count` items on the stack: on its side, the innermost medium it is in (or, with none,
 * air entering and the item itself leaving); beyond, the item entering, or leaving, the medium
 * innermost once the item is left (air with none).
 */
// @ts-ignore: decorator
@inline export function interfaceAt(at: usize, refractIndex: f64, entering: bool, count: i32): void {
  let position: i32 = -1;
  for (let k = count - 1; k >= 0; k--) {
    if (mediumAt(k) == at) {
      position = k;
      break;
    }
  }
  if (!entering && position < 0) position = count - 1;
  stackPosition = position;
  indexHere = count > 0 ? f64At(mediumAt(count - 1), ItemField.RefractIndex) : entering ? 1 : refractIndex;
  let beyond = refractIndex;
  if (!entering) {
    const top = position == count - 1 ? count - 2 : count - 1;
    beyond = top >= 0 ? f64At(mediumAt(top), ItemField.RefractIndex) : 1;
  }
  indexBeyond = beyond;
}
