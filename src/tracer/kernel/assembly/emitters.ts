/**
 * What the path integrator samples light from (next-event estimation): the scene's lights (point
 * lights and the discs of lights with `size`, which no ray can hit, as in 2012) and the emitting
 * items it can sample a point of: world spheres, seen as the cone they fill, rectangles (planes
 * limited in x and y) and triangle meshes, by area. Other emitting items (unbounded planes,
 * cylinders, cones, and any with holes or, but for rectangles, limits) are reached by the paths'
 * own bounces only.
 *
 * One is chosen uniformly per sample (`sampleLight`); `emitterPdf` gives the density with which
 * that would have picked a direction a bounce found, for multiple importance sampling.
 *
 * `bindPath` lays out the path integrator's scratch after the scene's (`bindScene`) and fills it:
 * the sRGB decoding table, a record per sampled emitter and each emitting mesh's table of
 * cumulative triangle areas.
 */

import { Header, IntegratorTag, ItemField, LightField, MatrixField, MeshField, ShapeTag, TRIANGLE_BYTES, VERTEX_BYTES } from '../../layout';
import { srgbToLinear } from '../../colour-space';
import * as scene from './bound-scene';
import { ITEM_BYTES, LIGHT_BYTES, MESH_BYTES, f64At, lightCount, lights } from './bound-scene';
import { dimension } from './path-sampler';
import { bitangentX, bitangentY, bitangentZ, frameAbout, tangentX, tangentY, tangentZ, uniformDisc, warpX, warpY } from './warps';

// @ts-ignore: decorator
@external('host', 'sin') declare function hostSin(x: f64): f64;
// @ts-ignore: decorator
@external('host', 'cos') declare function hostCos(x: f64): f64;

/** How an emitting item is sampled. */
const enum EmitterKind {
  /** Not sampled: reached by bounces only. */
  None = -1,
  /** A world sphere, by the cone of directions it fills seen from the lit point. */
  Sphere = 0,
  /** A plane limited in x and y (a parallelogram in world space), uniformly by area. */
  Rectangle = 1,
  /** A triangle mesh, uniformly by world area: a triangle by its share of the area, then a point of it. */
  Mesh = 2,
}

/** Fields of a sampled emitter's record in the scratch (f64 each). */
const enum EmitterField {
  /** The item's address. */
  Item = 0,
  /** An `EmitterKind`. */
  Kind = 1,
  /** The sphere's world centre, or the rectangle's corner at its lower x and y limits (3). */
  Origin = 2,
  /** The rectangle's world edges along its x and y (3 + 3). */
  EdgeU = 5,
  EdgeV = 8,
  /** The rectangle's unit world normal towards its +z side, the one it emits from (3). */
  Normal = 11,
  /** The rectangle's world area. */
  Area = 14,
  /** The sphere's world radius squared. */
  RadiusSquared = 15,
  /** The item's emitted radiance (3). */
  Emission = 16,
  /** A mesh's table of its triangles' cumulative world areas (its address, f64 each), and their count. */
  Areas = 19,
  TriangleCount = 20,
}
const EMITTER_STRIDE = 21;
const EMITTER_BYTES: usize = EMITTER_STRIDE << 3;
/** Entries of the sRGB decoding table: one per byte value. */
const SRGB_TABLE_ENTRIES = 256;

/** The sampled emitters' records (in the scratch) and how many there are. */
let emitters: usize = 0;
export let emitterCount: i32 = 0;
/** What `sampleLight` chooses among: the lights, then the sampled emitters. */
let choiceCount: i32 = 0;

/** Whether item `at` emits anything. */
// @ts-ignore: decorator
@inline export function emits(at: usize): bool {
  return f64At(at, ItemField.Emission) > 0 || f64At(at, ItemField.Emission + 1) > 0 || f64At(at, ItemField.Emission + 2) > 0;
}

