/**
 * The tracing kernel's exports: bind a scene, trace a tile of a pass into 3 bytes and an item id
 * per sample, read the ray counts. One call per tile, so the engine's optimising tier sees hot
 * code from the first tiles on, and nothing crosses the host boundary per ray. Then the probes of
 * tools and tests (`probe.ts`) and the kernel's maths one call at a time, for the unit tests
 * (`checks.ts`).
 *
 * The loops of `traceTile` and `refineTile` below are the definition of a tile's sample order:
 * rows from the top, skipping the samples an earlier pass traced (`forEachSample` of
 * `src/tracer/passes.ts` is held to them by a test). Camera rays are made by `camera.ts`.
 */

import { Header, ITEM_ID_BYTES, LUMINANCE_BLUE, LUMINANCE_GREEN, LUMINANCE_RED, PATH_SUM_FIELDS, PATH_SUM_QUANTUM, PathSumField, SAMPLE_BYTES, SamplingTag } from '../../layout';
import * as camera from './camera';
import { aimCamera, aimThinLens, cameraDX, cameraDY, cameraDZ, eyeX, eyeY, eyeZ, placeRay, rayX, rayY } from './camera';
import { bindScene, bufferHeight, bufferWidth, centres, exposureScale, lensRadius, passSampling, raysPerSample, samplingGrid, samplingThreshold, sceneScratchBytes } from './bound-scene';
import { bindPath, pathScratchBytes } from './emitters';
import * as path from './path';
import { LENS_DIMENSION, bindPaths, tracePath } from './path';
import * as sampler from './path-sampler';
import { dimension, startPixel, startSample } from './path-sampler';
import * as warps from './warps';
import { uniformDisc } from './warps';
import * as integrator from './integrator';
import { trace } from './integrator';
import { setRay } from './query';
import * as search from './search';

export { headerFields, staticDataEnd } from './bound-scene';

/**
 * Binds the scene at `scene` and the scratch area at `scratch` (`scratchBytes` of them, owned
 * by the calling worker alone): the scene's part, then the path integrator's.
 */
export function bind(scene: usize, scratch: usize): void {
  bindScene(scene, scratch);
  bindPath();
  bindPaths();
}

/** Bytes of scratch a worker needs for the scene at `scene` (read before it is bound). */
export function scratchBytes(scene: usize): usize {
  return sceneScratchBytes(<i32>load<f64>(scene + (<usize>Header.LightCount << 3))) + pathScratchBytes(scene);
}
export { aimFirstRay, castRays, probe, traceRay } from './probe';
export { decodedSrgb, discPointOf, encodedSrgb, noiseAt, placedRay, refractionOf, slabBoundAbove, slabBoundBelow } from './checks';

// @ts-ignore: decorator
@inline function clampUnit(c: f64): f64 {
  return c < 0 ? 0 : c > 1 ? 1 : c;
}

/** The clamped colours `traceRays` summed, and the item its first ray hit first. */
let sumR: f64 = 0;
let sumG: f64 = 0;
let sumB: f64 = 0;
let firstItem: i32 = -1;

/**
 * Camera rays of the tile paths (`traceRays`) whose colour was not finite before clamping, since
 * the ray counts were reset: a debug count for the fuzzer and the tests, since clamping turns a
 * NaN into a plausible 0 unseen. One subtraction and one comparison a ray (x − x is 0 for every
 * finite x and NaN for ±∞ and NaN; the sum of three colours overflows only past 1e307).
 */
let nonFinite: f64 = 0;

/** Traces `count` rays of sample (x, y) placed by strategy `tag`, into `sumR…` and `firstItem`. */
function traceRays(x: i32, y: i32, tag: i32, count: i32): void {
  const ex = eyeX(), ey = eyeY(), ez = eyeZ();
  let r: f64 = 0, g: f64 = 0, b: f64 = 0;
  for (let ray = 0; ray < count; ray++) {
    placeRay(tag, x, y, ray);
    aimCamera(rayX, rayY);
    const dx = cameraDX, dy = cameraDY, dz = cameraDZ;
    camera.cameraRays++;
    integrator.treeRays = 0;
    integrator.mediumCount = 0;
    integrator.sampleX = x;
    integrator.sampleY = y;
    integrator.sampleRay = ray;
    setRay(ex, ey, ez, dx, dy, dz);
    trace(0);
    if (ray == 0) firstItem = integrator.cameraItem;
    const colourSum = integrator.red + integrator.green + integrator.blue;
    if (colourSum - colourSum != 0) nonFinite++;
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
      at += SAMPLE_BYTES;
      id += ITEM_ID_BYTES;
    }
  }
  return at - out;
}

