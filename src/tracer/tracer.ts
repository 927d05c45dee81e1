/**
 * The JavaScript ray tracer: finds hits, shades them (point lights, and disc lights by the share
 * of their spread points in view), follows reflected, transmitted, refracted and portal rays. It
 * is the reference the WebAssembly kernel (`kernel/assembly/`) is held to, bit for bit,
 * and the tracer of hosts where WebAssembly cannot run. Its stages are the kernel's: the cheap hit
 * test (`intersectItem`, a distance and nothing else), the search that keeps the nearest candidate
 * and then writes the hit record for it alone (`findNearest`), surface evaluation with the alpha
 * test apart (`surfaceColour`), and the integrator (`trace`).
 *
 * Per-ray code allocates nothing. V8 boxes a floating-point number passed to, or returned from, a
 * call it does not inline, so numbers never cross a call as arguments: they travel in small
 * Float64Array records with named fields (the ray under test, each bounce's ray, the hit, the
 * surface point, its colour and normal), and colours come back in `red`, `green`, `blue`.
 */

import { mix32 } from './hash.ts';
import { DISC_FIELDS, DiscField, REFRACTION_FIELDS, RefractionField, discPoint, refract } from './optics.ts';
import { noise3 } from './perlin.ts';
import {
  Header,
  ITEM_STRIDE,
  ItemField,
  LIGHT_STRIDE,
  LightField,
  MAX_BVH_DEPTH,
  MESH_STRIDE,
  MeshField,
  MEDIUM_STACK_DEPTH,
  NODE_STRIDE,
  NodeField,
  NoiseTag,
  SOFT_SHADOW_SALT,
  ShapeTag,
  TEXTURE_STRIDE,
  TextureField,
} from './layout.ts';
import { sceneViews, type PackedScene } from './packed-scene.ts';

/** How far a secondary ray starts off its surface, so that it does not hit that surface again. */
const SURFACE_OFFSET = 1e-4;
/** Below this |a| a quadratic is solved as linear (a ray parallel to a cylinder's axis, a cone's side). */
const LINEAR_EPSILON = 1e-12;
/** Checkerboards map like a 500×500 texture. */
const CHECKER_IMAGE_SIDE = 500;
/** Portal rims fade in over this many squared units from the ellipse's edge. */
const PORTAL_RIM_FALLOFF = 2000;


/** The hit record of `findNearest` (`Tracer.hit`), written once for the kept candidate. */
export const enum HitField {
  /** The item's offset in the items section. */
  Item = 0,
  /** Distance along the world ray. */
  T = 1,
  /** The world ray in the item's object space (direction not renormalised, so t is kept) (3 + 3). */
  ObjectOrigin = 2,
  ObjectDirection = 5,
  /** The object-space hit point (3). */
  Point = 8,
  /** For a mesh: the packed triangle hit, and the barycentric weights of its three vertices (3). */
  Triangle = 11,
  Weights = 12,
}
const HIT_FIELDS = 15;

/** The surface record of `surfaceColour`: colour, then the texel's alpha. */
const enum SurfaceField {
  R = 0,
  G = 1,
  B = 2,
  Alpha = 3,
}

const clampUnit = (x: number) => (x < -1 ? -1 : x > 1 ? 1 : x);
/** `a mod m` in [0, m), for negative `a` too. */
const floorMod = (a: number, m: number) => a - m * Math.floor(a / m);

/** Counts of rays by kind, for benchmarks and the CLI's summary. */
export interface RayCounts {
  camera: number;
  shadow: number;
  reflected: number;
  transmitted: number;
}

/** What `Tracer.probe` reports of a hit. */
export interface Probe {
  /** Index of the item in the packed scene (drawn order: ungrouped items, then group copies). */
  readonly item: number;
  /** Distance along the (unit) world ray. */
  readonly t: number;
  readonly point: readonly [number, number, number];
  readonly objectPoint: readonly [number, number, number];
  /** Unit world normal. */
  readonly normal: readonly [number, number, number];
  /** For a mesh item: the packed triangle hit (leaf order), and its vertices' barycentric weights; else −1 and zeros. */
  readonly triangle: number;
  readonly weights: readonly [number, number, number];
}

export class Tracer {
  private readonly items: Float64Array;
  private readonly lights: Float64Array;
  private readonly texels: Uint8Array;
  private readonly textureInfo: Float64Array;
  private readonly bvhNodes: Float64Array;
  private readonly bvhItems: Int32Array;
  private readonly unboundedItems: Int32Array;
  /** Per light, the item that last blocked a shadow ray towards it (an offset), or −1. */
  private readonly lastBlocker: Int32Array;
  /** Node indices still to visit in a BVH walk. */
  private readonly bvhStack = new Int32Array(MAX_BVH_DEPTH * 2);
  /** Node indices still to visit in a mesh's own hierarchy (walked inside a scene BVH leaf). */
  private readonly meshStack = new Int32Array(MAX_BVH_DEPTH * 2);
  /** The mesh records, and the mesh data section as numbers and as 32-bit words. */
  private readonly meshRecords: Float64Array;
  private readonly meshNumbers: Float64Array;
  private readonly meshWords: Int32Array;
  /** Whether the hit tests answer an any-hit query (a shadow ray): a mesh stops at its first triangle. */
  private anyHit = false;
  /**
   * The triangle and barycentric weights of the nearest mesh hit so far: a nearest-hit query
   * keeps every candidate `intersectItem` answers yes for (it answers only those that count), so
   * `intersectMesh` writes them here itself; an any-hit query leaves them.
   */
  private keptTriangle = -1;
  /**
   * −1 when the last `meshWorldNormal` turned the triangle's own normal (by its winding: outward
   * for a closed mesh wound counter-clockwise seen from outside) to face the ray, else 1: its
   * product with the normal is the outward one refraction tells entering from leaving by.
   */
  private meshFacing = 1;
  private readonly keptWeights = new Float64Array(3);
  /** The mesh triangle and weights `surfaceColour` reads for a mesh item. */
  private surfaceTriangle = -1;
  private readonly surfaceWeights = new Float64Array(3);
  /** Texture fractions of a mesh's point, from its texture coordinates (u, v). */
  private readonly meshFractions = new Float64Array(2);
  private readonly lightCount: number;
  private readonly maxBounces: number;
  /** The most secondary rays a camera ray's tree may hold, and how many this one's holds so far. */
  private readonly rayTreeLimit: number;
  private treeRays = 0;
  private readonly ambientR: number;
  private readonly ambientG: number;
  private readonly ambientB: number;
  /** The scene seed, as a 32-bit integer (`x | 0`, as the kernel's `toInt32`). */
  private readonly seed: number;

  /** The world ray (origin, direction) that `findNearest`, `occluded` and `intersectItem` test. */
  private readonly ray = new Float64Array(6);
  /** The ray of each bounce: `trace(depth)` reads its ray at `depth · 6`. */
  private readonly stack: Float64Array;
  /** Input of `noise3`: the point, then its result. */
  private readonly noisePoint = new Float64Array(4);
  /** Where a root must fall short of (the nearest hit so far, or the light). */
  private limitT = 0;
  /**
   * The item at `limitT`, or −1: a root exactly at `limitT` still counts for an item drawn
   * before it, so ties between coincident surfaces go to the first drawn whatever the order of
   * the tests.
   */
  private limitItem = -1;
  /** The distance `intersectItem` found, when it answers yes: read by its caller at once. */
  private candidateT = 0;
  /** The nearest hit of the last `findNearest` that found one (fields `HitField`). */
  private readonly hit = new Float64Array(HIT_FIELDS);
  /** The object-space point `surfaceColour` and `worldNormal` evaluate (3). */
  private readonly point = new Float64Array(3);
  /** The result of `surfaceColour` (fields `SurfaceField`). */
  private readonly surface = new Float64Array(4);
  /** The unit world normal of the last `worldNormal` (3). */
  private readonly normal = new Float64Array(3);
  red = 0;
  green = 0;
  blue = 0;
  /** The drawn item the last camera ray hit first, or −1: the image's item id of its sample. */
  cameraItem = -1;
  /**
   * The buffer sample and random ray (0: the centre ray) of the camera ray being traced, set by
   * its caller: with the scene seed they seed the turn of each soft light's sample pattern.
   */
  sampleX = 0;
  sampleY = 0;
  sampleRay = 0;

