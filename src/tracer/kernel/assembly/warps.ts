/**
 * The path integrator's warps of uniform numbers into directions and points, and the
 * orthonormal frame they are built in. Results come back in globals (`warp*`, `frame*`), as every
 * per-ray double here: the `js` engine would box a double returned or passed otherwise.
 */

// @ts-ignore: decorator
@external('host', 'sin') declare function hostSin(x: f64): f64;
// @ts-ignore: decorator
@external('host', 'cos') declare function hostCos(x: f64): f64;

/** The last warp's point or direction: a point of the unit disc (x, y), or a unit direction in the frame (x, y, z). */
export let warpX: f64 = 0;
export let warpY: f64 = 0;
export let warpZ: f64 = 0;

/** A uniform point of the unit disc from (u1, u2) into `warpX`, `warpY`: radius √u1, angle 2π·u2. */
// @ts-ignore: decorator
@inline export function uniformDisc(u1: f64, u2: f64): void {
  const radius = Math.sqrt(u1);
  const angle = 2 * Math.PI * u2;
  warpX = radius * hostCos(angle);
  warpY = radius * hostSin(angle);
}

/**
 * A cosine-distributed direction of the hemisphere about +z from (u1, u2) into `warp*`: a
 * uniform point of the disc lifted onto the hemisphere (Malley's method); its density is z/π.
 */
// @ts-ignore: decorator
@inline export function cosineHemisphere(u1: f64, u2: f64): void {
  uniformDisc(u1, u2);
  const z2 = 1 - warpX * warpX - warpY * warpY;
  warpZ = z2 > 0 ? Math.sqrt(z2) : 0;
}

/**
 * Two unit tangents (`tangent*`, `bitangent*`) that make a right-handed orthonormal frame with
 * the unit normal (nx, ny, nz), without a branch on its direction that could jump: Duff et al.,
 * "Building an Orthonormal Basis, Revisited" (JCGT 2017).
 */
export let tangentX: f64 = 0;
export let tangentY: f64 = 0;
export let tangentZ: f64 = 0;
export let bitangentX: f64 = 0;
export let bitangentY: f64 = 0;
export let bitangentZ: f64 = 0;

// @ts-ignore: decorator
@inline export function frameAbout(nx: f64, ny: f64, nz: f64): void {
  const sign: f64 = nz >= 0 ? 1 : -1;
  const a = -1 / (sign + nz);
  const b = nx * ny * a;
  tangentX = 1 + sign * nx * nx * a;
  tangentY = sign * b;
  tangentZ = -sign * nx;
  bitangentX = b;
  bitangentY = sign + ny * ny * a;
  bitangentZ = -ny;
}
