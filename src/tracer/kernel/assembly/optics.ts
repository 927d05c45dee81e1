/**
 * The optics of the integrator:
 * the refracted direction with its Schlick reflectance, and the spread points of a soft light's
 * disc. Results come back in globals.
 */

import { GOLDEN_ANGLE } from '../../layout';

// @ts-ignore: decorator
@external('host', 'sin') declare function hostSin(x: f64): f64;
// @ts-ignore: decorator
@external('host', 'cos') declare function hostCos(x: f64): f64;


// The refracted unit direction of the last `refract` that answered true, and its reflectance.
export let refractedX: f64 = 0;
export let refractedY: f64 = 0;
export let refractedZ: f64 = 0;
export let reflectance: f64 = 0;

/**
 * Bends the unit ray d through a surface of unit normal n (on the side d comes from) from index
 * n1 into n2; false under total internal reflection (reflectance 1).
 */
// @ts-ignore: decorator
@inline export function refract(dx: f64, dy: f64, dz: f64, nx: f64, ny: f64, nz: f64, n1: f64, n2: f64): bool {
  const eta = n1 / n2;
  const cosIncident = -(dx * nx + dy * ny + dz * nz);
  const sinSquaredTransmitted = eta * eta * (1 - cosIncident * cosIncident);
  if (sinSquaredTransmitted > 1) {
    reflectance = 1;
    return false;
  }
  const cosTransmitted = Math.sqrt(1 - sinSquaredTransmitted);
  const along = eta * cosIncident - cosTransmitted;
  refractedX = eta * dx + along * nx;
  refractedY = eta * dy + along * ny;
  refractedZ = eta * dz + along * nz;
  const ratio = (n1 - n2) / (n1 + n2);
  const r0 = ratio * ratio;
  const cosine = n1 <= n2 ? cosIncident : cosTransmitted;
  const m = 1 - cosine;
  reflectance = r0 + (1 - r0) * (m * m * m * m * m);
  return true;
}

// The point of the unit disc the last `discPoint` gave.
export let discU: f64 = 0;
export let discV: f64 = 0;

/** Point `index` of `count` of the sunflower over the unit disc, turned by `rotation`. */
// @ts-ignore: decorator
@inline export function discPoint(index: f64, count: f64, rotation: f64): void {
  const radius = Math.sqrt((index + 0.5) / count);
  const angle = index * GOLDEN_ANGLE + rotation;
  discU = radius * hostCos(angle);
  discV = radius * hostSin(angle);
}
