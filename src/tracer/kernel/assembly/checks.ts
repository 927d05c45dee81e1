/**
 * The kernel's maths one call at a time, for the unit tests that hold it to the textbook: the
 * refracted direction and its reflectance, the spread points of a disc light, the Perlin noise,
 * where each sampling strategy places a sample's rays, and the sRGB transfer functions the kernel
 * compiles from the hosts' `colour-space.ts`, and the mesh walk's roundings of a ray's origin to
 * f32. Nothing here is on a tile's path.
 */

import * as optics from './optics';
import { discPoint, refract } from './optics';
import * as scene from './bound-scene';
import * as camera from './camera';
import { placeRay } from './camera';
import { f32Above, f32Below } from './meshes';
import { noise3 } from './surface';
import { linearToSrgb, srgbToLinear } from '../../colour-space';

/**
 * `refract` of unit ray d through unit normal n (on d's side) from index n1 into n2: writes the
 * refracted direction (3 numbers, or zeros under total internal reflection) and the reflectance
 * at `out`; returns whether light goes through.
 */
export function refractionOf(dx: f64, dy: f64, dz: f64, nx: f64, ny: f64, nz: f64, n1: f64, n2: f64, out: usize): bool {
  const transmits = refract(dx, dy, dz, nx, ny, nz, n1, n2);
  store<f64>(out, transmits ? optics.refractedX : 0);
  store<f64>(out, transmits ? optics.refractedY : 0, 8);
  store<f64>(out, transmits ? optics.refractedZ : 0, 16);
  store<f64>(out, optics.reflectance, 24);
  return transmits;
}

/** `discPoint`: point `index` of `count` of the unit disc turned by `rotation`, as u, v at `out`. */
export function discPointOf(index: f64, count: f64, rotation: f64, out: usize): void {
  discPoint(index, count, rotation);
  store<f64>(out, optics.discU);
  store<f64>(out, optics.discV, 8);
}

/** The improved Perlin noise at (x, y, z), over the lattice of the bound scene. */
export function noiseAt(x: f64, y: f64, z: f64): f64 {
  return noise3(x, y, z);
}

/**
 * `placeRay` with k = `grid` and the scene seed `seed` in place of the bound scene's: the buffer
 * position of ray `ray` of sample (x, y) under strategy `tag`, as x, y at `out`.
 */
export function placedRay(tag: i32, grid: i32, seed: i32, x: i32, y: i32, ray: i32, out: usize): void {
  const boundGrid = scene.samplingGrid, boundSeed = scene.seed;
  scene.samplingGrid = grid;
  scene.seed = seed;
  placeRay(tag, x, y, ray);
  scene.samplingGrid = boundGrid;
  scene.seed = boundSeed;
  store<f64>(out, camera.rayX);
  store<f64>(out, camera.rayY, 8);
}

/** `srgbToLinear` as the kernel compiles it: the linear value of an sRGB-encoded one. */
export function decodedSrgb(encoded: f64): f64 {
  return srgbToLinear(encoded);
}

/** `linearToSrgb` as the kernel compiles it: the sRGB encoding of a linear value. */
export function encodedSrgb(linear: f64): f64 {
  return linearToSrgb(linear);
}

/** `f32Below` of meshes.ts: an f32 at most x (x finite), the slab test's rounding of a ray's origin. */
export function slabBoundBelow(x: f64): f32 {
  return f32Below(x);
}

/** `f32Above` of meshes.ts: an f32 at least x (x finite or +∞). */
export function slabBoundAbove(x: f64): f32 {
  return f32Above(x);
}