  /** The refracting items the current ray is inside (offsets), in the order entered; `mediaCount` are used. */
  private readonly media = new Int32Array(MEDIUM_STACK_DEPTH);
  private mediaCount = 0;
  /** The record of `refract` (fields `RefractionField`). */
  private readonly refraction = new Float64Array(REFRACTION_FIELDS);
  /** The record of `discPoint` (fields `DiscField`). */
  private readonly disc = new Float64Array(DISC_FIELDS);
  /** The lit point `visibleShare` looks from (3), and its answer. */
  private readonly litPoint = new Float64Array(3);
  private visibleShareOfLight = 0;

  readonly rays: RayCounts = { camera: 0, shadow: 0, reflected: 0, transmitted: 0 };

  constructor(packed: PackedScene) {
    const views = sceneViews(packed);
    this.items = views.items;
    this.lights = views.lights;
    this.texels = views.texels;
    this.textureInfo = views.textures;
    const g = views.header;
    this.bvhNodes = views.nodes;
    this.bvhItems = views.leaves;
    this.unboundedItems = views.unbounded;
    this.meshRecords = views.meshes;
    const data = views.meshData;
    this.meshNumbers = new Float64Array(data.buffer, data.byteOffset, data.byteLength >> 3);
    this.meshWords = new Int32Array(data.buffer, data.byteOffset, data.byteLength >> 2);
    this.lightCount = g[Header.LightCount];
    this.maxBounces = g[Header.MaxBounces];
    this.rayTreeLimit = g[Header.RayTreeLimit];
    this.ambientR = g[Header.Ambient];
    this.ambientG = g[Header.Ambient + 1];
    this.ambientB = g[Header.Ambient + 2];
    this.seed = g[Header.Seed] | 0;
    this.stack = new Float64Array((this.maxBounces + 1) * 6);
    this.lastBlocker = new Int32Array(this.lightCount).fill(-1);
    this.cameraRay = this.stack.subarray(0, 6);
  }

  /** Where a caller writes a camera ray (origin, unit direction) before `traceCameraRay`. */
  readonly cameraRay: Float64Array;

  /** Traces the ray in `cameraRay`; the colour lands in `red`, `green`, `blue`. */
  traceCameraRay(): void {
    this.rays.camera++;
    this.treeRays = 0;
    this.mediaCount = 0;
    this.trace(0);
  }

  /**
   * Writes the hit record for the kept candidate (`limitItem` at `limitT`): the world ray in `ray`
   * moved into the item's object space (the very expressions of its hit test), and the
   * object-space point. (It reads the candidate from fields: a double passed as an argument would
   * be boxed.)
   */
  private recordHit(): void {
    const at = this.limitItem;
    const t = this.limitT;
    const m = this.items;
    const ray = this.ray;
    const hit = this.hit;
    const ox = ray[0], oy = ray[1], oz = ray[2], dx = ray[3], dy = ray[4], dz = ray[5];
    const b = at + ItemField.ObjectFromWorld;
    const pox = m[b] * ox + m[b + 1] * oy + m[b + 2] * oz + m[b + 3];
    const poy = m[b + 4] * ox + m[b + 5] * oy + m[b + 6] * oz + m[b + 7];
    const poz = m[b + 8] * ox + m[b + 9] * oy + m[b + 10] * oz + m[b + 11];
    const pdx = m[b] * dx + m[b + 1] * dy + m[b + 2] * dz;
    const pdy = m[b + 4] * dx + m[b + 5] * dy + m[b + 6] * dz;
    const pdz = m[b + 8] * dx + m[b + 9] * dy + m[b + 10] * dz;
    hit[HitField.Item] = at;
    hit[HitField.T] = t;
    hit[HitField.ObjectOrigin] = pox;
    hit[HitField.ObjectOrigin + 1] = poy;
    hit[HitField.ObjectOrigin + 2] = poz;
    hit[HitField.ObjectDirection] = pdx;
    hit[HitField.ObjectDirection + 1] = pdy;
    hit[HitField.ObjectDirection + 2] = pdz;
    hit[HitField.Point] = pox + t * pdx;
    hit[HitField.Point + 1] = poy + t * pdy;
    hit[HitField.Point + 2] = poz + t * pdz;
    hit[HitField.Triangle] = this.keptTriangle;
    hit[HitField.Weights] = this.keptWeights[0];
    hit[HitField.Weights + 1] = this.keptWeights[1];
    hit[HitField.Weights + 2] = this.keptWeights[2];
  }

