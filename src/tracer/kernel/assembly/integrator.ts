/**
 * The integrator: the colour along a world ray, from direct light (every light not in shadow, or
 * the visible share of a disc light), ambient light, and the bounces — straight on through a
 * partly transparent item or out of the partner portal, bent with a Fresnel reflection through a
 * refracting one, and the mirror ray.
 */

import { ItemField, LightField, MatrixField, MEDIUM_STACK_DEPTH, PORTAL_RIM_FALLOFF, ShapeTag, SOFT_SHADOW_SALT, SURFACE_OFFSET } from '../../layout';
import { mix32, unitOfHash } from './hash';
import * as optics from './optics';
import { discPoint, refract } from './optics';
import * as media from './media';
import { interfaceAt, mediumAt, setMediumAt } from './media';
import { meshWorldNormal } from './meshes';
import { ITEM_BYTES, LIGHT_BYTES, ambientB, ambientG, ambientR, f64At, items, lightCount, lights, maxBounces, rayTreeLimit, seed } from './bound-scene';
import * as search from './search';
import { findNearest, occluded } from './search';
import * as query from './query';
import { setRay } from './query';
import { outwardSign, worldNormal } from './shapes';
import * as surface from './surface';
import { surfaceColour } from './surface';

// @ts-ignore: decorator
@external('host', 'exp') declare function hostExp(x: f64): f64;


export let reflectedRays: f64 = 0;
/** Secondary rays in the tree of the camera ray being traced (the camera side resets it). */
export let treeRays: i32 = 0;
export let transmittedRays: f64 = 0;

// The colour of the last `trace`; intermediate colours are not clamped.
export let red: f64 = 0;
export let green: f64 = 0;
export let blue: f64 = 0;

/** The drawn item the last camera ray (depth 0) hit first, or −1: the image's item id of its sample. */
export let cameraItem: i32 = -1;

/** The buffer sample and random ray of the camera ray being traced (the camera side sets them). */
export let sampleX: i32 = 0;
export let sampleY: i32 = 0;
export let sampleRay: i32 = 0;
/** Refracting items (addresses) in the medium stack: the ones the current ray is inside. */
export let mediumCount: i32 = 0;

// The point `visibleShare` looks at the light from, and its answer. Globals rather than arguments
// and a result, as for `trace`: the `js` engine would box each double across the call.
let litX: f64 = 0;
let litY: f64 = 0;
let litZ: f64 = 0;
let visibleFraction: f64 = 0;

/**
 * The share of light `light` (a disc) that reaches (litX, litY, litZ), into `visibleFraction`:
 * `samples` shadow rays to spread points of the disc facing the point.
 */
function visibleShare(light: i32): void {
  const px = litX, py = litY, pz = litZ;
  const l = lights + <usize>light * LIGHT_BYTES;
  const cx = f64At(l, LightField.Position), cy = f64At(l, LightField.Position + 1), cz = f64At(l, LightField.Position + 2);
  let wx = cx - px, wy = cy - py, wz = cz - pz;
  const centreDistance = Math.sqrt(wx * wx + wy * wy + wz * wz);
  wx /= centreDistance; wy /= centreDistance; wz /= centreDistance;
  let ax: f64, ay: f64, az: f64;
  if (Math.abs(wx) < 0.9) {
    const length = Math.sqrt(wz * wz + wy * wy);
    ax = 0; ay = wz / length; az = -wy / length;
  } else {
    const length = Math.sqrt(wz * wz + wx * wx);
    ax = -wz / length; ay = 0; az = wx / length;
  }
  const bx = wy * az - wz * ay, by = wz * ax - wx * az, bz = wx * ay - wy * ax;
  const halfSize = f64At(l, LightField.Size) / 2;
  const samples = f64At(l, LightField.Samples);
  const hash = mix32(seed ^ mix32(sampleX + mix32(sampleY + mix32(sampleRay + mix32(light + mix32(treeRays ^ SOFT_SHADOW_SALT))))));
  const rotation = unitOfHash(hash) * (2 * Math.PI);
  let seen: f64 = 0;
  for (let k: f64 = 0; k < samples; k++) {
    discPoint(k, samples, rotation);
    const u = halfSize * optics.discU, v = halfSize * optics.discV;
    let tlx = cx + u * ax + v * bx - px, tly = cy + u * ay + v * by - py, tlz = cz + u * az + v * bz - pz;
    const distance = Math.sqrt(tlx * tlx + tly * tly + tlz * tlz);
    if (distance == 0) {
      seen++;
      continue;
    }
    tlx /= distance; tly /= distance; tlz /= distance;
    setRay(px + SURFACE_OFFSET * tlx, py + SURFACE_OFFSET * tly, pz + SURFACE_OFFSET * tlz, tlx, tly, tlz);
    query.limitT = distance - SURFACE_OFFSET;
    if (!occluded(light)) seen++;
  }
  visibleFraction = seen / samples;
}