/** How item `at` is sampled as an emitter (`EmitterKind`). */
function emitterKind(at: usize): i32 {
  if (!emits(at) || f64At(at, ItemField.TextureHasHoles) != 0) return EmitterKind.None;
  if (f64At(at, ItemField.WorldSphere) != 0) return EmitterKind.Sphere;
  const axes = <i32>f64At(at, ItemField.LimitAxes);
  if (<i32>f64At(at, ItemField.Shape) == ShapeTag.Mesh) return axes == 0 && f64At(at, ItemField.Mesh) >= 0 ? EmitterKind.Mesh : EmitterKind.None;
  if (<i32>f64At(at, ItemField.Shape) == ShapeTag.Plane && (axes & 3) == 3) {
    // A z limit that leaves out z = 0 hides the whole plane.
    if ((axes & 4) != 0 && (f64At(at, ItemField.Limits + 4) > 0 || f64At(at, ItemField.Limits + 5) < 0)) return EmitterKind.None;
    return EmitterKind.Rectangle;
  }
  return EmitterKind.None;
}

/** How many items of the scene at `scene` `bindPath` would record as sampled emitters (0 for a Whitted scene). */
function sampledEmittersOf(scene: usize): i32 {
  if (<i32>f64At(scene, Header.Integrator) != IntegratorTag.Path) return 0;
  const items = scene + <usize>f64At(scene, Header.ItemsAt);
  const count = <i32>f64At(scene, Header.ItemCount);
  let sampled = 0;
  for (let i = 0; i < count; i++) if (emitterKind(items + <usize>i * ITEM_BYTES) != EmitterKind.None) sampled++;
  return sampled;
}

/** The triangles of mesh item `at`'s mesh, in the scene whose meshes' records are at `meshRecords`. */
// @ts-ignore: decorator
@inline function meshTriangles(at: usize, meshRecords: usize): i32 {
  return <i32>f64At(meshRecords + <usize>f64At(at, ItemField.Mesh) * MESH_BYTES, MeshField.TriangleCount);
}

/** The triangles of all the sampled emitting meshes of the scene at `scene`: their area tables' length. */
function emittingTrianglesOf(scene: usize): i32 {
  if (<i32>f64At(scene, Header.Integrator) != IntegratorTag.Path) return 0;
  const items = scene + <usize>f64At(scene, Header.ItemsAt);
  const meshRecords = scene + <usize>f64At(scene, Header.MeshesAt);
  const count = <i32>f64At(scene, Header.ItemCount);
  let triangles = 0;
  for (let i = 0; i < count; i++) {
    const at = items + <usize>i * ITEM_BYTES;
    if (emitterKind(at) == EmitterKind.Mesh) triangles += meshTriangles(at, meshRecords);
  }
  return triangles;
}

/**
 * Bytes of scratch the path integrator needs after the scene's for the scene at `scene`: a last
 * blocker per sampled emitter (after the lights'), then, 8-byte aligned, the sRGB table, the
 * emitters' records and the emitting meshes' area tables. None for a Whitted scene.
 */
export function pathScratchBytes(scene: usize): usize {
  if (<i32>f64At(scene, Header.Integrator) != IntegratorTag.Path) return 0;
  const sampled = <usize>sampledEmittersOf(scene);
  return (sampled << 2) + 8 + SRGB_TABLE_ENTRIES * 8 + sampled * EMITTER_BYTES + (<usize>emittingTrianglesOf(scene) << 3);
}

// A triangle of a mesh item in world space (`worldTriangle`): its first corner, its edges and its
// area, and the unit normal of its winding side.
let cornerX: f64 = 0, cornerY: f64 = 0, cornerZ: f64 = 0;
let edge1X: f64 = 0, edge1Y: f64 = 0, edge1Z: f64 = 0;
let edge2X: f64 = 0, edge2Y: f64 = 0, edge2Z: f64 = 0;
let triangleArea: f64 = 0;
let windingX: f64 = 0, windingY: f64 = 0, windingZ: f64 = 0;

/**
 * Triangle `triangle` (packed index) of mesh item `at` in world space into `corner*`, `edge*`,
 * `triangleArea` and `winding*`: the corners through worldFromObject; the winding side's normal,
 * the object-space e1 × e2 through the transpose of objectFromWorld, as `meshWorldNormal` turns it.
 */