  /**
   * Whether the ray in `ray` hits item `at` closer than `limitT`; the distance goes to
   * `candidateT`, and nothing else is computed. Roots are tried nearest first; one counts when 0 < t < limitT,
   * its object-space point lies inside the limits (bounds inclusive) and, for a portal, inside
   * its ellipse. A root on a texel of alpha 0 misses the item altogether (its far root is not
   * tried). Everything stays in locals until a root counts: this is the innermost loop.
   */
  private intersectItem(at: number): boolean {
    const m = this.items;
    // A see-through refracting item lets a shadow ray through (its light bends, which a shadow
    // ray does not follow; no caustics): otherwise glass and water would cast full shadows.
    if (this.anyHit && m[at + ItemField.RefractIndex] > 0 && m[at + ItemField.Opacity] < 1) return false;
    const ray = this.ray;
    const ox = ray[0], oy = ray[1], oz = ray[2], dx = ray[3], dy = ray[4], dz = ray[5];
    if (m[at + ItemField.WorldSphere] !== 0) {
      // A plain sphere, in world space: |o + t·d − c|² = R², with |d| = 1.
      const cx = ox - m[at + ItemField.WorldCentre], cy = oy - m[at + ItemField.WorldCentre + 1], cz = oz - m[at + ItemField.WorldCentre + 2];
      const half = cx * dx + cy * dy + cz * dz;
      const discriminant = half * half - (cx * cx + cy * cy + cz * cz - m[at + ItemField.WorldRadiusSquared]);
      if (discriminant < 0) return false;
      const root = Math.sqrt(discriminant);
      const limitT = this.limitT;
      let t = -half - root;
      if (!(t > 0 && (t < limitT || (t === limitT && at < this.limitItem)))) {
        t = -half + root;
        if (!(t > 0 && (t < limitT || (t === limitT && at < this.limitItem)))) return false;
      }
      this.candidateT = t;
      return true;
    }
    const o = at + ItemField.ObjectFromWorld;
    const shape = m[at + ItemField.Shape];
    if (shape === ShapeTag.Mesh) return this.intersectMesh(at);
    const limitT = this.limitT;
    // The object-space z row first: a plane or portal is decided on it alone, mostly as a miss.
    const pz = m[o + 8] * ox + m[o + 9] * oy + m[o + 10] * oz + m[o + 11];
    const vz = m[o + 8] * dx + m[o + 9] * dy + m[o + 10] * dz;
    const flat = shape === ShapeTag.Plane || shape === ShapeTag.Portal;
    // Both start as numbers: a variable that may hold undefined would box every value it takes.
    let near = -1;
    let far = -1;
    if (flat) {
      if (vz === 0) return false;
      near = -pz / vz;
      if (!(near > 0 && (near < limitT || (near === limitT && at < this.limitItem)))) return false;
    }
    const px = m[o] * ox + m[o + 1] * oy + m[o + 2] * oz + m[o + 3];
    const py = m[o + 4] * ox + m[o + 5] * oy + m[o + 6] * oz + m[o + 7];
    const vx = m[o] * dx + m[o + 1] * dy + m[o + 2] * dz;
    const vy = m[o + 4] * dx + m[o + 5] * dy + m[o + 6] * dz;
    if (!flat) {
      // Coefficients of a·t² + b·t + c = 0 for the quadric in object space.
      let a: number, b: number, c: number;
      if (shape === ShapeTag.Sphere) {
        a = vx * vx + vy * vy + vz * vz;
        b = 2 * (px * vx + py * vy + pz * vz);
        c = px * px + py * py + pz * pz - m[at + ItemField.RadiusSquared];
      } else if (shape === ShapeTag.Cylinder) {
        a = vx * vx + vy * vy;
        b = 2 * (px * vx + py * vy);
        c = px * px + py * py - m[at + ItemField.RadiusSquared];
      } else {
        const k = m[at + ItemField.Radius];
        a = vx * vx + vy * vy - k * vz * vz;
        b = 2 * (px * vx + py * vy - k * pz * vz);
        c = px * px + py * py - k * pz * pz;
      }
      if (Math.abs(a) < LINEAR_EPSILON) {
        if (b === 0) return false;
        near = -c / b;
      } else {
        const discriminant = b * b - 4 * a * c;
        if (discriminant < 0) return false;
        const root = Math.sqrt(discriminant);
        const t1 = (-b - root) / (2 * a);
        const t2 = (-b + root) / (2 * a);
        // With a < 0 (a cone seen steeply) the roots come out swapped.
        near = t1 < t2 ? t1 : t2;
        far = t1 < t2 ? t2 : t1;
      }
    }
    const axes = m[at + ItemField.LimitAxes];
    const l = at + ItemField.Limits;
    let t = -1;
    for (let attempt = 0; attempt < 2; attempt++) {
      const candidate = attempt === 0 ? near : far;
      if (!(candidate > 0 && (candidate < limitT || (candidate === limitT && at < this.limitItem)))) continue;
      const x = px + candidate * vx;
      const y = py + candidate * vy;
      const z = pz + candidate * vz;
      if (shape === ShapeTag.Portal && m[at + ItemField.RadiusSquared] - (x * x + 2 * y * y) < 0) continue;
      if (axes !== 0) {
        if ((axes & 1) !== 0 && (x < m[l] || x > m[l + 1])) continue;
        if ((axes & 2) !== 0 && (y < m[l + 2] || y > m[l + 3])) continue;
        if ((axes & 4) !== 0 && (z < m[l + 4] || z > m[l + 5])) continue;
      }
      t = candidate;
      break;
    }
    if (t < 0) return false;
    if (m[at + ItemField.TextureHasHoles] !== 0) {
      this.point[0] = px + t * vx;
      this.point[1] = py + t * vy;
      this.point[2] = pz + t * vz;
      this.surfaceColour(at, shape, true);
      if (this.surface[SurfaceField.Alpha] === 0) return false;
    }
    this.candidateT = t;
    return true;
  }