/**
 * Traces the adaptive refine pass over the tile [x0, x1) × [y0, y1): the centre rays of the tile and its one-sample border (clipped at the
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
      writeMean(centres + <usize>(((y - by0) * border + (x - bx0)) * SAMPLE_BYTES), 1);
      if (x >= x0 && x < x1 && y >= y0 && y < y1) store<i32>(ids + <usize>((y - y0) * tileWidth + (x - x0)) * ITEM_ID_BYTES, firstItem);
    }
  }
  let at = out;
  for (let y = y0; y < y1; y++) {
    for (let x = x0; x < x1; x++) {
      const centre = centres + <usize>(((y - by0) * border + (x - bx0)) * SAMPLE_BYTES);
      if (differsFromNeighbours(centre, border, x > bx0, x < bx1 - 1, y > by0, y < by1 - 1)) {
        traceRays(x, y, SamplingTag.Jittered, grid * grid);
        writeMean(at, grid * grid);
      } else {
        store<u8>(at, load<u8>(centre));
        store<u8>(at, load<u8>(centre, 1), 1);
        store<u8>(at, load<u8>(centre, 2), 2);
      }
      at += SAMPLE_BYTES;
    }
  }
  return at - out;
}

/** Whether the colour at `centre` differs from one of its 8 neighbours' (those the flags say exist) by more than the threshold in some channel. */
function differsFromNeighbours(centre: usize, rowLength: i32, left: bool, right: bool, up: bool, down: bool): bool {
  const row = rowLength * SAMPLE_BYTES;
  const threshold = samplingThreshold;
  for (let dy = up ? -1 : 0; dy <= (down ? 1 : 0); dy++) {
    for (let dx = left ? -1 : 0; dx <= (right ? 1 : 0); dx++) {
      const other = centre + <usize>(dy * row + dx * SAMPLE_BYTES);
      for (let c: usize = 0; c < <usize>SAMPLE_BYTES; c++) {
        if (<f64>abs(<i32>load<u8>(centre + c) - <i32>load<u8>(other + c)) > threshold) return true;
      }
    }
  }
  return false;
}

/**
 * The largest a sample's radiance counts in a path tile's sums, per channel: below it, the sums of
 * up to 2¹⁶ samples (`spp`'s limit) stay below 2³⁶, where every multiple of `PATH_SUM_QUANTUM`
 * is a double and so every sum is exact. A non-finite radiance counts as 0 (and in
 * `nonFiniteColours`).
 */
const PATH_SAMPLE_LIMIT: f64 = 1048576;
const QUANTA_PER_UNIT: f64 = 1 / PATH_SUM_QUANTUM;

/** `c` as a path tile's sums take it: clamped to [0, PATH_SAMPLE_LIMIT] (NaN to 0), rounded to the nearest multiple of the quantum. */
// @ts-ignore: decorator
@inline function quantised(c: f64): f64 {
  const clamped = c > 0 ? (c < PATH_SAMPLE_LIMIT ? c : PATH_SAMPLE_LIMIT) : 0;
  return Math.floor(clamped * QUANTA_PER_UNIT + 0.5) * PATH_SUM_QUANTUM;
}


/**
 * Traces samples [sampleStart, sampleEnd) of pixel (x, y) through the path integrator: writes
 * their sums (`PathSumField`) at `out` and the item the first one's camera ray hit first (−1 for
 * none) as an i32 at `id`. Each sample lands uniformly in the pixel's square [x, x + 1) ×
 * [y, y + 1) of the buffer, stratified (`startSample`), and leaves from a point of the lens.
 * Each channel is scaled by 2^exposure and quantised before it is added (`quantised`), and so is the luminance squared,
 * which is exact too while its sum stays below 2³⁷ (an exposed mean luminance below 1448 at 65536
 * samples); a sample's luminance² counts at most PATH_SAMPLE_LIMIT (a luminance of 1024 times
 * displayed white), which only the noise estimate reads.
 */