/** The unit direction from the point `lightShare` lit last towards its light. */
let towardLightX: f64 = 0;
let towardLightY: f64 = 0;
let towardLightZ: f64 = 0;

/**
 * The share of light `light` that reaches world point (px, py, pz), as the shadow rays see it:
 * 1 or 0 for a point light, the visible fraction of a disc (`visibleShare`), and 0 for a light at
 * the point itself (it lights nothing there). Leaves the direction towards the light in
 * `towardLight*`.
 */
// @ts-ignore: decorator
@inline export function lightShare(light: i32, px: f64, py: f64, pz: f64): f64 {
  const l = lights + <usize>light * LIGHT_BYTES;
  let tlx = f64At(l, LightField.Position) - px;
  let tly = f64At(l, LightField.Position + 1) - py;
  let tlz = f64At(l, LightField.Position + 2) - pz;
  const lightDistance = Math.sqrt(tlx * tlx + tly * tly + tlz * tlz);
  if (lightDistance == 0) return 0;
  tlx /= lightDistance; tly /= lightDistance; tlz /= lightDistance;
  towardLightX = tlx; towardLightY = tly; towardLightZ = tlz;
  setRay(px + SURFACE_OFFSET * tlx, py + SURFACE_OFFSET * tly, pz + SURFACE_OFFSET * tlz, tlx, tly, tlz);
  query.limitT = lightDistance - SURFACE_OFFSET;
  if (f64At(l, LightField.Size) == 0) return occluded(light) ? 0 : 1;
  litX = px; litY = py; litZ = pz;
  visibleShare(light);
  return visibleFraction;
}

/**
 * Traces the world ray in `query.ray*` (set by `setRay`; its direction of unit length) at bounce
 * `depth`, into `red`, `green`, `blue`. The ray comes in globals, not arguments: the `js` engine
 * (wasm2js's JavaScript) would box each of its six doubles on every call (V8 inlines no
 * recursive function this large), heap numbers on every ray.
 */