  /**
   * Whether the ray in `ray` hits a triangle of mesh item `at` that counts (as `intersectItem`
   * says), walking the mesh's own hierarchy in object space; the distance goes to `candidateT`,
   * and for a nearest-hit query the triangle and its barycentric weights to `keptTriangle` and
   * `keptWeights`. The
   * ray goes into object space as for every shape (its direction not renormalised), so the
   * object-space t is the world t. Among triangles at one distance the first packed wins, as
   * items do, so the walk's order never shows. A triangle outside the limits or on a texture hole
   * does not count, and the walk goes on. An any-hit query stops at the first that counts.
   *
   * The ray–triangle test is the watertight one of Woop, Benthin and Wald (2013): the vertices
   * go into a space where the ray is the +z axis from the origin (axes permuted so the ray's
   * largest component is z, then sheared), where a hit is the origin lying inside the triangle's
   * 2D projection. Each vertex's transform depends on the vertex and the ray alone, and the edge
   * function of an edge is the exact negation of itself walked the other way, so a ray through an
   * edge or vertex shared by triangles has a sign every one of them agrees on: it is inside one
   * of them, or on the edge, where a zero counts as inside (hit twice, never zero times).
   */
  private intersectMesh(at: number): boolean {
    const m = this.items;
    const mesh = m[at + ItemField.Mesh];
    if (mesh < 0) return false;
    const record = mesh * MESH_STRIDE;
    const records = this.meshRecords;
    if (records[record + MeshField.NodeCount] === 0) return false;
    const numbers = this.meshNumbers;
    const words = this.meshWords;
    const nodes = records[record + MeshField.NodesAt] / 8;
    const vertices = records[record + MeshField.VerticesAt] / 8;
    const triangles = records[record + MeshField.TrianglesAt] / 4;
    const ray = this.ray;
    const ox = ray[0], oy = ray[1], oz = ray[2], dx = ray[3], dy = ray[4], dz = ray[5];
    // The ray in object space, with the very expressions of `recordHit`.
    const b = at + ItemField.ObjectFromWorld;
    const px = m[b] * ox + m[b + 1] * oy + m[b + 2] * oz + m[b + 3];
    const py = m[b + 4] * ox + m[b + 5] * oy + m[b + 6] * oz + m[b + 7];
    const pz = m[b + 8] * ox + m[b + 9] * oy + m[b + 10] * oz + m[b + 11];
    const vx = m[b] * dx + m[b + 1] * dy + m[b + 2] * dz;
    const vy = m[b + 4] * dx + m[b + 5] * dy + m[b + 6] * dz;
    const vz = m[b + 8] * dx + m[b + 9] * dy + m[b + 10] * dz;
    // The permutation: kz the axis of the largest |component|, kx, ky the next two (swapped for a
    // negative kz, which keeps the winding; no face is culled, so it only fixes the signs).
    const ax = Math.abs(vx), ay = Math.abs(vy), az = Math.abs(vz);
    const kz = ax >= ay ? (ax >= az ? 0 : 2) : ay >= az ? 1 : 2;
    let kx = kz === 2 ? 0 : kz + 1;
    let ky = kx === 2 ? 0 : kx + 1;
    const dkz = kz === 0 ? vx : kz === 1 ? vy : vz;
    if (dkz < 0) {
      const swap = kx;
      kx = ky;
      ky = swap;
    }
    const dkx = kx === 0 ? vx : kx === 1 ? vy : vz;
    const dky = ky === 0 ? vx : ky === 1 ? vy : vz;
    const okx = kx === 0 ? px : kx === 1 ? py : pz;
    const oky = ky === 0 ? px : ky === 1 ? py : pz;
    const okz = kz === 0 ? px : kz === 1 ? py : pz;
    const shearX = dkx / dkz, shearY = dky / dkz, shearZ = 1 / dkz;

    const anyHit = this.anyHit;
    const tieItem = at < this.limitItem;
    const axes = m[at + ItemField.LimitAxes];
    const l = at + ItemField.Limits;
    const holes = m[at + ItemField.TextureHasHoles] !== 0;
    let bestT = this.limitT;
    let bestTriangle = -1;
    let bestU = 0, bestV = 0, bestW = 0, bestDet = 1;

    const ix = 1 / vx, iy = 1 / vy, iz = 1 / vz;
    const stack = this.meshStack;
    let top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const node = stack[--top];
      const n = nodes + node * NODE_STRIDE;
      let enter = 0;
      let leave = bestT;
      let t1 = (numbers[n + NodeField.Min] - px) * ix, t2 = (numbers[n + NodeField.Max] - px) * ix;
      if (t1 > t2) { const swap = t1; t1 = t2; t2 = swap; }
      if (t1 > enter) enter = t1;
      if (t2 < leave) leave = t2;
      t1 = (numbers[n + NodeField.Min + 1] - py) * iy; t2 = (numbers[n + NodeField.Max + 1] - py) * iy;
      if (t1 > t2) { const swap = t1; t1 = t2; t2 = swap; }
      if (t1 > enter) enter = t1;
      if (t2 < leave) leave = t2;
      t1 = (numbers[n + NodeField.Min + 2] - pz) * iz; t2 = (numbers[n + NodeField.Max + 2] - pz) * iz;
      if (t1 > t2) { const swap = t1; t1 = t2; t2 = swap; }
      if (t1 > enter) enter = t1;
      if (t2 < leave) leave = t2;
      if (enter > leave) continue;
      const kind = numbers[n + NodeField.Kind];
      const next = numbers[n + NodeField.Next];
      if (kind < 0) {
        const axis = -1 - kind;
        const lowerFirst = (axis === 0 ? vx : axis === 1 ? vy : vz) >= 0;
        stack[top++] = lowerFirst ? next : node + 1;
        stack[top++] = lowerFirst ? node + 1 : next;
        continue;
      }
      for (let triangle = next; triangle < next + kind; triangle++) {
        const corners = triangles + triangle * 3;
        const va = vertices + words[corners] * 3, vb = vertices + words[corners + 1] * 3, vc = vertices + words[corners + 2] * 3;
        const aKz = numbers[va + kz] - okz, bKz = numbers[vb + kz] - okz, cKz = numbers[vc + kz] - okz;
        const aX = numbers[va + kx] - okx - shearX * aKz, aY = numbers[va + ky] - oky - shearY * aKz;
        const bX = numbers[vb + kx] - okx - shearX * bKz, bY = numbers[vb + ky] - oky - shearY * bKz;
        const cX = numbers[vc + kx] - okx - shearX * cKz, cY = numbers[vc + ky] - oky - shearY * cKz;
        const u = cX * bY - cY * bX;
        const v = aX * cY - aY * cX;
        const w = bX * aY - bY * aX;
        if ((u < 0 || v < 0 || w < 0) && (u > 0 || v > 0 || w > 0)) continue;
        const det = u + v + w;
        if (det === 0) continue;
        const t = (u * (shearZ * aKz) + v * (shearZ * bKz) + w * (shearZ * cKz)) / det;
        if (!(t > 0 && (t < bestT || (t === bestT && (bestTriangle < 0 ? tieItem : triangle < bestTriangle))))) continue;
        if (axes !== 0) {
          const x = px + t * vx, y = py + t * vy, z = pz + t * vz;
          if ((axes & 1) !== 0 && (x < m[l] || x > m[l + 1])) continue;
          if ((axes & 2) !== 0 && (y < m[l + 2] || y > m[l + 3])) continue;
          if ((axes & 4) !== 0 && (z < m[l + 4] || z > m[l + 5])) continue;
        }
        if (holes) {
          this.point[0] = px + t * vx;
          this.point[1] = py + t * vy;
          this.point[2] = pz + t * vz;
          this.surfaceTriangle = triangle;
          this.surfaceWeights[0] = u / det;
          this.surfaceWeights[1] = v / det;
          this.surfaceWeights[2] = w / det;
          this.surfaceColour(at, ShapeTag.Mesh, true);
          if (this.surface[SurfaceField.Alpha] === 0) continue;
        }
        bestT = t;
        bestTriangle = triangle;
        bestU = u; bestV = v; bestW = w; bestDet = det;
        if (anyHit) break;
      }
      if (anyHit && bestTriangle >= 0) break;
    }
    if (bestTriangle < 0) return false;
    this.candidateT = bestT;
    if (!anyHit) {
      this.keptTriangle = bestTriangle;
      this.keptWeights[0] = bestU / bestDet;
      this.keptWeights[1] = bestV / bestDet;
      this.keptWeights[2] = bestW / bestDet;
    }
    return true;
  }

  /**
   * The texture fractions (u, v in [0, 1] of the image, v from the top) of mesh item `at` at
   * `surfaceTriangle` into `meshFractions`, from its vertices' texture coordinates blended by
   * `surfaceWeights`; false when its mesh has none packed (then it maps as a sphere does).
   */
  private meshTextureFractions(at: number): boolean {
    const record = this.items[at + ItemField.Mesh] * MESH_STRIDE;
    const uvsAt = this.meshRecords[record + MeshField.UvsAt];
    if (uvsAt < 0) return false;
    const numbers = this.meshNumbers;
    const uvs = uvsAt / 8;
    const corners = this.meshRecords[record + MeshField.TrianglesAt] / 4 + this.surfaceTriangle * 3;
    const a = uvs + this.meshWords[corners] * 2, b = uvs + this.meshWords[corners + 1] * 2, c = uvs + this.meshWords[corners + 2] * 2;
    const w = this.surfaceWeights;
    this.meshFractions[0] = w[0] * numbers[a] + w[1] * numbers[b] + w[2] * numbers[c];
    // OBJ's v runs up the image, the texel rows down it.
    this.meshFractions[1] = 1 - (w[0] * numbers[a + 1] + w[1] * numbers[b + 1] + w[2] * numbers[c + 1]);
    return true;
  }

  /**
   * Finds the nearest hit along the ray in `ray` and writes the hit record for it. Returns whether
   * there is one.
   */
  private findNearest(): boolean {
    this.anyHit = false;
    this.limitT = Infinity;
    this.limitItem = -1;
    const unbounded = this.unboundedItems;
    for (let i = 0; i < unbounded.length; i++) this.tryNearest(unbounded[i] * ITEM_STRIDE);
    if (this.bvhNodes.length > 0) this.walkBvh(false);
    if (this.limitItem < 0) return false;
    this.recordHit();
    return true;
  }

  /** Tests item `at` and, when it is the nearest so far, makes it the one to beat. */
  private tryNearest(at: number): void {
    if (!this.intersectItem(at)) return;
    this.limitT = this.candidateT;
    this.limitItem = at;
  }

  /** Whether anything lies on the ray in `ray` closer than `limitT` (an any-hit query). */
  private occluded(light: number): boolean {
    this.rays.shadow++;
    this.anyHit = true;
    this.limitItem = -1;
    // Neighbouring shadow rays towards one light are mostly stopped by the same item: ask it first.
    const cached = this.lastBlocker[light];
    if (cached >= 0 && this.intersectItem(cached)) return true;
    const unbounded = this.unboundedItems;
    for (let i = 0; i < unbounded.length; i++) {
      const at = unbounded[i] * ITEM_STRIDE;
      if (at !== cached && this.intersectItem(at)) {
        this.lastBlocker[light] = at;
        return true;
      }
    }
    return this.bvhNodes.length > 0 && this.walkBvh(true, light);
  }

  /**
   * Visits the BVH nodes whose box the ray in `ray` enters before `limitT`, nearer child first,
   * testing their items: for the nearest hit (`tryNearest`), or until the first hit when
   * `anyHit`. Returns whether an any-hit query was answered yes.
   */
  private walkBvh(anyHit: boolean, light = -1): boolean {
    const nodes = this.bvhNodes;
    const leafItems = this.bvhItems;
    const stack = this.bvhStack;
    const ray = this.ray;
    const ox = ray[0], oy = ray[1], oz = ray[2];
    // Reciprocal directions for the slab test; a zero component gives ±Infinity, and a NaN from
    // 0·Infinity compares false below, which leaves that axis out.
    const ix = 1 / ray[3], iy = 1 / ray[4], iz = 1 / ray[5];
    let top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const node = stack[--top];
      const b = node * NODE_STRIDE;
      let enter = 0;
      let leave = this.limitT;
      let t1 = (nodes[b + NodeField.Min] - ox) * ix, t2 = (nodes[b + NodeField.Max] - ox) * ix;
      if (t1 > t2) { const swap = t1; t1 = t2; t2 = swap; }
      if (t1 > enter) enter = t1;
      if (t2 < leave) leave = t2;
      t1 = (nodes[b + NodeField.Min + 1] - oy) * iy; t2 = (nodes[b + NodeField.Max + 1] - oy) * iy;
      if (t1 > t2) { const swap = t1; t1 = t2; t2 = swap; }
      if (t1 > enter) enter = t1;
      if (t2 < leave) leave = t2;
      t1 = (nodes[b + NodeField.Min + 2] - oz) * iz; t2 = (nodes[b + NodeField.Max + 2] - oz) * iz;
      if (t1 > t2) { const swap = t1; t1 = t2; t2 = swap; }
      if (t1 > enter) enter = t1;
      if (t2 < leave) leave = t2;
      if (enter > leave) continue;
      const kind = nodes[b + NodeField.Kind];
      if (kind > 0) {
        const first = nodes[b + NodeField.Next];
        for (let k = 0; k < kind; k++) {
          const at = leafItems[first + k] * ITEM_STRIDE;
          if (anyHit) {
            if (this.intersectItem(at)) {
              this.lastBlocker[light] = at;
              return true;
            }
          } else {
            this.tryNearest(at);
          }
        }
      } else {
        // The lower child follows its parent; go into the one on the ray's side first.
        const axis = -1 - kind;
        const lowerFirst = ray[3 + axis] >= 0;
        stack[top++] = lowerFirst ? nodes[b + NodeField.Next] : node + 1;
        stack[top++] = lowerFirst ? node + 1 : nodes[b + NodeField.Next];
      }
    }
    return false;
  }

  /**
   * The colour of item `at` at the object-space point in `point`, after texture, checkerboard
   * and noise, into `surface`, with the texel's alpha; `alphaOnly` stops after the texel, which
   * is all that a holed texture's hit test needs (the full colour is for the kept hit only).
   */
  private surfaceColour(at: number, shape: number, alphaOnly = false): void {
    const m = this.items;
    const point = this.point;
    const x = point[0], y = point[1], z = point[2];
    let r = m[at + ItemField.Color];
    let g = m[at + ItemField.Color + 1];
    let b = m[at + ItemField.Color + 2];
    let alpha = 1;
    const texture = m[at + ItemField.Texture];
    const checker = m[at + ItemField.CheckerSize];
    if (texture >= 0 || checker > 0) {
      // Spherical coordinates (shared by sphere, cylinder, cone and a mesh without texture
      // coordinates), as fractions of the image.
      let uFraction = 0, vFraction = 0;
      if (shape === ShapeTag.Mesh && this.meshTextureFractions(at)) {
        uFraction = this.meshFractions[0];
        vFraction = this.meshFractions[1];
      } else if (shape !== ShapeTag.Plane && shape !== ShapeTag.Portal) {
        const length = Math.sqrt(x * x + y * y + z * z);
        const qx = length > 0 ? x / length : 0;
        const qy = length > 0 ? y / length : 0;
        const qz = length > 0 ? z / length : 1;
        const phi = Math.acos(clampUnit(qz));
        const sinPhi = Math.sin(phi);
        const theta = sinPhi > 0 ? Math.acos(clampUnit(qy / sinPhi)) / (2 * Math.PI) : 0;
        uFraction = qx > 0 ? 1 - theta : theta;
        vFraction = phi / Math.PI;
      }
      if (texture >= 0) {
        const info = texture * TEXTURE_STRIDE;
        const width = this.textureInfo[info + TextureField.Width];
        const height = this.textureInfo[info + TextureField.Height];
        const u = shape === ShapeTag.Plane || shape === ShapeTag.Portal ? width / 2 - y : width * uFraction;
        const v = shape === ShapeTag.Plane || shape === ShapeTag.Portal ? height / 2 - x : height * vFraction;
        const scale = m[at + ItemField.TextureScale];
        // The coefficient skips texels rather than resampling.
        let tx = Math.floor(Math.floor(u) * scale);
        let ty = Math.floor(Math.floor(v) * scale);
        let inside = true;
        if (m[at + ItemField.TextureRepeat] !== 0) {
          tx = floorMod(tx, width);
          ty = floorMod(ty, height);
        }
        // Also false for a NaN coordinate, which a repeat leaves NaN.
        inside = tx >= 0 && tx < width && ty >= 0 && ty < height;
        if (inside) {
          const texel = (this.textureInfo[info + TextureField.FirstTexel] + ty * width + tx) * 4;
          r = this.texels[texel] / 255;
          g = this.texels[texel + 1] / 255;
          b = this.texels[texel + 2] / 255;
          alpha = this.texels[texel + 3] / 255;
        }
      }
      if (alphaOnly) {
        this.surface[SurfaceField.Alpha] = alpha;
        return;
      }
      if (checker > 0) {
        const u = shape === ShapeTag.Plane || shape === ShapeTag.Portal ? CHECKER_IMAGE_SIDE / 2 - y : CHECKER_IMAGE_SIDE * uFraction;
        const v = shape === ShapeTag.Plane || shape === ShapeTag.Portal ? CHECKER_IMAGE_SIDE / 2 - x : CHECKER_IMAGE_SIDE * vFraction;
        if (floorMod(u / checker, 1) > 0.5 === floorMod(v / checker, 1) > 0.5) {
          r = m[at + ItemField.Color2];
          g = m[at + ItemField.Color2 + 1];
          b = m[at + ItemField.Color2 + 2];
        } else {
          r = m[at + ItemField.Color];
          g = m[at + ItemField.Color + 1];
          b = m[at + ItemField.Color + 2];
        }
      }
    }
    const noiseMode = m[at + ItemField.NoiseMode];
    if (noiseMode !== 0) {
      const octaves = m[at + ItemField.NoiseOctaves];
      const persistence = m[at + ItemField.NoisePersistence];
      let frequency = m[at + ItemField.NoiseFrequency];
      let weight = 1;
      let n = 0;
      const probe = this.noisePoint;
      for (let i = 0; i < octaves; i++) {
        probe[0] = frequency * x;
        probe[1] = frequency * y;
        probe[2] = frequency * z;
        noise3(probe);
        n += weight * probe[3];
        weight *= persistence;
        frequency *= 2;
      }
      if (noiseMode === NoiseTag.Rings) n = 20 * n - Math.floor(20 * n);
      else if (noiseMode === NoiseTag.Cosine) n = Math.cos(n);
      const share = (clampUnit(n) + 1) / 2;
      r += (m[at + ItemField.Color2] - r) * share;
      g += (m[at + ItemField.Color2 + 1] - g) * share;
      b += (m[at + ItemField.Color2 + 2] - b) * share;
    }
    const surface = this.surface;
    surface[SurfaceField.R] = r;
    surface[SurfaceField.G] = g;
    surface[SurfaceField.B] = b;
    surface[SurfaceField.Alpha] = alpha;
  }

  /**
   * The unit world normal of item `at` at the hit record's object-space point into `normal`: the
   * object-space normal goes out through worldFromObject as a direction, then is normalised. A
   * plane's faces the hit's ray.
   */
  private worldNormal(at: number, shape: number): void {
    if (shape === ShapeTag.Mesh) return this.meshWorldNormal(at);
    const m = this.items;
    const hit = this.hit;
    const x = hit[HitField.Point], y = hit[HitField.Point + 1], z = hit[HitField.Point + 2];
    let nx: number, ny: number, nz: number;
    switch (shape) {
      case ShapeTag.Plane:
        nx = 0; ny = 0; nz = hit[HitField.ObjectDirection + 2] > 0 ? -1 : 1;
        break;
      case ShapeTag.Sphere:
        nx = x; ny = y; nz = z;
        break;
      case ShapeTag.Cylinder:
        nx = x; ny = y; nz = 0;
        break;
      case ShapeTag.Cone: {
        // Exactly the 2012 program's expression (k is the radius key), which its renders show.
        const k = m[at + ItemField.Radius];
        nx = x; ny = y; nz = -z * Math.tan(k * k);
        break;
      }
      default:
        nx = 0; ny = 0; nz = 1;
    }
    const w = at + ItemField.WorldFromObject;
    this.setUnitNormal(
      m[w] * nx + m[w + 1] * ny + m[w + 2] * nz,
      m[w + 4] * nx + m[w + 5] * ny + m[w + 6] * nz,
      m[w + 8] * nx + m[w + 9] * ny + m[w + 10] * nz,
    );
  }

  /**
   * Writes (wx, wy, wz) made unit into `normal`. With no direction to be had (a zero, or a cone of
   * k = 1e308 whose tan(k²) is NaN) the normal is zero, as at a point where it vanishes, rather
   * than NaN in every colour it touches.
   */
  private setUnitNormal(wx: number, wy: number, wz: number): void {
    const length = Math.sqrt(wx * wx + wy * wy + wz * wz);
    if (length > 0 && length < Infinity) {
      wx /= length; wy /= length; wz /= length;
    } else {
      wx = 0; wy = 0; wz = 0;
    }
    this.normal[0] = wx;
    this.normal[1] = wy;
    this.normal[2] = wz;
  }

  /**
   * The unit world normal of mesh item `at` at the hit record's triangle into `normal`: the
   * triangle's own (geometric) normal, or with `smooth` its vertex normals blended by the hit's
   * barycentric weights, turned to face the ray (by the geometric normal) and taken to world space
   * through the inverse transpose of worldFromObject (the transpose of objectFromWorld), which
   * keeps it normal to the surface under any affine transform.
   */
  private meshWorldNormal(at: number): void {
    const m = this.items;
    const hit = this.hit;
    const record = m[at + ItemField.Mesh] * MESH_STRIDE;
    const records = this.meshRecords;
    const numbers = this.meshNumbers;
    const words = this.meshWords;
    const vertices = records[record + MeshField.VerticesAt] / 8;
    const corners = records[record + MeshField.TrianglesAt] / 4 + hit[HitField.Triangle] * 3;
    const ia = words[corners], ib = words[corners + 1], ic = words[corners + 2];
    const a = vertices + ia * 3, b = vertices + ib * 3, c = vertices + ic * 3;
    const e1x = numbers[b] - numbers[a], e1y = numbers[b + 1] - numbers[a + 1], e1z = numbers[b + 2] - numbers[a + 2];
    const e2x = numbers[c] - numbers[a], e2y = numbers[c + 1] - numbers[a + 1], e2z = numbers[c + 2] - numbers[a + 2];
    let nx = e1y * e2z - e1z * e2y;
    let ny = e1z * e2x - e1x * e2z;
    let nz = e1x * e2y - e1y * e2x;
    const odx = hit[HitField.ObjectDirection], ody = hit[HitField.ObjectDirection + 1], odz = hit[HitField.ObjectDirection + 2];
    const facing = nx * odx + ny * ody + nz * odz > 0 ? -1 : 1;
    this.meshFacing = facing;
    if (m[at + ItemField.Smooth] !== 0) {
      const normals = records[record + MeshField.NormalsAt] / 8;
      const na = normals + ia * 3, nb = normals + ib * 3, nc = normals + ic * 3;
      const w0 = hit[HitField.Weights], w1 = hit[HitField.Weights + 1], w2 = hit[HitField.Weights + 2];
      const bx = w0 * numbers[na] + w1 * numbers[nb] + w2 * numbers[nc];
      const by = w0 * numbers[na + 1] + w1 * numbers[nb + 1] + w2 * numbers[nc + 1];
      const bz = w0 * numbers[na + 2] + w1 * numbers[nb + 2] + w2 * numbers[nc + 2];
      // Near a silhouette the blend can face away from the ray while the triangle faces it; there
      // the triangle's own normal is kept, so that the normal always lies on the ray's side of the
      // triangle (refraction tells entering from leaving by it, and a light behind it stays dark).
      if (facing * (bx * odx + by * ody + bz * odz) < 0) {
        nx = bx; ny = by; nz = bz;
      }
    }
    nx *= facing; ny *= facing; nz *= facing;
    const o = at + ItemField.ObjectFromWorld;
    this.setUnitNormal(
      m[o] * nx + m[o + 4] * ny + m[o + 8] * nz,
      m[o + 1] * nx + m[o + 5] * ny + m[o + 9] * nz,
      m[o + 2] * nx + m[o + 6] * ny + m[o + 10] * nz,
    );
  }

  /**
   * The share of light `light` (a disc, size > 0) that reaches the point in `litPoint`, into
   * `visibleShareOfLight`: `samples` shadow rays go to spread points of the disc (`discPoint`),
   * which faces the point, and the share is the fraction not blocked. Blockers are as for a point
   * light (`intersectItem`: any hit but a see-through refracting item). The pattern's turn is a
   * hash of the scene seed, the sample, the camera ray, the light and the hit's place in the ray's
   * tree, so every tracer draws the same points.
   */
  private visibleShare(light: number): void {
    const lights = this.lights;
    const l = light * LIGHT_STRIDE;
    const lit = this.litPoint;
    const px = lit[0], py = lit[1], pz = lit[2];
    const cx = lights[l + LightField.Position], cy = lights[l + LightField.Position + 1], cz = lights[l + LightField.Position + 2];
    let wx = cx - px, wy = cy - py, wz = cz - pz;
    const centreDistance = Math.sqrt(wx * wx + wy * wy + wz * wz);
    wx /= centreDistance; wy /= centreDistance; wz /= centreDistance;
    // Two unit axes across the direction to the centre: the disc's plane.
    let ax: number, ay: number, az: number;
    if (Math.abs(wx) < 0.9) {
      const length = Math.sqrt(wz * wz + wy * wy);
      ax = 0; ay = wz / length; az = -wy / length;
    } else {
      const length = Math.sqrt(wz * wz + wx * wx);
      ax = -wz / length; ay = 0; az = wx / length;
    }
    const bx = wy * az - wz * ay, by = wz * ax - wx * az, bz = wx * ay - wy * ax;
    const halfSize = lights[l + LightField.Size] / 2;
    const samples = lights[l + LightField.Samples];
    const hash = mix32(this.seed ^ mix32(this.sampleX + mix32(this.sampleY + mix32(this.sampleRay + mix32(light + mix32(this.treeRays ^ SOFT_SHADOW_SALT))))));
    const disc = this.disc;
    disc[DiscField.Count] = samples;
    disc[DiscField.Rotation] = ((hash >>> 0) / 4294967296) * (2 * Math.PI);
    const ray = this.ray;
    let seen = 0;
    for (let k = 0; k < samples; k++) {
      disc[DiscField.Index] = k;
      discPoint(disc);
      const u = halfSize * disc[DiscField.U], v = halfSize * disc[DiscField.V];
      let tlx = cx + u * ax + v * bx - px, tly = cy + u * ay + v * by - py, tlz = cz + u * az + v * bz - pz;
      const distance = Math.sqrt(tlx * tlx + tly * tly + tlz * tlz);
      if (distance === 0) {
        seen++;
        continue;
      }
      tlx /= distance; tly /= distance; tlz /= distance;
      ray[0] = px + SURFACE_OFFSET * tlx;
      ray[1] = py + SURFACE_OFFSET * tly;
      ray[2] = pz + SURFACE_OFFSET * tlz;
      ray[3] = tlx; ray[4] = tly; ray[5] = tlz;
      this.limitT = distance - SURFACE_OFFSET;
      if (!this.occluded(light)) seen++;
    }
    this.visibleShareOfLight = seen / samples;
  }

  /**
   * The share of light `light` that reaches world point (x, y, z), as `trace` would weigh it at a
   * hit there (for tests and tools): 1 or 0 for a point light, the visible fraction of a disc.
   */
  lightVisibility(x: number, y: number, z: number, light: number): number {
    const l = light * LIGHT_STRIDE;
    if (this.lights[l + LightField.Size] > 0) {
      this.litPoint[0] = x; this.litPoint[1] = y; this.litPoint[2] = z;
      this.visibleShare(light);
      return this.visibleShareOfLight;
    }
    let tlx = this.lights[l] - x, tly = this.lights[l + 1] - y, tlz = this.lights[l + 2] - z;
    const lightDistance = Math.sqrt(tlx * tlx + tly * tly + tlz * tlz);
    tlx /= lightDistance; tly /= lightDistance; tlz /= lightDistance;
    this.ray.set([x + SURFACE_OFFSET * tlx, y + SURFACE_OFFSET * tly, z + SURFACE_OFFSET * tlz, tlx, tly, tlz]);
    this.limitT = lightDistance - SURFACE_OFFSET;
    return this.occluded(light) ? 0 : 1;
  }

  /**
   * The nearest hit along a world ray, as an object: for tests and tools, not for per-ray use
   * (it allocates its answer). Null for a miss.
   */
  probe(ox: number, oy: number, oz: number, dx: number, dy: number, dz: number): Probe | null {
    this.ray.set([ox, oy, oz, dx, dy, dz]);
    if (!this.findNearest()) return null;
    const hit = this.hit;
    const at = hit[HitField.Item];
    const t = hit[HitField.T];
    this.worldNormal(at, this.items[at + ItemField.Shape]);
    const mesh = this.items[at + ItemField.Shape] === ShapeTag.Mesh;
    return {
      item: at / ITEM_STRIDE,
      t,
      point: [ox + t * dx, oy + t * dy, oz + t * dz],
      objectPoint: [hit[HitField.Point], hit[HitField.Point + 1], hit[HitField.Point + 2]],
      normal: [this.normal[0], this.normal[1], this.normal[2]],
      triangle: mesh ? hit[HitField.Triangle] : -1,
      weights: mesh ? [hit[HitField.Weights], hit[HitField.Weights + 1], hit[HitField.Weights + 2]] : [0, 0, 0],
    };
  }

  /**
   * Traces the world ray of bounce `depth` (in `stack`, d normalised) into `red`, `green`,
   * `blue`. Intermediate colours are not clamped.
   */
  private trace(depth: number): void {
    const stack = this.stack;
    const base = depth * 6;
    const ox = stack[base], oy = stack[base + 1], oz = stack[base + 2];
    const dx = stack[base + 3], dy = stack[base + 4], dz = stack[base + 5];
    const ray = this.ray;
    ray[0] = ox; ray[1] = oy; ray[2] = oz; ray[3] = dx; ray[4] = dy; ray[5] = dz;
    const found = this.findNearest();
    if (depth === 0) this.cameraItem = found ? this.limitItem / ITEM_STRIDE : -1;
    if (!found) {
      this.red = 0;
      this.green = 0;
      this.blue = 0;
      return;
    }
    const m = this.items;
    const hit = this.hit;
    const at = hit[HitField.Item];
    const t = hit[HitField.T];
    const shape = m[at + ItemField.Shape];
    const lx = hit[HitField.Point], ly = hit[HitField.Point + 1], lz = hit[HitField.Point + 2];
    const odx = hit[HitField.ObjectDirection], ody = hit[HitField.ObjectDirection + 1], odz = hit[HitField.ObjectDirection + 2];

    this.worldNormal(at, shape);
    const wnx = this.normal[0], wny = this.normal[1], wnz = this.normal[2];

    this.point[0] = lx;
    this.point[1] = ly;
    this.point[2] = lz;
    this.surfaceTriangle = hit[HitField.Triangle];
    this.surfaceWeights[0] = hit[HitField.Weights];
    this.surfaceWeights[1] = hit[HitField.Weights + 1];
    this.surfaceWeights[2] = hit[HitField.Weights + 2];
    this.surfaceColour(at, shape);
    const surface = this.surface;
    const cr = surface[SurfaceField.R], cg = surface[SurfaceField.G], cb = surface[SurfaceField.B];
    let opacity = m[at + ItemField.Opacity] * surface[SurfaceField.Alpha];

    // Where light is gathered from: the hit, or for a portal the exit point on its partner.
    let px = ox + t * dx, py = oy + t * dy, pz = oz + t * dz;
    let exitDX = 0, exitDY = 0, exitDZ = 0;
    if (shape === ShapeTag.Portal) {
      const partner = m[at + ItemField.PortalPartner] * ITEM_STRIDE;
      const b = partner + ItemField.WorldFromObject;
      px = m[b] * lx + m[b + 1] * ly + m[b + 2] * lz + m[b + 3];
      py = m[b + 4] * lx + m[b + 5] * ly + m[b + 6] * lz + m[b + 7];
      pz = m[b + 8] * lx + m[b + 9] * ly + m[b + 10] * lz + m[b + 11];
      exitDX = m[b] * odx + m[b + 1] * ody + m[b + 2] * odz;
      exitDY = m[b + 4] * odx + m[b + 5] * ody + m[b + 6] * odz;
      exitDZ = m[b + 8] * odx + m[b + 9] * ody + m[b + 10] * odz;
      const exitLength = Math.sqrt(exitDX * exitDX + exitDY * exitDY + exitDZ * exitDZ);
      exitDX /= exitLength; exitDY /= exitLength; exitDZ /= exitLength;
      // The rim: opaque at the ellipse's edge, clear towards its middle.
      const inside = m[at + ItemField.RadiusSquared] - lx * lx - 2 * ly * ly;
      opacity = 1 - m[at + ItemField.Opacity] * (1 - Math.exp(-inside / PORTAL_RIM_FALLOFF));
    }

    // Direct light: every light not in shadow.
    let r: number, g: number, b: number;
    if (this.lightCount > 0) {
      r = 0; g = 0; b = 0;
      const intensity = m[at + ItemField.Intensity];
      const brightness = m[at + ItemField.Brightness];
      for (let i = 0; i < this.lightCount; i++) {
        const l = i * LIGHT_STRIDE;
        const lp = l + LightField.Position;
        let tlx = this.lights[lp] - px, tly = this.lights[lp + 1] - py, tlz = this.lights[lp + 2] - pz;
        const lightDistance = Math.sqrt(tlx * tlx + tly * tly + tlz * tlz);
        if (lightDistance === 0) continue;
        tlx /= lightDistance; tly /= lightDistance; tlz /= lightDistance;
        ray[0] = px + SURFACE_OFFSET * tlx;
        ray[1] = py + SURFACE_OFFSET * tly;
        ray[2] = pz + SURFACE_OFFSET * tlz;
        ray[3] = tlx; ray[4] = tly; ray[5] = tlz;
        this.limitT = lightDistance - SURFACE_OFFSET;
        let lambert: number;
        if (this.lights[l + LightField.Size] === 0) {
          if (this.occluded(i)) continue;
          lambert = Math.abs(wnx * tlx + wny * tly + wnz * tlz) * intensity;
        } else {
          // A disc: the point light's Lambert term, towards its centre, times the share seen.
          this.litPoint[0] = px; this.litPoint[1] = py; this.litPoint[2] = pz;
          this.visibleShare(i);
          const share = this.visibleShareOfLight;
          if (share === 0) continue;
          lambert = Math.abs(wnx * tlx + wny * tly + wnz * tlz) * intensity * share;
        }
        r += lambert * (cr + brightness) * this.lights[l + LightField.Color];
        g += lambert * (cg + brightness) * this.lights[l + LightField.Color + 1];
        b += lambert * (cb + brightness) * this.lights[l + LightField.Color + 2];
      }
    } else {
      r = cr; g = cg; b = cb;
    }
    r += cr * this.ambientR;
    g += cg * this.ambientG;
    b += cb * this.ambientB;

    if (depth < this.maxBounces) {
      const next = base + 6;
      const refractIndex = m[at + ItemField.RefractIndex];
      if (opacity < 1 && refractIndex > 0) {
        // Bent through the surface, with a Fresnel share reflected. The outward normal tells
        // entering from leaving: a sphere's, cylinder's or cone's normal points out; a plane's
        // faces the ray, and its object-space +z side is the outside; a mesh's faces the ray, and
        // its winding tells the outside (`meshFacing`).
        const flip = shape === ShapeTag.Plane && odz > 0 ? -1 : shape === ShapeTag.Mesh ? this.meshFacing : 1;
        const onx = flip * wnx, ony = flip * wny, onz = flip * wnz;
        const entering = dx * onx + dy * ony + dz * onz < 0;
        // The normal on the side the ray comes from.
        const fnx = entering ? onx : -onx, fny = entering ? ony : -ony, fnz = entering ? onz : -onz;
        // The medium stack: the ray is in its innermost (last entered) item, or in air (index 1).
        // Entering pushes the item; leaving takes it out, or when the ray never entered it (it
        // began inside, or the item is one face of a slab) the medium the ray is in.
        const media = this.media;
        const count = this.mediaCount;
        let position = -1;
        for (let k = count - 1; k >= 0; k--) {
          if (media[k] === at) {
            position = k;
            break;
          }
        }
        if (!entering && position < 0) position = count - 1;
        const current = count > 0 ? m[media[count - 1] + ItemField.RefractIndex] : entering ? 1 : refractIndex;
        let beyond = refractIndex;
        if (!entering) {
          const top = position === count - 1 ? count - 2 : count - 1;
          beyond = top >= 0 ? m[media[top] + ItemField.RefractIndex] : 1;
        }
        const record = this.refraction;
        record[RefractionField.DX] = dx; record[RefractionField.DY] = dy; record[RefractionField.DZ] = dz;
        record[RefractionField.NX] = fnx; record[RefractionField.NY] = fny; record[RefractionField.NZ] = fnz;
        record[RefractionField.N1] = current;
        record[RefractionField.N2] = beyond;
        const transmits = refract(record);
        const fresnel = record[RefractionField.Reflectance];
        let throughR = 0, throughG = 0, throughB = 0;
        let traced = false;
        if (transmits && this.treeRays < this.rayTreeLimit) {
          this.treeRays++;
          this.rays.transmitted++;
          const tx = record[RefractionField.TX], ty = record[RefractionField.TY], tz = record[RefractionField.TZ];
          stack[next] = px - SURFACE_OFFSET * fnx;
          stack[next + 1] = py - SURFACE_OFFSET * fny;
          stack[next + 2] = pz - SURFACE_OFFSET * fnz;
          stack[next + 3] = tx; stack[next + 4] = ty; stack[next + 5] = tz;
          // The bent ray is inside the item when entering, outside it when leaving; the stack is
          // put back as it was once the bent ray's tree is traced.
          const removed = position >= 0 ? media[position] : -1;
          if (entering) {
            if (count < MEDIUM_STACK_DEPTH) media[count] = at;
            this.mediaCount = count < MEDIUM_STACK_DEPTH ? count + 1 : count;
          } else if (position >= 0) {
            for (let k = position; k < count - 1; k++) media[k] = media[k + 1];
            this.mediaCount = count - 1;
          }
          this.trace(depth + 1);
          if (!entering && position >= 0) {
            for (let k = count - 1; k > position; k--) media[k] = media[k - 1];
            media[position] = removed;
          }
          this.mediaCount = count;
          throughR = this.red; throughG = this.green; throughB = this.blue;
          traced = true;
        }
        if (fresnel > 0 && this.treeRays < this.rayTreeLimit) {
          this.treeRays++;
          this.rays.reflected++;
          const along = 2 * (dx * fnx + dy * fny + dz * fnz);
          stack[next] = px + SURFACE_OFFSET * fnx;
          stack[next + 1] = py + SURFACE_OFFSET * fny;
          stack[next + 2] = pz + SURFACE_OFFSET * fnz;
          stack[next + 3] = dx - along * fnx;
          stack[next + 4] = dy - along * fny;
          stack[next + 5] = dz - along * fnz;
          this.trace(depth + 1);
          if (traced) {
            throughR += (this.red - throughR) * fresnel;
            throughG += (this.green - throughG) * fresnel;
            throughB += (this.blue - throughB) * fresnel;
          } else {
            throughR = this.red; throughG = this.green; throughB = this.blue;
          }
          traced = true;
        }
        // Past the ray-tree limit a share that could not be traced is left out, as for straight rays.
        if (traced) {
          const share = 1 - opacity;
          r += (throughR - r) * share;
          g += (throughG - g) * share;
          b += (throughB - b) * share;
        }
      } else if (opacity < 1 && this.treeRays < this.rayTreeLimit) {
        this.treeRays++;
        this.rays.transmitted++;
        // Straight on through the item, or out of the partner portal.
        const tx = shape === ShapeTag.Portal ? exitDX : dx;
        const ty = shape === ShapeTag.Portal ? exitDY : dy;
        const tz = shape === ShapeTag.Portal ? exitDZ : dz;
        stack[next] = px + SURFACE_OFFSET * tx;
        stack[next + 1] = py + SURFACE_OFFSET * ty;
        stack[next + 2] = pz + SURFACE_OFFSET * tz;
        stack[next + 3] = tx; stack[next + 4] = ty; stack[next + 5] = tz;
        this.trace(depth + 1);
        const share = 1 - opacity;
        r += (this.red - r) * share;
        g += (this.green - g) * share;
        b += (this.blue - b) * share;
      }
      const reflect = m[at + ItemField.Reflect];
      if (reflect > 0 && this.treeRays < this.rayTreeLimit) {
        this.treeRays++;
        this.rays.reflected++;
        const hx = ox + t * dx, hy = oy + t * dy, hz = oz + t * dz;
        const along = 2 * (dx * wnx + dy * wny + dz * wnz);
        stack[next] = hx + SURFACE_OFFSET * wnx;
        stack[next + 1] = hy + SURFACE_OFFSET * wny;
        stack[next + 2] = hz + SURFACE_OFFSET * wnz;
        stack[next + 3] = dx - along * wnx;
        stack[next + 4] = dy - along * wny;
        stack[next + 5] = dz - along * wnz;
        this.trace(depth + 1);
        r += (this.red - r) * reflect;
        g += (this.green - g) * reflect;
        b += (this.blue - b) * reflect;
      }
    }
    this.red = r;
    this.green = g;
    this.blue = b;
  }
}