function worldTriangle(at: usize, triangle: i32): void {
  const record = scene.meshes + <usize>f64At(at, ItemField.Mesh) * MESH_BYTES;
  const vertices = scene.meshData + <usize>f64At(record, MeshField.VerticesAt);
  const corners = scene.meshData + <usize>f64At(record, MeshField.TrianglesAt) + (<usize>triangle * TRIANGLE_BYTES);
  const a = vertices + <usize>load<i32>(corners) * VERTEX_BYTES;
  const b = vertices + <usize>load<i32>(corners, 4) * VERTEX_BYTES;
  const c = vertices + <usize>load<i32>(corners, 8) * VERTEX_BYTES;
  const ox1 = load<f64>(b) - load<f64>(a), oy1 = load<f64>(b, 8) - load<f64>(a, 8), oz1 = load<f64>(b, 16) - load<f64>(a, 16);
  const ox2 = load<f64>(c) - load<f64>(a), oy2 = load<f64>(c, 8) - load<f64>(a, 8), oz2 = load<f64>(c, 16) - load<f64>(a, 16);
  const w = at + (<usize>ItemField.WorldFromObject << 3);
  const ax = load<f64>(a), ay = load<f64>(a, 8), az = load<f64>(a, 16);
  cornerX = load<f64>(w, MatrixField.XX << 3) * ax + load<f64>(w, MatrixField.XY << 3) * ay + load<f64>(w, MatrixField.XZ << 3) * az + load<f64>(w, MatrixField.XW << 3);
  cornerY = load<f64>(w, MatrixField.YX << 3) * ax + load<f64>(w, MatrixField.YY << 3) * ay + load<f64>(w, MatrixField.YZ << 3) * az + load<f64>(w, MatrixField.YW << 3);
  cornerZ = load<f64>(w, MatrixField.ZX << 3) * ax + load<f64>(w, MatrixField.ZY << 3) * ay + load<f64>(w, MatrixField.ZZ << 3) * az + load<f64>(w, MatrixField.ZW << 3);
  edge1X = load<f64>(w, MatrixField.XX << 3) * ox1 + load<f64>(w, MatrixField.XY << 3) * oy1 + load<f64>(w, MatrixField.XZ << 3) * oz1;
  edge1Y = load<f64>(w, MatrixField.YX << 3) * ox1 + load<f64>(w, MatrixField.YY << 3) * oy1 + load<f64>(w, MatrixField.YZ << 3) * oz1;
  edge1Z = load<f64>(w, MatrixField.ZX << 3) * ox1 + load<f64>(w, MatrixField.ZY << 3) * oy1 + load<f64>(w, MatrixField.ZZ << 3) * oz1;
  edge2X = load<f64>(w, MatrixField.XX << 3) * ox2 + load<f64>(w, MatrixField.XY << 3) * oy2 + load<f64>(w, MatrixField.XZ << 3) * oz2;
  edge2Y = load<f64>(w, MatrixField.YX << 3) * ox2 + load<f64>(w, MatrixField.YY << 3) * oy2 + load<f64>(w, MatrixField.YZ << 3) * oz2;
  edge2Z = load<f64>(w, MatrixField.ZX << 3) * ox2 + load<f64>(w, MatrixField.ZY << 3) * oy2 + load<f64>(w, MatrixField.ZZ << 3) * oz2;
  const cx = edge1Y * edge2Z - edge1Z * edge2Y, cy = edge1Z * edge2X - edge1X * edge2Z, cz = edge1X * edge2Y - edge1Y * edge2X;
  triangleArea = Math.sqrt(cx * cx + cy * cy + cz * cz) / 2;
  const nx = oy1 * oz2 - oz1 * oy2, ny = oz1 * ox2 - ox1 * oz2, nz = ox1 * oy2 - oy1 * ox2;
  const o = at + (<usize>ItemField.ObjectFromWorld << 3);
  const wx = load<f64>(o, MatrixField.XX << 3) * nx + load<f64>(o, MatrixField.YX << 3) * ny + load<f64>(o, MatrixField.ZX << 3) * nz;
  const wy = load<f64>(o, MatrixField.XY << 3) * nx + load<f64>(o, MatrixField.YY << 3) * ny + load<f64>(o, MatrixField.ZY << 3) * nz;
  const wz = load<f64>(o, MatrixField.XZ << 3) * nx + load<f64>(o, MatrixField.YZ << 3) * ny + load<f64>(o, MatrixField.ZZ << 3) * nz;
  const length = Math.sqrt(wx * wx + wy * wy + wz * wz);
  windingX = length > 0 ? wx / length : 0;
  windingY = length > 0 ? wy / length : 0;
  windingZ = length > 0 ? wz / length : 0;
}

