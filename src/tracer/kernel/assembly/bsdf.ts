/**
 * The path integrator's scattering functions beyond the diffuse one (whose cosine sampling is in
 * `warps.ts`): the glossy reflection of GGX microfacets, untinted (a Fresnel of 1, as the 2012
 * mirror is), sampled by its visible normals, and the exact Fresnel reflectance of a smooth
 * dielectric. Directions are in the shading frame, the normal along +z; results come back in
 * globals.
 */

// @ts-ignore: decorator
@external('host', 'sin') declare function hostSin(x: f64): f64;
// @ts-ignore: decorator
@external('host', 'cos') declare function hostCos(x: f64): f64;

/**
 * Smith's Λ for GGX of roughness α in a direction whose cosine to the normal is `cosine`:
 * (−1 + √(1 + α² tan² θ)) / 2 (Heitz, "Understanding the Masking-Shadowing Function", 2014).
 */
// @ts-ignore: decorator
@inline function smithLambda(cosine: f64, alphaSquared: f64): f64 {
  const cosSquared = cosine * cosine;
  const tanSquared = (1 - cosSquared) / cosSquared;
  return (Math.sqrt(1 + alphaSquared * tanSquared) - 1) / 2;
}

/** The GGX distribution of normals D(h) for a half vector whose cosine to the normal is `cosine`. */
// @ts-ignore: decorator
@inline function ggxDistribution(cosine: f64, alphaSquared: f64): f64 {
  const t = cosine * cosine * (alphaSquared - 1) + 1;
  return alphaSquared / (Math.PI * t * t);
}

// The sampled direction of the last `sampleGgx` (shading frame), and its weight f·cos/pdf.
export let sampledX: f64 = 0;
export let sampledY: f64 = 0;
export let sampledZ: f64 = 0;
export let ggxWeight: f64 = 0;
/** The density per solid angle of the last `sampleGgx`'s or `evaluateGgx`'s direction. */
export let ggxPdf: f64 = 0;
/** f·cos of the last `evaluateGgx`. */
export let ggxValue: f64 = 0;

/**
 * Samples the reflection of GGX of roughness `alpha` towards the viewer at (ox, oy, oz) (unit,
 * oz > 0) from (u1, u2): a normal of those the viewer sees, by Heitz's method ("Sampling the GGX
 * Distribution of Visible Normals", JCGT 2018), and the viewer's direction mirrored in it, into
 * `sampled*`, with its weight G2/G1 (0 below the surface) and density D·G1/(4·oz).
 */
// @ts-ignore: decorator
@inline export function sampleGgx(ox: f64, oy: f64, oz: f64, alpha: f64, u1: f64, u2: f64): void {
  // The view direction in the hemisphere configuration (roughness 1).
  let vx = alpha * ox, vy = alpha * oy, vz = oz;
  const vLength = Math.sqrt(vx * vx + vy * vy + vz * vz);
  vx /= vLength; vy /= vLength; vz /= vLength;
  // An orthonormal basis about it.
  const lengthSquared = vx * vx + vy * vy;
  let t1x: f64 = 1, t1y: f64 = 0;
  if (lengthSquared > 0) {
    const inverse = 1 / Math.sqrt(lengthSquared);
    t1x = -vy * inverse;
    t1y = vx * inverse;
  }
  const t2x = -vz * t1y, t2y = vz * t1x, t2z = vx * t1y - vy * t1x;
  // A point of the projected area: a disc, its far half squeezed by the view's tilt.
  const radius = Math.sqrt(u1);
  const phi = 2 * Math.PI * u2;
  const p1 = radius * hostCos(phi);
  let p2 = radius * hostSin(phi);
  const s = (1 + vz) / 2;
  p2 = (1 - s) * Math.sqrt(1 - p1 * p1) + s * p2;
  // Lifted onto the hemisphere, then back to roughness α.
  const lift = Math.sqrt(max<f64>(0, 1 - p1 * p1 - p2 * p2));
  let hx = alpha * (p1 * t1x + p2 * t2x + lift * vx);
  let hy = alpha * (p1 * t1y + p2 * t2y + lift * vy);
  let hz = max<f64>(0, p2 * t2z + lift * vz);
  const hLength = Math.sqrt(hx * hx + hy * hy + hz * hz);
  hx /= hLength; hy /= hLength; hz /= hLength;
  const along = 2 * (ox * hx + oy * hy + oz * hz);
  sampledX = along * hx - ox;
  sampledY = along * hy - oy;
  sampledZ = along * hz - oz;
  const alphaSquared = alpha * alpha;
  if (!(sampledZ > 0)) {
    ggxWeight = 0;
    ggxPdf = 0;
    return;
  }
  const lambdaOut = smithLambda(oz, alphaSquared);
  const lambdaIn = smithLambda(sampledZ, alphaSquared);
  // Height-correlated G2 over G1 of the view.
  ggxWeight = (1 + lambdaOut) / (1 + lambdaOut + lambdaIn);
  ggxPdf = ggxDistribution(hz, alphaSquared) / ((1 + lambdaOut) * 4 * oz);
}

/**
 * f·cos of GGX of roughness `alpha` from (ix, iy, iz) towards the viewer at (ox, oy, oz) (both
 * unit, oz > 0), into `ggxValue`: D·G2/(4·oz), with G2 height-correlated; and the density with
 * which `sampleGgx` picks that direction into `ggxPdf`.
 */
// @ts-ignore: decorator
@inline export function evaluateGgx(ox: f64, oy: f64, oz: f64, ix: f64, iy: f64, iz: f64, alpha: f64): void {
  if (!(iz > 0)) {
    ggxValue = 0;
    ggxPdf = 0;
    return;
  }
  let hx = ox + ix, hy = oy + iy, hz = oz + iz;
  const hLength = Math.sqrt(hx * hx + hy * hy + hz * hz);
  hz /= hLength;
  const alphaSquared = alpha * alpha;
  const d = ggxDistribution(hz, alphaSquared);
  const lambdaOut = smithLambda(oz, alphaSquared);
  const lambdaIn = smithLambda(iz, alphaSquared);
  ggxValue = d / ((1 + lambdaOut + lambdaIn) * 4 * oz);
  ggxPdf = d / ((1 + lambdaOut) * 4 * oz);
}

/**
 * The exact Fresnel reflectance of unpolarised light at a smooth interface from index n1 into n2,
 * for cosines `cosIncident` and `cosTransmitted` to the normal: the mean of the s and p
 * reflectances.
 */
// @ts-ignore: decorator
@inline export function dielectricReflectance(cosIncident: f64, cosTransmitted: f64, n1: f64, n2: f64): f64 {
  const s = (n1 * cosIncident - n2 * cosTransmitted) / (n1 * cosIncident + n2 * cosTransmitted);
  const p = (n2 * cosIncident - n1 * cosTransmitted) / (n2 * cosIncident + n1 * cosTransmitted);
  return (s * s + p * p) / 2;
}
