/**
 * The tracing kernel's exports: bind a scene, trace a tile of a pass into 3 bytes and an item id per sample, read
 * the ray counts. One call per tile, so the engine's optimising tier sees hot code from the first
 * tiles on, and nothing crosses the host boundary per ray.
 *
 * Camera rays are made as `src/tracer/render-tile.ts` makes them (its comment states the camera's
 * convention), and the samples of a tile are visited in `forEachSample`'s order
 * (`src/tracer/passes.ts`): rows from the top, skipping those an earlier pass traced.
 */

import { Header, JITTER_SECOND_AXIS_SALT, SamplingTag } from '../../layout';
import { bufferHeight, bufferScale, bufferWidth, centres, distscreen, f64At, header, passSampling, raysPerSample, samplingGrid, samplingThreshold, seed } from './scene';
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
  jitterY = <f64>(<u32>mix32(h ^ JITTER_SECOND_AXIS_SALT)) / 4294967296 - 0.5;
}

// @ts-ignore: decorator
@inline function clampUnit(c: f64): f64 {
  return c < 0 ? 0 : c > 1 ? 1 : c;
}

/** The buffer position `placeRay` wrote last. */
let rayX: f64 = 0;
let rayY: f64 = 0;

/**
 * The buffer position of ray `ray` of sample (x, y) under strategy `tag`, into `rayX`, `rayY`:
 * `RayPlacer.place` of `src/tracer/sampling.ts`, operation for operation.
 */
function placeRay(tag: i32, x: i32, y: i32, ray: i32): void {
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

/** The clamped colours `traceRays` summed, and the item its first ray hit first. */
let sumR: f64 = 0;
let sumG: f64 = 0;
let sumB: f64 = 0;
let firstItem: i32 = -1;

/** Traces `count` rays of sample (x, y) placed by strategy `tag`, into `sumR…` and `firstItem`. */
function traceRays(x: i32, y: i32, tag: i32, count: i32): void {
  const h = header;
  const halfWidth = bufferWidth / 2;
  const halfHeight = bufferHeight / 2;
  const u = bufferScale;
  const eyeX = f64At(h, Header.EyePosition), eyeY = f64At(h, Header.EyePosition + 1), eyeZ = f64At(h, Header.EyePosition + 2);
  let r: f64 = 0, g: f64 = 0, b: f64 = 0;
  for (let ray = 0; ray < count; ray++) {
    placeRay(tag, x, y, ray);
    const sx = rayX, sy = rayY;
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
    if (ray == 0) firstItem = integrator.cameraItem;
    r += clampUnit(integrator.red);
    g += clampUnit(integrator.green);
    b += clampUnit(integrator.blue);
  }
  sumR = r;
  sumG = g;
  sumB = b;
}

/** Writes the mean of `count` rays in `sumR…` as 3 bytes, floor(255·c), at `out`. */
function writeMean(out: usize, count: i32): void {
  const n = <f64>count;
  store<u8>(out, <u8><i32>Math.floor((255 * sumR) / n));
  store<u8>(out, <u8><i32>Math.floor((255 * sumG) / n), 1);
  store<u8>(out, <u8><i32>Math.floor((255 * sumB) / n), 2);
}

/**
 * Traces buffer sample (x, y): its rays as the scene's sampling places them (the corner
 * strategy's: the corner ray plus `highdef n` jittered ones), each clamped to [0, 1] and
 * averaged; writes 3 bytes, floor(255·c), at `out`, and the item the first ray hit first (−1 for
 * none) as an i32 at `id`.
 */
function traceSample(x: i32, y: i32, out: usize, id: usize): void {
  traceRays(x, y, passSampling, raysPerSample);
  store<i32>(id, firstItem);
  writeMean(out, raysPerSample);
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

/**
 * Traces the adaptive refine pass over the tile [x0, x1) × [y0, y1), as `TileRenderer`'s
 * `refineTile` does: the centre rays of the tile and its one-sample border (clipped at the
 * buffer's edge) into `centres`, then k×k jittered rays for each sample whose 8-bit centre colour
 * differs from a neighbour's by more than the threshold in some channel; the others keep their
 * centre colour. Writes every sample of the tile, row by row, with the centre ray's item as its
 * id. Returns the bytes of colour written.
 */
export function refineTile(x0: i32, y0: i32, x1: i32, y1: i32, out: usize, ids: usize): usize {
  const grid = samplingGrid;
  const bx0 = max(0, x0 - 1), by0 = max(0, y0 - 1);
  const bx1 = min(<i32>bufferWidth, x1 + 1), by1 = min(<i32>bufferHeight, y1 + 1);
  const border = bx1 - bx0;
  const tileWidth = x1 - x0;
  for (let y = by0; y < by1; y++) {
    for (let x = bx0; x < bx1; x++) {
      traceRays(x, y, SamplingTag.Middle, 1);
      writeMean(centres + <usize>(((y - by0) * border + (x - bx0)) * 3), 1);
      if (x >= x0 && x < x1 && y >= y0 && y < y1) store<i32>(ids + (<usize>((y - y0) * tileWidth + (x - x0)) << 2), firstItem);
    }
  }
  let at = out;
  for (let y = y0; y < y1; y++) {
    for (let x = x0; x < x1; x++) {
      const centre = centres + <usize>(((y - by0) * border + (x - bx0)) * 3);
      if (differsFromNeighbours(centre, border, x > bx0, x < bx1 - 1, y > by0, y < by1 - 1)) {
        traceRays(x, y, SamplingTag.Jittered, grid * grid);
        writeMean(at, grid * grid);
      } else {
        store<u8>(at, load<u8>(centre));
        store<u8>(at, load<u8>(centre, 1), 1);
        store<u8>(at, load<u8>(centre, 2), 2);
      }
      at += 3;
    }
  }
  return at - out;
}

/** Whether the colour at `centre` differs from one of its 8 neighbours' (those the flags say exist) by more than the threshold in some channel. */
function differsFromNeighbours(centre: usize, rowLength: i32, left: bool, right: bool, up: bool, down: bool): bool {
  const row = rowLength * 3;
  const threshold = samplingThreshold;
  for (let dy = up ? -1 : 0; dy <= (down ? 1 : 0); dy++) {
    for (let dx = left ? -1 : 0; dx <= (right ? 1 : 0); dx++) {
      const other = centre + <usize>(dy * row + dx * 3);
      for (let c: usize = 0; c < 3; c++) {
        if (<f64>abs(<i32>load<u8>(centre + c) - <i32>load<u8>(other + c)) > threshold) return true;
      }
    }
  }
  return false;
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
