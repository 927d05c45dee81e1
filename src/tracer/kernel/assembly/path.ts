/**
 * The path integrator: unidirectional path tracing of one camera sample's radiance, with
 * next-event estimation at every vertex whose lobe is not a delta (`emitters.ts` picks the light),
 * multiple importance sampling (the power heuristic) between it and the bounce for emitters a
 * bounce can hit, Russian roulette after `ROULETTE_AFTER` scattering events and the uniform sky
 * for paths that escape.
 *
 * Each vertex chooses one lobe at random by its share, the shares being those by which the
 * Whitted integator (`integrator.ts`) mixes its colours — there the colour is
 * reflect·mirror + (1 − reflect)·(opacity·local + (1 − opacity)·through) — so
 *   mirror or glossy (`reflect`):                     reflect
 *   diffuse (the albedo):                              (1 − reflect)·opacity
 *   transmitted (`opacity` < 1):                       (1 − reflect)·(1 − opacity)
 * where opacity is the item's times its texel's alpha, and the transmitted share is a smooth
 * dielectric with `refract_index` (exact Fresnel reflectance, total internal reflection, the
 * medium stack's indices) and without it passes straight through, which is no scattering event
 * (a path passes through at most `PASS_THROUGH_LIMIT` such). A lobe chosen with its share as the
 * probability has weight 1 besides its own: the albedo, G2/G1 for GGX, 1 for the mirror and the
 * dielectric (times (n1/n2)² through it, the radiance's change of solid angle).
 *
 * Every random number comes from `path-sampler.ts` by dimension: the pixel position (0, 1), the
 * lens (2, 3), then `DIMENSIONS_PER_VERTEX` per vertex. Portals are flat items here (no rim, no
 * passage); the ambient light and `brightness` are not read.
 */

import { IntegratorTag, ItemField, MEDIUM_STACK_DEPTH, SURFACE_OFFSET, ShapeTag } from '../../layout';
import { dielectricReflectance, evaluateGgx, ggxPdf, ggxValue, ggxWeight, sampleGgx, sampledX, sampledY, sampledZ } from './bsdf';
import * as scene from './bound-scene';
import { ITEM_BYTES, f64At, items, pathBounces, skyB, skyG, skyR } from './bound-scene';
import * as emitters from './emitters';
import { emitterOf, emitterPdf, emits, hasLights, sampleLight } from './emitters';
import * as integrator from './integrator';
import * as media from './media';
import { interfaceAt, mediumAt, setMediumAt } from './media';
import { meshWorldNormal } from './meshes';
import * as optics from './optics';
import { refract } from './optics';
import { dimension } from './path-sampler';
import * as query from './query';
import { setRay } from './query';
import * as search from './search';
import { findNearest, occluded } from './search';
import { outwardSign, worldNormal } from './shapes';
import * as surface from './surface';
import { surfaceAlbedo } from './surface';
import * as warps from './warps';
import { bitangentX, bitangentY, bitangentZ, cosineHemisphere, frameAbout, tangentX, tangentY, tangentZ } from './warps';

/** The most items a path passes straight through, which are no scattering event: a bound on its length. */
const PASS_THROUGH_LIMIT = 64;
/** Scattering events after which Russian roulette may end a path. */
const ROULETTE_AFTER = 3;
/** Russian roulette's highest survival probability, so that even paths in a white box end. */
const ROULETTE_SURVIVAL_LIMIT: f64 = 0.95;

/** The sample's dimensions: the pixel position is 0 and 1 (`startSample`), the lens's point these two. */
export const LENS_DIMENSION = 2;
/** The first dimension of the path's first vertex; each vertex has `DIMENSIONS_PER_VERTEX` from its first. */
const FIRST_VERTEX_DIMENSION = 4;
const DIMENSIONS_PER_VERTEX = 8;
/** A vertex's dimensions, from its first. */
const enum VertexDimension {
  /** Which lobe scatters. */
  Lobe = 0,
  /** Which light `sampleLight` takes and its point (3). */
  Light = 1,
  /** The bounce's direction (2). */
  Direction = 4,
  /** Whether Russian roulette ends the path. */
  Roulette = 6,
  /** A dielectric's choice between reflection and transmission. */
  Fresnel = 7,
}

const enum Lobe {
  Diffuse = 0,
  /** Perfect reflection (roughness 0). */
  Mirror = 1,
  /** GGX reflection. */
  Glossy = 2,
  /** A smooth dielectric's reflection or refraction. */
  Dielectric = 3,
  /** Straight on, unchanged. */
  PassThrough = 4,
}