function tracePixel(x: i32, y: i32, sampleStart: i32, sampleEnd: i32, out: usize, id: usize): void {
  startPixel(x, y);
  let r: f64 = 0, g: f64 = 0, b: f64 = 0, squares: f64 = 0;
  let item: i32 = -1;
  const lens = lensRadius > 0;
  const exposure = exposureScale;
  for (let s = sampleStart; s < sampleEnd; s++) {
    startSample(s);
    if (lens) uniformDisc(dimension(LENS_DIMENSION), dimension(LENS_DIMENSION + 1));
    aimThinLens(<f64>x + sampler.pixelU, <f64>y + sampler.pixelV, lens ? warps.warpX : 0, lens ? warps.warpY : 0);
    camera.cameraRays++;
    setRay(camera.cameraOX, camera.cameraOY, camera.cameraOZ, cameraDX, cameraDY, cameraDZ);
    tracePath();
    if (s == sampleStart) item = path.cameraItem;
    const colourSum = path.red + path.green + path.blue;
    if (colourSum - colourSum != 0) nonFinite++;
    // Exposed before rounding, so that the quantum and the limit are fractions of displayed
    // white whatever the exposure (rounding raw radiance would bias dark pixels at a high one).
    const cr = quantised(path.red * exposure), cg = quantised(path.green * exposure), cb = quantised(path.blue * exposure);
    r += cr;
    g += cg;
    b += cb;
    const luminance = LUMINANCE_RED * cr + LUMINANCE_GREEN * cg + LUMINANCE_BLUE * cb;
    squares += quantised(luminance * luminance);
  }
  store<f64>(out, r, PathSumField.Red << 3);
  store<f64>(out, g, PathSumField.Green << 3);
  store<f64>(out, b, PathSumField.Blue << 3);
  store<f64>(out, squares, PathSumField.LuminanceSquared << 3);
  store<i32>(id, item);
}

/**
 * Traces samples [sampleStart, sampleEnd) of every pixel of the tile [x0, x1) × [y0, y1) whose
 * coordinates are multiples of `size`, skipping (when `skips` is not 0) those at multiples of
 * twice it, in `traceTile`'s order: `PATH_SUM_FIELDS` f64 per pixel at `out` (`tracePixel`) and an
 * item id (i32) per pixel at `ids`. Returns the bytes of sums written.
 */
export function tracePathTile(size: i32, skips: i32, x0: i32, y0: i32, x1: i32, y1: i32, sampleStart: i32, sampleEnd: i32, out: usize, ids: usize): usize {
  const startX = (x0 + size - 1) / size * size;
  const startY = (y0 + size - 1) / size * size;
  const previous = size * 2;
  let at = out;
  let id = ids;
  for (let y = startY; y < y1; y += size) {
    const rowWasTraced = skips != 0 && y % previous == 0;
    for (let x = startX; x < x1; x += size) {
      if (rowWasTraced && x % previous == 0) continue;
      tracePixel(x, y, sampleStart, sampleEnd, at, id);
      at += PATH_SUM_FIELDS << 3;
      id += ITEM_ID_BYTES;
    }
  }
  return at - out;
}

/** Rays traced since the scene was bound, by kind: 0 camera, 1 shadow, 2 reflected, 3 transmitted. */
export function rayCount(kind: i32): f64 {
  if (kind == 0) return camera.cameraRays;
  if (kind == 1) return search.shadowRays;
  if (kind == 2) return integrator.reflectedRays;
  return integrator.transmittedRays;
}

/**
 * Camera rays of `traceTile` and `refineTile` whose colour was not finite before clamping, and
 * samples of `tracePathTile` whose radiance was not, since the ray counts were reset (0 for a
 * sound kernel).
 */
export function nonFiniteColours(): f64 {
  return nonFinite;
}

/** Sets every ray count, and `nonFiniteColours`, to zero (a new render). */
export function resetRayCounts(): void {
  nonFinite = 0;
  camera.cameraRays = 0;
  search.shadowRays = 0;
  integrator.reflectedRays = 0;
  integrator.transmittedRays = 0;
}
