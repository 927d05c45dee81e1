/**
 * The optics of the integrator as small pure functions, one definition each: the direction of a
 * refracted ray and its Fresnel reflectance (Snell's law, Schlick's approximation), and the spread
 * points of a soft light's disc. The JavaScript tracer calls them; the kernel
 * (`kernel/assembly/optics.ts`) mirrors them operation for operation.
 *
 * Numbers travel in a `Float64Array` record rather than as arguments: V8 boxes a double passed
 * to a call it does not inline, and per-ray code allocates nothing.
 */

import { GOLDEN_ANGLE } from './layout.ts';

/** Fields of the record `refract` reads and writes. */
export const enum RefractionField {
  /** In: the unit direction of the ray (3). */
  DX = 0,
  DY = 1,
  DZ = 2,
  /** In: the unit normal on the side the ray comes from, so that d·n ≤ 0 (3). */
  NX = 3,
  NY = 4,
  NZ = 5,
  /** In: the index of refraction of the medium the ray is in, and of the one beyond the surface. */
  N1 = 6,
  N2 = 7,
  /** Out: the refracted unit direction (3), when `refract` answers true. */
  TX = 8,
  TY = 9,
  TZ = 10,
  /** Out: the share of the light reflected, in [0, 1]; 1 under total internal reflection. */
  Reflectance = 11,
}
export const REFRACTION_FIELDS = 12;

/**
 * Bends the ray of `record` through the surface by Snell's law (n1·sin θi = n2·sin θt), writing the
 * refracted direction and Schlick's reflectance F = R0 + (1 − R0)(1 − cos θ)⁵, with
 * R0 = ((n1 − n2)/(n1 + n2))² and θ the angle on the less dense side (θt when leaving a denser
 * medium, so that F reaches 1 at the critical angle). Returns false under total internal
 * reflection (sin θt > 1), with F = 1 and no direction.
 */
export function refract(record: Float64Array): boolean {
  const dx = record[RefractionField.DX], dy = record[RefractionField.DY], dz = record[RefractionField.DZ];
  const nx = record[RefractionField.NX], ny = record[RefractionField.NY], nz = record[RefractionField.NZ];
  const n1 = record[RefractionField.N1], n2 = record[RefractionField.N2];
  const eta = n1 / n2;
  const cosIncident = -(dx * nx + dy * ny + dz * nz);
  const sinSquaredTransmitted = eta * eta * (1 - cosIncident * cosIncident);
  if (sinSquaredTransmitted > 1) {
    record[RefractionField.Reflectance] = 1;
    return false;
  }
  const cosTransmitted = Math.sqrt(1 - sinSquaredTransmitted);
  // t = η·d + (η·cos θi − cos θt)·n: the tangential part scaled by η, the normal part made unit.
  const along = eta * cosIncident - cosTransmitted;
  record[RefractionField.TX] = eta * dx + along * nx;
  record[RefractionField.TY] = eta * dy + along * ny;
  record[RefractionField.TZ] = eta * dz + along * nz;
  const ratio = (n1 - n2) / (n1 + n2);
  const r0 = ratio * ratio;
  const cosine = n1 <= n2 ? cosIncident : cosTransmitted;
  const m = 1 - cosine;
  record[RefractionField.Reflectance] = r0 + (1 - r0) * (m * m * m * m * m);
  return true;
}


/** Fields of the record `discPoint` reads and writes. */
export const enum DiscField {
  /** In: which point (0 … count − 1), of how many, and the pattern's turn in radians. */
  Index = 0,
  Count = 1,
  Rotation = 2,
  /** Out: the point in the unit disc (2). */
  U = 3,
  V = 4,
}
export const DISC_FIELDS = 5;

/**
 * Point `index` of `count` spread over the unit disc (a sunflower: radius √((k + ½)/count), turned
 * by the golden angle from one to the next), turned as a whole by `rotation`. Each point stands
 * for an equal area of the disc, so the share of points that see a light is its visible fraction,
 * and a different `rotation` per hit turns the pattern's banding into fine noise.
 */
export function discPoint(record: Float64Array): void {
  const index = record[DiscField.Index];
  const radius = Math.sqrt((index + 0.5) / record[DiscField.Count]);
  const angle = index * GOLDEN_ANGLE + record[DiscField.Rotation];
  record[DiscField.U] = radius * Math.cos(angle);
  record[DiscField.V] = radius * Math.sin(angle);
}
