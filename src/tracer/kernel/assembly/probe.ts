/**
 * Probes for tools and tests: one world ray's nearest hit with everything shading knows of it
 * (`probe`), the first camera ray of a buffer sample, which page
 * picking follows (`aimFirstRay`), one camera ray's colour (`traceRay`), and a batch of rays'
 * hits with no shading, for benchmarks (`castRays`). They run the very
 * searches, normals and shadow rays of the tiles; nothing here is on a tile's path.
 *
 * Rays and answers lie in the caller's memory, in the layout's `RayField` and `ProbeField`.
 *
 * A function the tile path calls from one place is inlined there by Binaryen; calling it from here
 * too would make it a call on every ray. So those this file and `checks.ts` share with the tile
 * path (`findNearest` with its `nearestUnbounded` and `nearestInPairs`, `worldNormal`, `placeRay`, `refract`, `discPoint`,
 * `lightShare`) are
 * `@inline`: the tiles' code stays what it was.
 */

import { CAST_RAY_FIELDS, CAST_REACH, ItemField, ProbeField, RayField, ShapeTag } from '../../layout';
import * as camera from './camera';
import { aimCamera, cameraDX, cameraDY, cameraDZ, eyeX, eyeY, eyeZ, placeRay, rayX, rayY } from './camera';
import * as integrator from './integrator';
import { lightShare, trace } from './integrator';
import { meshWorldNormal } from './meshes';
import * as query from './query';
import { setRay } from './query';
import { ITEM_BYTES, f64At, items, lightCount, passSampling } from './bound-scene';
import * as search from './search';
import { findNearest, occluded } from './search';
import { worldNormal } from './shapes';

/** Writes `value` into field `field` of the record at `record`. */
// @ts-ignore: decorator
@inline function setField(record: usize, field: i32, value: f64): void {
  store<f64>(record + (<usize>field << 3), value);
}

/**
 * The random choices of a probe's shadow rays are those of ray 0 of buffer sample (0, 0) at the
 * top of its ray tree: whoever probes a point sees the same share of a disc light.
 */
function resetRayIdentity(): void {
  integrator.sampleX = 0;
  integrator.sampleY = 0;
  integrator.sampleRay = 0;
  integrator.treeRays = 0;
  integrator.mediumCount = 0;
}

/**
 * Answers the world ray at `ray` (`RayField`) into `answer` (`ProbeField`, then a share per
 * light); returns whether it hit anything.
 */
export function probe(ray: usize, answer: usize): bool {
  const ox = f64At(ray, RayField.Origin), oy = f64At(ray, RayField.Origin + 1), oz = f64At(ray, RayField.Origin + 2);
  const dx = f64At(ray, RayField.Direction), dy = f64At(ray, RayField.Direction + 1), dz = f64At(ray, RayField.Direction + 2);
  setRay(ox, oy, oz, dx, dy, dz);
  if (!findNearest()) {
    setField(answer, ProbeField.Item, -1);
    return false;
  }
  const at = search.hitItem;
  const t = search.hitT;
  const shape = <i32>f64At(at, ItemField.Shape);
  const mesh = shape == ShapeTag.Mesh;
  if (mesh) meshWorldNormal(at, search.hitObjectDX, search.hitObjectDY, search.hitObjectDZ);
  else worldNormal(at, shape, search.hitX, search.hitY, search.hitZ, search.hitObjectDZ);
  const px = ox + t * dx, py = oy + t * dy, pz = oz + t * dz;
  setField(answer, ProbeField.Item, <f64>((at - items) / ITEM_BYTES));
  setField(answer, ProbeField.T, t);
  setField(answer, ProbeField.Point, px);
  setField(answer, ProbeField.Point + 1, py);
  setField(answer, ProbeField.Point + 2, pz);
  setField(answer, ProbeField.ObjectPoint, search.hitX);
  setField(answer, ProbeField.ObjectPoint + 1, search.hitY);
  setField(answer, ProbeField.ObjectPoint + 2, search.hitZ);
  setField(answer, ProbeField.Normal, query.normalX);
  setField(answer, ProbeField.Normal + 1, query.normalY);
  setField(answer, ProbeField.Normal + 2, query.normalZ);
  setField(answer, ProbeField.Triangle, mesh ? <f64>query.keptTriangle : -1);
  setField(answer, ProbeField.Weights, mesh ? query.keptW0 : 0);
  setField(answer, ProbeField.Weights + 1, mesh ? query.keptW1 : 0);
  setField(answer, ProbeField.Weights + 2, mesh ? query.keptW2 : 0);
  resetRayIdentity();
  for (let i = 0; i < lightCount; i++) setField(answer, ProbeField.LightShares + i, lightShare(i, px, py, pz));
  return true;
}

/**
 * Writes into `ray` (`RayField`) the first camera ray of buffer sample (x, y), whose item a
 * tile's ids record: the corner ray, or the first ray the scene's sampling places (adaptive's
 * centre ray).
 */
export function aimFirstRay(x: i32, y: i32, ray: usize): void {
  placeRay(passSampling, x, y, 0);
  aimCamera(rayX, rayY);
  setField(ray, RayField.Origin, eyeX());
  setField(ray, RayField.Origin + 1, eyeY());
  setField(ray, RayField.Origin + 2, eyeZ());
  setField(ray, RayField.Direction, cameraDX);
  setField(ray, RayField.Direction + 1, cameraDY);
  setField(ray, RayField.Direction + 2, cameraDZ);
}

/**
 * Traces the world ray at `ray` (`RayField`) as a camera ray, into 3 numbers at `colour`: its
 * red, green and blue, unclamped. It counts in the ray counts as the tiles' rays do.
 */
export function traceRay(ray: usize, colour: usize): void {
  resetRayIdentity();
  camera.cameraRays++;
  setRay(
    f64At(ray, RayField.Origin), f64At(ray, RayField.Origin + 1), f64At(ray, RayField.Origin + 2),
    f64At(ray, RayField.Direction), f64At(ray, RayField.Direction + 1), f64At(ray, RayField.Direction + 2),
  );
  trace(0);
  store<f64>(colour, integrator.red);
  store<f64>(colour, integrator.green, 8);
  store<f64>(colour, integrator.blue, 16);
}

/**
 * Casts the `count` rays at `rays` (`CAST_RAY_FIELDS` each) with no shading, one f64 answer per
 * ray into `answers`: for a nearest-hit query (`shadow` 0) the hit's distance, or −1 for a miss;
 * for an any-hit query towards light 0 (`shadow` 1, as shading's shadow rays ask), 1 when
 * something lies before the ray's reach, else 0. The intersection work alone of the frame's rays,
 * for benchmarks against other tracers on the very same rays.
 */
export function castRays(rays: usize, count: i32, shadow: i32, answers: usize): void {
  for (let i = 0; i < count; i++) {
    const ray = rays + <usize>i * (<usize>CAST_RAY_FIELDS << 3);
    setRay(
      f64At(ray, RayField.Origin), f64At(ray, RayField.Origin + 1), f64At(ray, RayField.Origin + 2),
      f64At(ray, RayField.Direction), f64At(ray, RayField.Direction + 1), f64At(ray, RayField.Direction + 2),
    );
    let answer: f64;
    if (shadow != 0) {
      query.limitT = f64At(ray, CAST_REACH);
      answer = occluded(0) ? 1 : 0;
    } else {
      answer = findNearest() ? search.hitT : -1;
    }
    store<f64>(answers + (<usize>i << 3), answer);
  }
}
