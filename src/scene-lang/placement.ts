/**
 * The transforms of items, groups and the eye: degrees turned into 4×4 matrices, and the matrix
 * copies and inverses the compiler writes into the items' columns.
 */

import { mat4 } from 'gl-matrix';
import type { Vec3 } from './scene-graph.ts';

const DEGREES = Math.PI / 180;

/** `Translate(coords)·RotX·RotY·RotZ` into `out`: the transform of an item, a group or (without translation) the eye. */
export function placement(out: Float64Array, coords: Vec3, rotDegrees: Vec3, scale = 1): Float64Array {
  const m = mat4.identity(out) as Float64Array;
  if (scale !== 1) mat4.scale(m, m, [scale, scale, scale]);
  mat4.translate(m, m, coords as [number, number, number]);
  mat4.rotateX(m, m, rotDegrees[0] * DEGREES);
  mat4.rotateY(m, m, rotDegrees[1] * DEGREES);
  mat4.rotateZ(m, m, rotDegrees[2] * DEGREES);
  return m;
}

/** The rotation `itemPlacement` made last, and the upper three rows of its matrix. */
const lastRotation = { degrees: [NaN, NaN, NaN] as number[], rows: new Float64Array(16) };

/**
 * An item's `Translate(coords)·RotX·RotY·RotZ·Scale(scale)`: `placement(out, coords, rotDegrees)`
 * (the same numbers) cheaper for items turned as the one before (most are not turned at all):
 * translation from the identity writes only the last column, and the rotations only the others,
 * so the rotated rows are kept. The item's `scale` comes last, about its own origin; at 1 it is
 * not applied at all, so an unscaled item's matrix is the same bits as before the key existed.
 */
export function itemPlacement(out: Float64Array, coords: Vec3, rotDegrees: Vec3, scale: number): Float64Array {
  const last = lastRotation;
  if (!(Object.is(rotDegrees[0], last.degrees[0]) && Object.is(rotDegrees[1], last.degrees[1]) && Object.is(rotDegrees[2], last.degrees[2]))) {
    placement(last.rows, [0, 0, 0], rotDegrees);
    last.degrees = [rotDegrees[0], rotDegrees[1], rotDegrees[2]];
  }
  mat4.translate(out, mat4.identity(out), coords as [number, number, number]);
  for (let k = 0; k < 12; k++) out[k] = last.rows[k];
  if (scale !== 1) mat4.scale(out, out, [scale, scale, scale]);
  return out;
}

/** Scratch matrix of `invertInto`. */
const inverse = new Float64Array(16);

/** Copies 4×4 matrix `from` of `source` to matrix `to` of `target` (16 numbers each). */
export function copyMatrix(source: Float64Array, from: number, target: Float64Array, to: number): void {
  for (let k = 0; k < 16; k++) target[to * 16 + k] = source[from * 16 + k];
}

/** Writes the inverse of `m` as matrix `row` of `target`. */
export function invertInto(target: Float64Array, row: number, m: Float64Array): void {
  // Scale is never 0 (size_mul > 0) and rotations are orthonormal, so the inverse exists; were it
  // ever not to, the item keeps a zero matrix rather than its neighbour's.
  if (mat4.invert(inverse, m) === null) inverse.fill(0);
  copyMatrix(inverse, 0, target, row);
}