/** Sets field `field` of the record at `record`. */
// @ts-ignore: decorator
@inline function setField(record: usize, field: i32, value: f64): void {
  store<f64>(record + (<usize>field << 3), value);
}

/**
 * Lays out and fills the path integrator's scratch, after `bindScene`: the emitters' last
 * blockers (cleared), the sRGB table and the emitters' records. Does nothing for a Whitted scene.
 */
export function bindPath(): void {
  emitterCount = 0;
  choiceCount = lightCount;
  if (scene.integrator != IntegratorTag.Path) return;
  const sampled = sampledEmittersOf(scene.header);
  const blockers = scene.lastBlocker + (<usize>lightCount << 2);
  for (let i = 0; i < sampled; i++) store<usize>(blockers + (<usize>i << 2), 0);
  const table = (blockers + (<usize>sampled << 2) + 7) & ~(<usize>7);
  scene.srgbTable = table;
  for (let byte = 0; byte < SRGB_TABLE_ENTRIES; byte++) store<f64>(table + (<usize>byte << 3), srgbToLinear(<f64>byte / 255));
  emitters = table + SRGB_TABLE_ENTRIES * 8;
  let areaTables = emitters + <usize>sampled * EMITTER_BYTES;
  for (let i = 0; i < scene.itemCount; i++) {
    const at = scene.items + <usize>i * ITEM_BYTES;
    const kind = emitterKind(at);
    if (kind == EmitterKind.None) continue;
    const e = emitters + <usize>emitterCount * EMITTER_BYTES;
    setField(e, EmitterField.Item, <f64>at);
    setField(e, EmitterField.Kind, kind);
    for (let c = 0; c < 3; c++) setField(e, EmitterField.Emission + c, f64At(at, ItemField.Emission + c));
    if (kind == EmitterKind.Sphere) {
      for (let c = 0; c < 3; c++) setField(e, EmitterField.Origin + c, f64At(at, ItemField.WorldCentre + c));
      setField(e, EmitterField.RadiusSquared, f64At(at, ItemField.WorldRadiusSquared));
    } else if (kind == EmitterKind.Mesh) {
      const triangles = meshTriangles(at, scene.meshes);
      let total: f64 = 0;
      for (let k = 0; k < triangles; k++) {
        worldTriangle(at, k);
        total += triangleArea;
        store<f64>(areaTables + (<usize>k << 3), total);
      }
      setField(e, EmitterField.Areas, <f64>areaTables);
      setField(e, EmitterField.TriangleCount, triangles);
      areaTables += <usize>triangles << 3;
      if (!(total > 0 && total < Infinity)) continue;
      setField(e, EmitterField.Area, total);
    } else {
      // The corner and edges through worldFromObject; the normal of the +z side through the
      // transpose of objectFromWorld (a normal's transform), whatever the transform's handedness.
      const w = at + (<usize>ItemField.WorldFromObject << 3);
      const o = at + (<usize>ItemField.ObjectFromWorld << 3);
      const x0 = f64At(at, ItemField.Limits), x1 = f64At(at, ItemField.Limits + 1);
      const y0 = f64At(at, ItemField.Limits + 2), y1 = f64At(at, ItemField.Limits + 3);
      for (let c = 0; c < 3; c++) {
        const row = w + (<usize>(c * 4) << 3);
        setField(e, EmitterField.Origin + c, load<f64>(row) * x0 + load<f64>(row, 8) * y0 + load<f64>(row, 24));
        setField(e, EmitterField.EdgeU + c, load<f64>(row) * (x1 - x0));
        setField(e, EmitterField.EdgeV + c, load<f64>(row, 8) * (y1 - y0));
      }
      const nx = load<f64>(o, MatrixField.ZX << 3), ny = load<f64>(o, MatrixField.ZY << 3), nz = load<f64>(o, MatrixField.ZZ << 3);
      const normalLength = Math.sqrt(nx * nx + ny * ny + nz * nz);
      setField(e, EmitterField.Normal, nx / normalLength);
      setField(e, EmitterField.Normal + 1, ny / normalLength);
      setField(e, EmitterField.Normal + 2, nz / normalLength);
      const ux = f64At(e, EmitterField.EdgeU), uy = f64At(e, EmitterField.EdgeU + 1), uz = f64At(e, EmitterField.EdgeU + 2);
      const vx = f64At(e, EmitterField.EdgeV), vy = f64At(e, EmitterField.EdgeV + 1), vz = f64At(e, EmitterField.EdgeV + 2);
      const cx = uy * vz - uz * vy, cy = uz * vx - ux * vz, cz = ux * vy - uy * vx;
      const area = Math.sqrt(cx * cx + cy * cy + cz * cz);
      // A degenerate rectangle (zero width) has nothing to sample: reached by bounces, as unsampled ones.
      if (!(area > 0 && area < Infinity)) continue;
      setField(e, EmitterField.Area, area);
    }
    emitterCount++;
  }
  choiceCount = lightCount + emitterCount;
}