export function trace(depth: i32): void {
  const ox = query.rayOX, oy = query.rayOY, oz = query.rayOZ, dx = query.rayDX, dy = query.rayDY, dz = query.rayDZ;
  const found = findNearest();
  if (depth == 0) cameraItem = found ? <i32>((search.hitItem - items) / ITEM_BYTES) : -1;
  if (!found) {
    red = 0;
    green = 0;
    blue = 0;
    return;
  }
  const at = search.hitItem;
  const t = search.hitT;
  const shape = <i32>f64At(at, ItemField.Shape);
  const lx = search.hitX, ly = search.hitY, lz = search.hitZ;
  const odx = search.hitObjectDX, ody = search.hitObjectDY, odz = search.hitObjectDZ;

  if (shape == ShapeTag.Mesh) meshWorldNormal(at, odx, ody, odz);
  else worldNormal(at, shape, lx, ly, lz, odz);
  const wnx = query.normalX, wny = query.normalY, wnz = query.normalZ;

  surface.setSurfaceAtKeptHit(lx, ly, lz);
  surfaceColour(at, shape);
  const cr = surface.surfaceR, cg = surface.surfaceG, cb = surface.surfaceB;
  let opacity = f64At(at, ItemField.Opacity) * surface.surfaceAlpha;

  // Where light is gathered from: the hit, or for a portal the exit point on its partner.
  let px = ox + t * dx, py = oy + t * dy, pz = oz + t * dz;
  let exitDX: f64 = 0, exitDY: f64 = 0, exitDZ: f64 = 0;
  if (shape == ShapeTag.Portal) {
    const partner = items + <usize>f64At(at, ItemField.PortalPartner) * ITEM_BYTES;
    const w = partner + (<usize>ItemField.WorldFromObject << 3);
    px = load<f64>(w, MatrixField.XX << 3) * lx + load<f64>(w, MatrixField.XY << 3) * ly + load<f64>(w, MatrixField.XZ << 3) * lz + load<f64>(w, MatrixField.XW << 3);
    py = load<f64>(w, MatrixField.YX << 3) * lx + load<f64>(w, MatrixField.YY << 3) * ly + load<f64>(w, MatrixField.YZ << 3) * lz + load<f64>(w, MatrixField.YW << 3);
    pz = load<f64>(w, MatrixField.ZX << 3) * lx + load<f64>(w, MatrixField.ZY << 3) * ly + load<f64>(w, MatrixField.ZZ << 3) * lz + load<f64>(w, MatrixField.ZW << 3);
    exitDX = load<f64>(w, MatrixField.XX << 3) * odx + load<f64>(w, MatrixField.XY << 3) * ody + load<f64>(w, MatrixField.XZ << 3) * odz;
    exitDY = load<f64>(w, MatrixField.YX << 3) * odx + load<f64>(w, MatrixField.YY << 3) * ody + load<f64>(w, MatrixField.YZ << 3) * odz;
    exitDZ = load<f64>(w, MatrixField.ZX << 3) * odx + load<f64>(w, MatrixField.ZY << 3) * ody + load<f64>(w, MatrixField.ZZ << 3) * odz;
    const exitLength = Math.sqrt(exitDX * exitDX + exitDY * exitDY + exitDZ * exitDZ);
    exitDX /= exitLength; exitDY /= exitLength; exitDZ /= exitLength;
    // The rim: opaque at the ellipse's edge, clear towards its middle.
    const inside = f64At(at, ItemField.RadiusSquared) - lx * lx - 2 * ly * ly;
    opacity = 1 - f64At(at, ItemField.Opacity) * (1 - hostExp(-inside / <f64>PORTAL_RIM_FALLOFF));
  }

  // Direct light: every light not in shadow.
  let r: f64, g: f64, b: f64;
  if (lightCount > 0) {
    r = 0; g = 0; b = 0;
    const intensity = f64At(at, ItemField.Intensity);
    const brightness = f64At(at, ItemField.Brightness);
    for (let i = 0; i < lightCount; i++) {
      const share = lightShare(i, px, py, pz);
      if (share == 0) continue;
      const l = lights + <usize>i * LIGHT_BYTES;
      const tlx = towardLightX, tly = towardLightY, tlz = towardLightZ;
      // A point light's share is 1, and x·1 is x: the same bits as leaving it out.
      const lambert = Math.abs(wnx * tlx + wny * tly + wnz * tlz) * intensity * share;
      r += lambert * (cr + brightness) * f64At(l, LightField.Color);
      g += lambert * (cg + brightness) * f64At(l, LightField.Color + 1);
      b += lambert * (cb + brightness) * f64At(l, LightField.Color + 2);
    }
  } else {
    r = cr; g = cg; b = cb;
  }
  r += cr * ambientR;
  g += cg * ambientG;
  b += cb * ambientB;

  if (depth < maxBounces) {
    const refractIndex = f64At(at, ItemField.RefractIndex);
    if (opacity < 1 && refractIndex > 0) {
      // Bent through the surface, with a Fresnel share reflected.
      const flip = outwardSign(shape, odz);
      const onx = flip * wnx, ony = flip * wny, onz = flip * wnz;
      const entering = dx * onx + dy * ony + dz * onz < 0;
      const fnx = entering ? onx : -onx, fny = entering ? ony : -ony, fnz = entering ? onz : -onz;
      // The medium stack: the refracting items the ray is inside, innermost last.
      const count = mediumCount;
      interfaceAt(at, refractIndex, entering, count);
      const position = media.stackPosition;
      const n1 = media.indexHere;
      const n2 = media.indexBeyond;
      const transmits = refract(dx, dy, dz, fnx, fny, fnz, n1, n2);
      const fresnel = optics.reflectance;
      let throughR: f64 = 0, throughG: f64 = 0, throughB: f64 = 0;
      let traced = false;
      if (transmits && treeRays < rayTreeLimit) {
        treeRays++;
        transmittedRays++;
        const tx = optics.refractedX, ty = optics.refractedY, tz = optics.refractedZ;
        const removed: usize = position >= 0 ? mediumAt(position) : 0;
        if (entering) {
          if (count < MEDIUM_STACK_DEPTH) setMediumAt(count, at);
          mediumCount = count < MEDIUM_STACK_DEPTH ? count + 1 : count;
        } else if (position >= 0) {
          for (let k = position; k < count - 1; k++) setMediumAt(k, mediumAt(k + 1));
          mediumCount = count - 1;
        }
        setRay(px - SURFACE_OFFSET * fnx, py - SURFACE_OFFSET * fny, pz - SURFACE_OFFSET * fnz, tx, ty, tz);
        trace(depth + 1);
        if (!entering && position >= 0) {
          for (let k = count - 1; k > position; k--) setMediumAt(k, mediumAt(k - 1));
          setMediumAt(position, removed);
        }
        mediumCount = count;
        throughR = red; throughG = green; throughB = blue;
        traced = true;
      }
      if (fresnel > 0 && treeRays < rayTreeLimit) {
        treeRays++;
        reflectedRays++;
        const along = 2 * (dx * fnx + dy * fny + dz * fnz);
        setRay(
          px + SURFACE_OFFSET * fnx, py + SURFACE_OFFSET * fny, pz + SURFACE_OFFSET * fnz,
          dx - along * fnx, dy - along * fny, dz - along * fnz,
        );
        trace(depth + 1);
        if (traced) {
          throughR += (red - throughR) * fresnel;
          throughG += (green - throughG) * fresnel;
          throughB += (blue - throughB) * fresnel;
        } else {
          throughR = red; throughG = green; throughB = blue;
        }
        traced = true;
      }
      if (traced) {
        const share = 1 - opacity;
        r += (throughR - r) * share;
        g += (throughG - g) * share;
        b += (throughB - b) * share;
      }
    } else if (opacity < 1 && treeRays < rayTreeLimit) {
      treeRays++;
      transmittedRays++;
      // Straight on through the item, or out of the partner portal.
      const tx = shape == ShapeTag.Portal ? exitDX : dx;
      const ty = shape == ShapeTag.Portal ? exitDY : dy;
      const tz = shape == ShapeTag.Portal ? exitDZ : dz;
      setRay(px + SURFACE_OFFSET * tx, py + SURFACE_OFFSET * ty, pz + SURFACE_OFFSET * tz, tx, ty, tz);
      trace(depth + 1);
      const share = 1 - opacity;
      r += (red - r) * share;
      g += (green - g) * share;
      b += (blue - b) * share;
    }
    const reflect = f64At(at, ItemField.Reflect);
    if (reflect > 0 && treeRays < rayTreeLimit) {
      treeRays++;
      reflectedRays++;
      const hx = ox + t * dx, hy = oy + t * dy, hz = oz + t * dz;
      const along = 2 * (dx * wnx + dy * wny + dz * wnz);
      setRay(
        hx + SURFACE_OFFSET * wnx, hy + SURFACE_OFFSET * wny, hz + SURFACE_OFFSET * wnz,
        dx - along * wnx, dy - along * wny, dz - along * wnz,
      );
      trace(depth + 1);
      r += (red - r) * reflect;
      g += (green - g) * reflect;
      b += (blue - b) * reflect;
    }
  }
  red = r;
  green = g;
  blue = b;
}
