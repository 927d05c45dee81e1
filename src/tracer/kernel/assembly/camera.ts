/**
 * The camera: where ray `ray` of buffer sample (x, y) goes under each sampling strategy
 * (`placeRay`), and the world ray through a buffer position (`aimCamera`). The one definition of
 * both, for every traced sample and for picking (`probe.ts`). Buffer positions are in samples:
 * the sample at (x, y) covers [x, x + 1) × [y, y + 1). `Corner` puts its first ray on the integer
 * corner (x, y) and its `highdef n` random rays within half a sample of it, as the 2012 program
 * did; every other strategy places its rays inside the sample's square.
 */

import { Header, JITTER_SECOND_AXIS_SALT, SamplingTag } from '../../layout';
import { bufferHeight, bufferScale, bufferWidth, distscreen, f64At, focusDistance, header, lensRadius, samplingGrid, seed } from './bound-scene';
import { mix32, unitOfHash } from './hash';

/** Uniform offsets in [−0.5, 0.5), per axis, of random ray `ray` of sample (x, y). */
let jitterX: f64 = 0;
let jitterY: f64 = 0;
function jitter(x: i32, y: i32, ray: i32): void {
  const h = mix32(seed ^ mix32(x + mix32(y + mix32(ray))));
  jitterX = unitOfHash(mix32(h)) - 0.5;
  jitterY = unitOfHash(mix32(h ^ JITTER_SECOND_AXIS_SALT)) - 0.5;
}

/** The buffer position `placeRay` wrote last. */
export let rayX: f64 = 0;
export let rayY: f64 = 0;

/**
 * The buffer position of ray `ray` of sample (x, y) under strategy `tag`, into `rayX`, `rayY`:
 * (`Middle`: its centre; adaptive's first ray).
 */
// @ts-ignore: decorator
@inline export function placeRay(tag: i32, x: i32, y: i32, ray: i32): void {
  const grid = samplingGrid;
  if (tag == SamplingTag.Corner) {
    if (ray == 0) {
      rayX = <f64>x;
      rayY = <f64>y;
    } else {
      jitter(x, y, ray);
      rayX = <f64>x + jitterX;
      rayY = <f64>y + jitterY;
    }
  } else if (tag == SamplingTag.Grid) {
    const column = ray % grid;
    const row = (ray - column) / grid;
    rayX = <f64>x + (<f64>column + 0.5) / <f64>grid;
    rayY = <f64>y + (<f64>row + 0.5) / <f64>grid;
  } else if (tag == SamplingTag.Random) {
    jitter(x, y, ray);
    rayX = <f64>x + (jitterX + 0.5);
    rayY = <f64>y + (jitterY + 0.5);
  } else if (tag == SamplingTag.Jittered) {
    const column = ray % grid;
    const row = (ray - column) / grid;
    jitter(x, y, ray);
    rayX = <f64>x + (<f64>column + (jitterX + 0.5)) / <f64>grid;
    rayY = <f64>y + (<f64>row + (jitterY + 0.5)) / <f64>grid;
  } else {
    // Middle, and adaptive's first ray.
    rayX = <f64>x + 0.5;
    rayY = <f64>y + 0.5;
  }
}

/** Camera rays traced since the scene was bound, for the host's ray counts. */
export let cameraRays: f64 = 0;

// The eye: where every camera ray starts.
// @ts-ignore: decorator
@inline export function eyeX(): f64 { return f64At(header, Header.EyePosition); }
// @ts-ignore: decorator
@inline export function eyeY(): f64 { return f64At(header, Header.EyePosition + 1); }
// @ts-ignore: decorator
@inline export function eyeZ(): f64 { return f64At(header, Header.EyePosition + 2); }

// The unit direction of the camera ray `aimCamera` aimed last (it starts at the eye).
export let cameraDX: f64 = 0;
export let cameraDY: f64 = 0;
export let cameraDZ: f64 = 0;

/**
 * Aims the camera ray through buffer position (sx, sy) into `camera*`: the one definition of the
 * camera, for every traced sample and for picking. The eye looks along +x, +y is to the left of
 * the image and z is up; buffer position (x, y) counts from the top-left.
 */
// @ts-ignore: decorator
@inline export function aimCamera(sx: f64, sy: f64): void {
  const h = header;
  // Camera space: forward is +x at the screen's distance, the image's left is +y, up is +z.
  const cx = distscreen;
  const cy = (bufferWidth / 2 - sx) / bufferScale;
  const cz = (bufferHeight / 2 - sy) / bufferScale;
  const length = Math.sqrt(cx * cx + cy * cy + cz * cz);
  const e = Header.EyeRotation;
  cameraDX = (f64At(h, e) * cx + f64At(h, e + 1) * cy + f64At(h, e + 2) * cz) / length;
  cameraDY = (f64At(h, e + 3) * cx + f64At(h, e + 4) * cy + f64At(h, e + 5) * cz) / length;
  cameraDZ = (f64At(h, e + 6) * cx + f64At(h, e + 7) * cy + f64At(h, e + 8) * cz) / length;
}


// The origin of the camera ray `aimThinLens` aimed last (its direction is in `camera*`).
export let cameraOX: f64 = 0;
export let cameraOY: f64 = 0;
export let cameraOZ: f64 = 0;

/**
 * Aims a path sample's camera ray through buffer position (sx, sy) into `cameraO*` and
 * `camera*`, through the thin lens of the eye: from the point (lensU, lensV) of the unit disc,
 * scaled to the lens radius in the camera's y (left) and z (up), towards the point the pinhole ray
 * meets the plane of focus, perpendicular to the view axis at the focus distance. A pinhole
 * (radius 0) aims exactly as `aimCamera`, from the eye.
 */
// @ts-ignore: decorator
@inline export function aimThinLens(sx: f64, sy: f64, lensU: f64, lensV: f64): void {
  const h = header;
  const ex = eyeX(), ey = eyeY(), ez = eyeZ();
  if (lensRadius == 0) {
    aimCamera(sx, sy);
    cameraOX = ex; cameraOY = ey; cameraOZ = ez;
    return;
  }
  // The pinhole ray's camera-space direction, scaled so that its forward part is the focus distance.
  // A focus of 0 (never packed for a lens) would put every ray through one point: take the screen.
  const toFocus = (focusDistance > 0 ? focusDistance : distscreen) / distscreen;
  const ly = lensRadius * lensU, lz = lensRadius * lensV;
  const cx = distscreen * toFocus;
  const cy = ((bufferWidth / 2 - sx) / bufferScale) * toFocus - ly;
  const cz = ((bufferHeight / 2 - sy) / bufferScale) * toFocus - lz;
  const length = Math.sqrt(cx * cx + cy * cy + cz * cz);
  const e = Header.EyeRotation;
  cameraDX = (f64At(h, e) * cx + f64At(h, e + 1) * cy + f64At(h, e + 2) * cz) / length;
  cameraDY = (f64At(h, e + 3) * cx + f64At(h, e + 4) * cy + f64At(h, e + 5) * cz) / length;
  cameraDZ = (f64At(h, e + 6) * cx + f64At(h, e + 7) * cy + f64At(h, e + 8) * cz) / length;
  cameraOX = ex + f64At(h, e + 1) * ly + f64At(h, e + 2) * lz;
  cameraOY = ey + f64At(h, e + 4) * ly + f64At(h, e + 5) * lz;
  cameraOZ = ez + f64At(h, e + 7) * ly + f64At(h, e + 8) * lz;
}