/** The radiance of the last `tracePath`, linear. */
export let red: f64 = 0;
export let green: f64 = 0;
export let blue: f64 = 0;
/** The drawn item the last path's camera ray hit first, or −1. */
export let cameraItem: i32 = -1;

/** Whether some item may let light through (`opacity` below 1, or a texture's alpha): shadow rays must then look at what they cross. */
let seeThrough = false;

/** Reads the scene's facts the paths need, after `bindPath`. */
export function bindPaths(): void {
  seeThrough = false;
  if (scene.integrator != IntegratorTag.Path) return;
  for (let i = 0; i < scene.itemCount; i++) {
    const at = items + <usize>i * ITEM_BYTES;
    if (f64At(at, ItemField.Opacity) < 1 || f64At(at, ItemField.Texture) >= 0) seeThrough = true;
  }
}

/** The fraction of light that crosses the shadow ray set up last (`visibility`). */
let transmittance: f64 = 0;

/**
 * How much of the light crosses the ray in `query.ray*` up to `query.limitT`, into
 * `transmittance`: with no see-through item in the scene, all or nothing (`occluded`, towards the
 * blocker slot `slot`); otherwise the ray is followed hit by hit, each item that passes light
 * straight on letting through its transmitted share, anything else (refracting items too: light
 * bent by them comes by bounces only) stopping it.
 */
function visibility(slot: i32): void {
  if (!seeThrough) {
    transmittance = occluded(slot) ? 0 : 1;
    return;
  }
  search.shadowRays++;
  let share: f64 = 1;
  let ox = query.rayOX, oy = query.rayOY, oz = query.rayOZ;
  const dx = query.rayDX, dy = query.rayDY, dz = query.rayDZ;
  let remaining = query.limitT;
  for (let crossed = 0; crossed <= PASS_THROUGH_LIMIT; crossed++) {
    setRay(ox, oy, oz, dx, dy, dz);
    if (!findNearest() || search.hitT >= remaining) {
      transmittance = share;
      return;
    }
    const at = search.hitItem;
    if (f64At(at, ItemField.RefractIndex) > 0) break;
    let opacity = f64At(at, ItemField.Opacity);
    if (f64At(at, ItemField.Texture) >= 0) {
      surface.setSurfaceAtKeptHit(search.hitX, search.hitY, search.hitZ);
      surfaceAlbedo(at, <i32>f64At(at, ItemField.Shape));
      opacity *= surface.surfaceAlpha;
    }
    share *= (1 - f64At(at, ItemField.Reflect)) * (1 - opacity);
    if (!(share > 0)) break;
    const t = search.hitT + SURFACE_OFFSET;
    ox += t * dx; oy += t * dy; oz += t * dz;
    remaining -= t;
  }
  transmittance = 0;
}

/** Refracting items on the medium stack of the path being traced. */
let mediumCount: i32 = 0;

/** The power heuristic's weight of a strategy of density `chosen` against one of density `other`. */
// @ts-ignore: decorator
@inline function powerHeuristic(chosen: f64, other: f64): f64 {
  const a = chosen * chosen;
  return a / (a + other * other);
}

/**
 * Traces the path of the camera ray in `query.ray*` (set by `setRay`) into `red`, `green`,
 * `blue` and `cameraItem`, with the random numbers of the sample `startSample` set.
 */
