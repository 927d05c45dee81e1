/**
 * The tracing kernel's exports: bind a scene, trace a tile of a pass into 3 bytes and an item id per sample, read
 * the ray counts. One call per tile, so the engine's optimising tier sees hot code from the first
 * tiles on, and nothing crosses the host boundary per ray.
 *
 * Camera rays are made as `src/tracer/render-tile.ts` makes them (its comment states the camera's
 * convention), and the samples of a tile are visited in `forEachSample`'s order
 * (`src/tracer/passes.ts`): rows from the top, skipping those an earlier pass traced.
 */

import { Header } from '../../layout';
import { bufferHeight, bufferWidth, distscreen, f64At, header, randomRays, seed, supersample } from './scene';
import * as integrator from './integrator';
import { trace } from './integrator';
import * as search from './search';
import { mix32 } from './hash';

export { bind, headerFields, scratchBytes } from './scene';

let cameraRays: f64 = 0;

/** Uniform offsets in [−0.5, 0.5), per axis, of random ray `ray` of sample (x, y). */
let jitterX: f64 = 0;
let jitterY: f64 = 0;
function jitter(x: i32, y: i32, ray: i32): void {
  const h = mix32(seed ^ mix32(x + mix32(y + mix32(ray))));
  jitterX = <f64>(<u32>mix32(h)) / 4294967296 - 0.5;
  jitterY = <f64>(<u32>mix32(h ^ 0x5bd1e995)) / 4294967296 - 0.5;
}

// @ts-ignore: decorator
@inline function clampUnit(c: f64): f64 {
  return c < 0 ? 0 : c > 1 ? 1 : c;
}

/**
 * Traces buffer sample (x, y), the centre ray plus `highdef n` jittered ones, each clamped to
 * [0, 1] and averaged; writes 3 bytes, floor(255·c), at `out`, and the item the centre ray hit
 * first (−1 for none) as an i32 at `id`.
 */
function traceSample(x: i32, y: i32, out: usize, id: usize): void {
  const h = header;
  const halfWidth = bufferWidth / 2;
  const halfHeight = bufferHeight / 2;
  const u = supersample;
  const eyeX = f64At(h, Header.EyePosition), eyeY = f64At(h, Header.EyePosition + 1), eyeZ = f64At(h, Header.EyePosition + 2);
  let r: f64 = 0, g: f64 = 0, b: f64 = 0;
  for (let ray = 0; ray <= randomRays; ray++) {
    let sx = <f64>x, sy = <f64>y;
    if (ray > 0) {
      jitter(x, y, ray);
      sx += jitterX;
      sy += jitterY;
    }
    // Camera space: forward is +x at the screen's distance, the image's left is +y, up is +z.
    const cx = distscreen;
    const cy = (halfWidth - sx) / u;
    const cz = (halfHeight - sy) / u;
    const length = Math.sqrt(cx * cx + cy * cy + cz * cz);
    const e = Header.EyeRotation;
    const dx = (f64At(h, e) * cx + f64At(h, e + 1) * cy + f64At(h, e + 2) * cz) / length;
    const dy = (f64At(h, e + 3) * cx + f64At(h, e + 4) * cy + f64At(h, e + 5) * cz) / length;
    const dz = (f64At(h, e + 6) * cx + f64At(h, e + 7) * cy + f64At(h, e + 8) * cz) / length;
    cameraRays++;
    integrator.treeRays = 0;
    integrator.mediumCount = 0;
    integrator.sampleX = x;
    integrator.sampleY = y;
    integrator.sampleRay = ray;
    trace(0, eyeX, eyeY, eyeZ, dx, dy, dz);
    if (ray == 0) store<i32>(id, integrator.cameraItem);
    r += clampUnit(integrator.red);
    g += clampUnit(integrator.green);
    b += clampUnit(integrator.blue);
  }
  const count = <f64>(randomRays + 1);
  store<u8>(out, <u8><i32>Math.floor((255 * r) / count));
  store<u8>(out, <u8><i32>Math.floor((255 * g) / count), 1);
  store<u8>(out, <u8><i32>Math.floor((255 * b) / count), 2);
}

/**
 * Traces every sample of the tile [x0, x1) × [y0, y1) of pass `pass`, whose squares are `size`
 * samples a side, into 3 bytes per sample at `out` and an item id (i32) per sample at `ids`.
 * Returns the bytes of colour written.
 */
export function traceTile(pass: i32, size: i32, x0: i32, y0: i32, x1: i32, y1: i32, out: usize, ids: usize): usize {
  // The first multiples of `size` at or after the tile's corner.
  const startX = (x0 + size - 1) / size * size;
  const startY = (y0 + size - 1) / size * size;
  const previous = size * 2;
  let at = out;
  let id = ids;
  for (let y = startY; y < y1; y += size) {
    const rowWasTraced = pass > 0 && y % previous == 0;
    for (let x = startX; x < x1; x += size) {
      if (rowWasTraced && x % previous == 0) continue;
      traceSample(x, y, at, id);
      at += 3;
      id += 4;
    }
  }
  return at - out;
}

/** Rays traced since the scene was bound, by kind: 0 camera, 1 shadow, 2 reflected, 3 transmitted. */
export function rayCount(kind: i32): f64 {
  if (kind == 0) return cameraRays;
  if (kind == 1) return search.shadowRays;
  if (kind == 2) return integrator.reflectedRays;
  return integrator.transmittedRays;
}

/** Sets every ray count to zero (a new render). */
export function resetRayCounts(): void {
  cameraRays = 0;
  search.shadowRays = 0;
  integrator.reflectedRays = 0;
  integrator.transmittedRays = 0;
}