/** The index of item `at` among the sampled emitters, or −1. */
export function emitterOf(at: usize): i32 {
  for (let i = 0; i < emitterCount; i++) if (<usize>f64At(emitters + <usize>i * EMITTER_BYTES, EmitterField.Item) == at) return i;
  return -1;
}

/** Whether there is anything for `sampleLight` to choose. */
// @ts-ignore: decorator
@inline export function hasLights(): bool {
  return choiceCount > 0;
}

// The point being lit, which `sampleLight` and `emitterPdf` read: set by the integrator.
export let litX: f64 = 0;
export let litY: f64 = 0;
export let litZ: f64 = 0;

// The answer of the last `sampleLight` that found light.
/** The unit direction from the lit point towards the sampled point of the light. */
export let towardX: f64 = 0;
export let towardY: f64 = 0;
export let towardZ: f64 = 0;
/** The distance to that point, which a shadow ray must cross. */
export let lightDistance: f64 = 0;
/** The radiance arriving along it over the density it was chosen with (the light's choice included). */
export let arrivingR: f64 = 0;
export let arrivingG: f64 = 0;
export let arrivingB: f64 = 0;
/** That density per solid angle, for multiple importance sampling; 0 for a light no bounce can hit. */
export let lightPdf: f64 = 0;
/** The slot of the light's last blocker (`occluded`). */
export let blockerSlot: i32 = 0;

/**
 * Chooses one light or sampled emitter uniformly and a point of it, from the sample's dimensions
 * `first` (the choice), `first + 1` and `first + 2` (the point), as seen from the lit point:
 * writes the direction, distance, arriving radiance over density and the density. Returns false
 * when the chosen one sends no light there (the lit point at a point light, inside an emitting
 * sphere, behind a rectangle).
 */