export function tracePath(): void {
  let r: f64 = 0, g: f64 = 0, b: f64 = 0;
  let throughR: f64 = 1, throughG: f64 = 1, throughB: f64 = 1;
  let scatterings = 0;
  let passThroughs = 0;
  let vertex = 0;
  // The last scattering's lobe was a delta (or there was none: the camera), and else the density of its direction.
  let specular = true;
  let bounceDensity: f64 = 0;
  mediumCount = 0;
  while (true) {
    const ox = query.rayOX, oy = query.rayOY, oz = query.rayOZ, dx = query.rayDX, dy = query.rayDY, dz = query.rayDZ;
    const found = findNearest();
    if (vertex == 0 && passThroughs == 0) cameraItem = found ? <i32>((search.hitItem - items) / ITEM_BYTES) : -1;
    if (!found) {
      r += throughR * skyR;
      g += throughG * skyG;
      b += throughB * skyB;
      break;
    }
    const at = search.hitItem;
    const t = search.hitT;
    const shape = <i32>f64At(at, ItemField.Shape);
    const lx = search.hitX, ly = search.hitY, lz = search.hitZ;
    const odz = search.hitObjectDZ;
    if (shape == ShapeTag.Mesh) meshWorldNormal(at, search.hitObjectDX, search.hitObjectDY, odz);
    else worldNormal(at, shape, lx, ly, lz, odz);
    const flip = outwardSign(shape, odz);
    const onx = flip * query.normalX, ony = flip * query.normalY, onz = flip * query.normalZ;
    // On the outward side (where emission goes, and refraction enters); the normal facing the ray.
    const front = dx * onx + dy * ony + dz * onz < 0;
    const fnx = front ? onx : -onx, fny = front ? ony : -ony, fnz = front ? onz : -onz;
    const px = ox + t * dx, py = oy + t * dy, pz = oz + t * dz;

    if (front && emits(at)) {
      let weight: f64 = 1;
      if (!specular) {
        const emitter = emitterOf(at);
        if (emitter >= 0) {
          emitters.hitX = px; emitters.hitY = py; emitters.hitZ = pz;
          emitters.hitTriangle = query.keptTriangle;
          emitterPdf(emitter);
          weight = powerHeuristic(bounceDensity, emitters.emitterDensity);
        }
      }
      r += throughR * f64At(at, ItemField.Emission) * weight;
      g += throughG * f64At(at, ItemField.Emission + 1) * weight;
      b += throughB * f64At(at, ItemField.Emission + 2) * weight;
    }

    // The lobe, by the shares of the Whitted integrator's mix (see the top of this file).
    const first = FIRST_VERTEX_DIMENSION + vertex * DIMENSIONS_PER_VERTEX;
    vertex++;
    surface.setSurfaceAtKeptHit(lx, ly, lz);
    surfaceAlbedo(at, shape);
    const albedoR = surface.surfaceR, albedoG = surface.surfaceG, albedoB = surface.surfaceB;
    const reflect = f64At(at, ItemField.Reflect);
    const opacity = f64At(at, ItemField.Opacity) * surface.surfaceAlpha;
    const choice = dimension(first + VertexDimension.Lobe);
    const alpha = f64At(at, ItemField.Roughness);
    let lobe: i32;
    if (choice < reflect) lobe = alpha > 0 ? Lobe.Glossy : Lobe.Mirror;
    else if (choice < reflect + (1 - reflect) * opacity) lobe = Lobe.Diffuse;
    else lobe = f64At(at, ItemField.RefractIndex) > 0 ? Lobe.Dielectric : Lobe.PassThrough;

    if (lobe == Lobe.PassThrough) {
      if (++passThroughs > PASS_THROUGH_LIMIT) break;
      integrator.transmittedRays++;
      setRay(px + SURFACE_OFFSET * dx, py + SURFACE_OFFSET * dy, pz + SURFACE_OFFSET * dz, dx, dy, dz);
      continue;
    }
    if (scatterings >= pathBounces) break;
    if (scatterings >= ROULETTE_AFTER) {
      const survival = min<f64>(max<f64>(throughR, max<f64>(throughG, throughB)), ROULETTE_SURVIVAL_LIMIT);
      if (dimension(first + VertexDimension.Roulette) >= survival) break;
      throughR /= survival; throughG /= survival; throughB /= survival;
    }
    scatterings++;

    // The next ray's direction.
    let nx: f64 = 0, ny: f64 = 0, nz: f64 = 0;
    if (lobe == Lobe.Diffuse || lobe == Lobe.Glossy) {
      frameAbout(fnx, fny, fnz);
      const tx = tangentX, ty = tangentY, tz = tangentZ, bx = bitangentX, by = bitangentY, bz = bitangentZ;
      // The viewer in the shading frame (+z the facing normal).
      const vx = -(dx * tx + dy * ty + dz * tz), vy = -(dx * bx + dy * by + dz * bz), vz = -(dx * fnx + dy * fny + dz * fnz);
      emitters.litX = px; emitters.litY = py; emitters.litZ = pz;
      // Next-event estimation: one light, its scattering here within the bounces (counted above).
      if (hasLights() && sampleLight(first + VertexDimension.Light)) {
        const wx = emitters.towardX, wy = emitters.towardY, wz = emitters.towardZ;
        const cosine = wx * fnx + wy * fny + wz * fnz;
        if (cosine > 0) {
          let value: f64, density: f64;
          if (lobe == Lobe.Diffuse) {
            value = cosine / Math.PI;
            density = value;
          } else {
            evaluateGgx(vx, vy, vz, wx * tx + wy * ty + wz * tz, wx * bx + wy * by + wz * bz, cosine, alpha);
            value = ggxValue;
            density = ggxPdf;
          }
          if (value > 0) {
            const lightDensity = emitters.lightPdf;
            const distance = emitters.lightDistance;
            setRay(px + SURFACE_OFFSET * wx, py + SURFACE_OFFSET * wy, pz + SURFACE_OFFSET * wz, wx, wy, wz);
            query.limitT = distance - 2 * SURFACE_OFFSET;
            visibility(emitters.blockerSlot);
            if (transmittance > 0) {
              const weight = (lightDensity > 0 ? powerHeuristic(lightDensity, density) : 1) * value * transmittance;
              const arrivingR = emitters.arrivingR, arrivingG = emitters.arrivingG, arrivingB = emitters.arrivingB;
              if (lobe == Lobe.Diffuse) {
                r += throughR * albedoR * arrivingR * weight;
                g += throughG * albedoG * arrivingG * weight;
                b += throughB * albedoB * arrivingB * weight;
              } else {
                r += throughR * arrivingR * weight;
                g += throughG * arrivingG * weight;
                b += throughB * arrivingB * weight;
              }
            }
          }
        }
      }
      // The bounce.
      const u1 = dimension(first + VertexDimension.Direction), u2 = dimension(first + VertexDimension.Direction + 1);
      let sx: f64, sy: f64, sz: f64;
      if (lobe == Lobe.Diffuse) {
        cosineHemisphere(u1, u2);
        sx = warps.warpX; sy = warps.warpY; sz = warps.warpZ;
        throughR *= albedoR; throughG *= albedoG; throughB *= albedoB;
        bounceDensity = sz / Math.PI;
      } else {
        sampleGgx(vx, vy, vz, alpha, u1, u2);
        if (!(ggxWeight > 0)) break;
        sx = sampledX; sy = sampledY; sz = sampledZ;
        throughR *= ggxWeight; throughG *= ggxWeight; throughB *= ggxWeight;
        bounceDensity = ggxPdf;
      }
      if (!(bounceDensity > 0)) break;
      nx = sx * tx + sy * bx + sz * fnx;
      ny = sx * ty + sy * by + sz * fny;
      nz = sx * tz + sy * bz + sz * fnz;
      specular = false;
      integrator.reflectedRays++;
    } else if (lobe == Lobe.Mirror) {
      const along = 2 * (dx * fnx + dy * fny + dz * fnz);
      nx = dx - along * fnx; ny = dy - along * fny; nz = dz - along * fnz;
      specular = true;
      integrator.reflectedRays++;
    } else {
      // A smooth dielectric: reflected with the Fresnel reflectance's probability, else refracted.
      const refractIndex = f64At(at, ItemField.RefractIndex);
      const count = mediumCount;
      interfaceAt(at, refractIndex, front, count);
      const n1 = media.indexHere, n2 = media.indexBeyond;
      const transmits = refract(dx, dy, dz, fnx, fny, fnz, n1, n2);
      let reflectance: f64 = 1;
      if (transmits) {
        const cosIncident = -(dx * fnx + dy * fny + dz * fnz);
        const cosTransmitted = -(optics.refractedX * fnx + optics.refractedY * fny + optics.refractedZ * fnz);
        reflectance = dielectricReflectance(cosIncident, cosTransmitted, n1, n2);
      }
      if (dimension(first + VertexDimension.Fresnel) < reflectance) {
        const along = 2 * (dx * fnx + dy * fny + dz * fnz);
        nx = dx - along * fnx; ny = dy - along * fny; nz = dz - along * fnz;
        integrator.reflectedRays++;
      } else {
        nx = optics.refractedX; ny = optics.refractedY; nz = optics.refractedZ;
        const squeeze = (n1 / n2) * (n1 / n2);
        throughR *= squeeze; throughG *= squeeze; throughB *= squeeze;
        const position = media.stackPosition;
        if (front) {
          if (count < MEDIUM_STACK_DEPTH) {
            setMediumAt(count, at);
            mediumCount = count + 1;
          }
        } else if (position >= 0) {
          for (let k = position; k < count - 1; k++) setMediumAt(k, mediumAt(k + 1));
          mediumCount = count - 1;
        }
        integrator.transmittedRays++;
      }
      specular = true;
    }
    setRay(px + SURFACE_OFFSET * nx, py + SURFACE_OFFSET * ny, pz + SURFACE_OFFSET * nz, nx, ny, nz);
  }
  red = r;
  green = g;
  blue = b;
}
