/**
 * What the packer reads of an item's shape from the scene's columns, for its bounds, its record
 * and its pairing: its shape's tag, the axes its limits cut, and its scale when uniform.
 */

import type { SceneItems, ShapeType } from '../../scene-lang/index.ts';
import { SHAPE_TYPES } from '../../scene-lang/index.ts';
import { ShapeTag } from '../layout.ts';

const TAG_OF_SHAPE: Record<ShapeType, ShapeTag> = {
  plane: ShapeTag.Plane,
  sphere: ShapeTag.Sphere,
  cylinder: ShapeTag.Cylinder,
  cone: ShapeTag.Cone,
  portal: ShapeTag.Portal,
  mesh: ShapeTag.Mesh,
};
/** The tag of each shape by its index in `SHAPE_TYPES`, as the scene's items hold it. */
export const TAG_OF_SHAPE_INDEX = Uint8Array.from(SHAPE_TYPES, (name) => TAG_OF_SHAPE[name]);

/**
 * The scale of affine matrix `m` of `matrices` when it only rotates, translates and scales
 * uniformly (its columns orthogonal and of one length), or 0 for any other.
 */
export function uniformScale(matrices: Float64Array, m: number): number {
  const at = m * 16;
  const length = Math.sqrt(columnDot(matrices, at, 0, 0));
  const tolerance = 1e-12 * length * length;
  const same =
    Math.abs(columnDot(matrices, at, 1, 1) - length * length) <= tolerance &&
    Math.abs(columnDot(matrices, at, 2, 2) - length * length) <= tolerance;
  const orthogonal =
    Math.abs(columnDot(matrices, at, 0, 1)) <= tolerance &&
    Math.abs(columnDot(matrices, at, 1, 2)) <= tolerance &&
    Math.abs(columnDot(matrices, at, 0, 2)) <= tolerance;
  return same && orthogonal ? length : 0;
}

/** The dot product of columns a and b of the column-major 4×4 matrix at `matrices[at]` (their xyz parts). */
function columnDot(matrices: Float64Array, at: number, a: number, b: number): number {
  return matrices[at + a * 4] * matrices[at + b * 4] + matrices[at + a * 4 + 1] * matrices[at + b * 4 + 1] + matrices[at + a * 4 + 2] * matrices[at + b * 4 + 2];
}

/** Bits 0, 1, 2 set where item i's limits cut the x, y, z axis (min < max). */
export function limitAxes(items: SceneItems, i: number): number {
  const limits = items.limits;
  let axes = 0;
  for (let axis = 0; axis < 3; axis++) if (limits[i * 6 + axis * 2] < limits[i * 6 + axis * 2 + 1]) axes |= 1 << axis;
  return axes;
}