export function sampleLight(first: i32): bool {
  const count = choiceCount;
  let choice = <i32>(dimension(first) * <f64>count);
  if (choice >= count) choice = count - 1;
  const choices = <f64>count;
  const u1 = dimension(first + 1), u2 = dimension(first + 2);
  const px = litX, py = litY, pz = litZ;
  blockerSlot = choice;
  if (choice < lightCount) {
    const l = lights + <usize>choice * LIGHT_BYTES;
    let cx = f64At(l, LightField.Position), cy = f64At(l, LightField.Position + 1), cz = f64At(l, LightField.Position + 2);
    let wx = cx - px, wy = cy - py, wz = cz - pz;
    const centreDistance = Math.sqrt(wx * wx + wy * wy + wz * wz);
    if (!(centreDistance > 0)) return false;
    // Radiant intensity I over the distance squared; a disc of the same power, of radiance
    // I/(πr²), facing the point, sampled by area (density 1/(πr²)) gives I·cos/d² per sample.
    let falloff: f64;
    const radius = f64At(l, LightField.Size) / 2;
    if (radius > 0) {
      wx /= centreDistance; wy /= centreDistance; wz /= centreDistance;
      frameAbout(wx, wy, wz);
      uniformDisc(u1, u2);
      const a = radius * warpX, b = radius * warpY;
      cx += a * tangentX + b * bitangentX;
      cy += a * tangentY + b * bitangentY;
      cz += a * tangentZ + b * bitangentZ;
      const sx = cx - px, sy = cy - py, sz = cz - pz;
      const distance = Math.sqrt(sx * sx + sy * sy + sz * sz);
      if (!(distance > 0)) return false;
      towardX = sx / distance; towardY = sy / distance; towardZ = sz / distance;
      lightDistance = distance;
      falloff = (wx * towardX + wy * towardY + wz * towardZ) / (distance * distance);
    } else {
      towardX = wx / centreDistance; towardY = wy / centreDistance; towardZ = wz / centreDistance;
      lightDistance = centreDistance;
      falloff = 1 / (centreDistance * centreDistance);
    }
    const weight = falloff * choices;
    arrivingR = f64At(l, LightField.RadiantIntensity) * weight;
    arrivingG = f64At(l, LightField.RadiantIntensity + 1) * weight;
    arrivingB = f64At(l, LightField.RadiantIntensity + 2) * weight;
    lightPdf = 0;
    return true;
  }
  const e = emitters + <usize>(choice - lightCount) * EMITTER_BYTES;
  let pdf: f64;
  if (<i32>f64At(e, EmitterField.Kind) == EmitterKind.Sphere) {
    // Uniform over the cone the sphere fills (PBRT, 4th ed., 6.2.4): cos θ in [cos θmax, 1].
    const wx = f64At(e, EmitterField.Origin) - px, wy = f64At(e, EmitterField.Origin + 1) - py, wz = f64At(e, EmitterField.Origin + 2) - pz;
    const centreSquared = wx * wx + wy * wy + wz * wz;
    const radiusSquared = f64At(e, EmitterField.RadiusSquared);
    // Inside, the sphere emits nothing towards the point (it emits outwards only).
    if (!(centreSquared > radiusSquared)) return false;
    const centreDistance = Math.sqrt(centreSquared);
    const sinSquaredMax = radiusSquared / centreSquared;
    const cosMax = Math.sqrt(1 - sinSquaredMax);
    // 1 − cos θmax without the cancellation of a small sphere far away.
    const coneSide = sinSquaredMax / (1 + cosMax);
    const cosTheta = 1 - u1 * coneSide;
    const sinTheta = Math.sqrt(max<f64>(0, 1 - cosTheta * cosTheta));
    const phi = 2 * Math.PI * u2;
    const ax = wx / centreDistance, ay = wy / centreDistance, az = wz / centreDistance;
    frameAbout(ax, ay, az);
    const s = sinTheta * hostCos(phi), t = sinTheta * hostSin(phi);
    towardX = s * tangentX + t * bitangentX + cosTheta * ax;
    towardY = s * tangentY + t * bitangentY + cosTheta * ay;
    towardZ = s * tangentZ + t * bitangentZ + cosTheta * az;
    // The nearer root along that direction (tangent at the cone's edge).
    const offAxisSquared = centreSquared * sinTheta * sinTheta;
    lightDistance = centreDistance * cosTheta - Math.sqrt(max<f64>(0, radiusSquared - offAxisSquared));
    pdf = 1 / (2 * Math.PI * coneSide * choices);
  } else if (<i32>f64At(e, EmitterField.Kind) == EmitterKind.Mesh) {
    // A triangle by its share of the area (the first triangle whose cumulative area passes
    // u1·total), u1 rescaled within it, then a uniform point of it.
    const areas = <usize>f64At(e, EmitterField.Areas);
    const total = f64At(e, EmitterField.Area);
    const target = u1 * total;
    let low = 0, high = <i32>f64At(e, EmitterField.TriangleCount) - 1;
    while (low < high) {
      const middle = (low + high) >>> 1;
      if (load<f64>(areas + (<usize>middle << 3)) > target) high = middle;
      else low = middle + 1;
    }
    const before: f64 = low > 0 ? load<f64>(areas + (<usize>(low - 1) << 3)) : 0;
    const within = min<f64>(1, max<f64>(0, (target - before) / (load<f64>(areas + (<usize>low << 3)) - before)));
    const at = <usize>f64At(e, EmitterField.Item);
    worldTriangle(at, low);
    const root = Math.sqrt(within);
    const b1 = root * (1 - u2), b2 = root * u2;
    const sx = cornerX + b1 * edge1X + b2 * edge2X - px, sy = cornerY + b1 * edge1Y + b2 * edge2Y - py, sz = cornerZ + b1 * edge1Z + b2 * edge2Z - pz;
    const distanceSquared = sx * sx + sy * sy + sz * sz;
    const distance = Math.sqrt(distanceSquared);
    if (!(distance > 0)) return false;
    towardX = sx / distance; towardY = sy / distance; towardZ = sz / distance;
    // Only the winding side emits.
    const cosLight = -(towardX * windingX + towardY * windingY + towardZ * windingZ);
    if (!(cosLight > 0)) return false;
    lightDistance = distance;
    pdf = distanceSquared / (cosLight * total * choices);
  } else {
    const qx = f64At(e, EmitterField.Origin) + u1 * f64At(e, EmitterField.EdgeU) + u2 * f64At(e, EmitterField.EdgeV);
    const qy = f64At(e, EmitterField.Origin + 1) + u1 * f64At(e, EmitterField.EdgeU + 1) + u2 * f64At(e, EmitterField.EdgeV + 1);
    const qz = f64At(e, EmitterField.Origin + 2) + u1 * f64At(e, EmitterField.EdgeU + 2) + u2 * f64At(e, EmitterField.EdgeV + 2);
    const sx = qx - px, sy = qy - py, sz = qz - pz;
    const distanceSquared = sx * sx + sy * sy + sz * sz;
    const distance = Math.sqrt(distanceSquared);
    if (!(distance > 0)) return false;
    towardX = sx / distance; towardY = sy / distance; towardZ = sz / distance;
    // Only its +z side emits: the lit point must be on it.
    const cosLight = -(towardX * f64At(e, EmitterField.Normal) + towardY * f64At(e, EmitterField.Normal + 1) + towardZ * f64At(e, EmitterField.Normal + 2));
    if (!(cosLight > 0)) return false;
    lightDistance = distance;
    pdf = distanceSquared / (cosLight * f64At(e, EmitterField.Area) * choices);
  }
  arrivingR = f64At(e, EmitterField.Emission) / pdf;
  arrivingG = f64At(e, EmitterField.Emission + 1) / pdf;
  arrivingB = f64At(e, EmitterField.Emission + 2) / pdf;
  lightPdf = pdf;
  return true;
}

/**
 * The density per solid angle with which `sampleLight`, from the lit point, picks the direction
 * towards (hx, hy, hz) on the front of sampled emitter `emitter` (its choice included): what a
 * bounce that hit it is weighed against. The hit point comes in globals (`hit*` below).
 */
export let hitX: f64 = 0;
export let hitY: f64 = 0;
export let hitZ: f64 = 0;
/** The mesh triangle hit (packed index), for a mesh. */
export let hitTriangle: i32 = 0;
export let emitterDensity: f64 = 0;

export function emitterPdf(emitter: i32): void {
  const e = emitters + <usize>emitter * EMITTER_BYTES;
  const px = litX, py = litY, pz = litZ;
  const choices = <f64>choiceCount;
  if (<i32>f64At(e, EmitterField.Kind) == EmitterKind.Sphere) {
    const wx = f64At(e, EmitterField.Origin) - px, wy = f64At(e, EmitterField.Origin + 1) - py, wz = f64At(e, EmitterField.Origin + 2) - pz;
    const centreSquared = wx * wx + wy * wy + wz * wz;
    const radiusSquared = f64At(e, EmitterField.RadiusSquared);
    if (!(centreSquared > radiusSquared)) {
      emitterDensity = 0;
      return;
    }
    const sinSquaredMax = radiusSquared / centreSquared;
    const coneSide = sinSquaredMax / (1 + Math.sqrt(1 - sinSquaredMax));
    emitterDensity = 1 / (2 * Math.PI * coneSide * choices);
    return;
  }
  const sx = hitX - px, sy = hitY - py, sz = hitZ - pz;
  const distanceSquared = sx * sx + sy * sy + sz * sz;
  const distance = Math.sqrt(distanceSquared);
  let nx = f64At(e, EmitterField.Normal), ny = f64At(e, EmitterField.Normal + 1), nz = f64At(e, EmitterField.Normal + 2);
  if (<i32>f64At(e, EmitterField.Kind) == EmitterKind.Mesh) {
    worldTriangle(<usize>f64At(e, EmitterField.Item), hitTriangle);
    nx = windingX; ny = windingY; nz = windingZ;
  }
  const cosLight = Math.abs(sx * nx + sy * ny + sz * nz) / distance;
  emitterDensity = cosLight > 0 ? distanceSquared / (cosLight * f64At(e, EmitterField.Area) * choices) : 0;
}
