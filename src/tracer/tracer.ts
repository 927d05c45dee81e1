/**
 * The ray tracer proper: finds hits, shades them, follows reflected, transmitted and portal rays.
 *
 * Per-ray code allocates nothing: rays travel as scalar arguments, a hit is held in a few fields
 * of the tracer and copied to locals before recursing, and colours come back in `red`, `green`,
 * `blue`. The same class runs in a browser worker, a Node worker thread and a unit test.
 */

import { improvedNoise } from './perlin.ts';
import { GlobalField, ITEM_STRIDE, ItemField, LIGHT_STRIDE, TEXTURE_STRIDE, type PackedScene } from './pack.ts';

/** How far a secondary ray starts off its surface, so that it does not hit that surface again. */
const SURFACE_OFFSET = 1e-4;
/** Below this |a| a quadratic is solved as linear (a ray parallel to a cylinder's axis, a cone's side). */
const LINEAR_EPSILON = 1e-12;
/** Checkerboards map like a 500×500 texture. */
const CHECKER_IMAGE_SIDE = 500;
/** Portal rims fade in over this many squared units from the ellipse's edge. */
const PORTAL_RIM_FALLOFF = 2000;

const SHAPE_PLANE = 0;
const SHAPE_SPHERE = 1;
const SHAPE_CYLINDER = 2;
const SHAPE_CONE = 3;
const SHAPE_PORTAL = 4;

const NOISE_RINGS = 2;
const NOISE_COSINE = 3;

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
}

export class Tracer {
  private readonly items: Float64Array;
  private readonly lights: Float64Array;
  private readonly texels: Uint8Array;
  private readonly textureInfo: Int32Array;
  private readonly itemCount: number;
  private readonly lightCount: number;
  private readonly maxBounces: number;
  private readonly ambientR: number;
  private readonly ambientG: number;
  private readonly ambientB: number;

  // The nearest hit of the last `findNearest`: item index, distance, object-space point.
  private hitItem = -1;
  private hitT = 0;
  private hitX = 0;
  private hitY = 0;
  private hitZ = 0;
  // Object-space ray of the last `toObjectSpace`.
  private objOX = 0;
  private objOY = 0;
  private objOZ = 0;
  private objDX = 0;
  private objDY = 0;
  private objDZ = 0;
  // Result registers of `surfaceColour` (colour, alpha) and `trace` (colour).
  private surfaceR = 0;
  private surfaceG = 0;
  private surfaceB = 0;
  private surfaceAlpha = 1;
  // The unit world normal of the last `worldNormal`.
  private normalX = 0;
  private normalY = 0;
  private normalZ = 0;
  red = 0;
  green = 0;
  blue = 0;

  readonly rays: RayCounts = { camera: 0, shadow: 0, reflected: 0, transmitted: 0 };

  constructor(packed: PackedScene) {
    this.items = packed.items;
    this.lights = packed.lights;
    this.texels = packed.texels;
    this.textureInfo = packed.textureInfo;
    const g = packed.globals;
    this.itemCount = g[GlobalField.ItemCount];
    this.lightCount = g[GlobalField.LightCount];
    this.maxBounces = g[GlobalField.MaxBounces];
    this.ambientR = g[GlobalField.Ambient];
    this.ambientG = g[GlobalField.Ambient + 1];
    this.ambientB = g[GlobalField.Ambient + 2];
  }

  /** Traces a camera ray (D normalised); the colour lands in `red`, `green`, `blue`. */
  traceCameraRay(ox: number, oy: number, oz: number, dx: number, dy: number, dz: number): void {
    this.rays.camera++;
    this.trace(ox, oy, oz, dx, dy, dz, 0);
  }

  /** Moves the world ray (o, d) into item `at`'s object space (d is not renormalised, so t is kept). */
  private toObjectSpace(at: number, ox: number, oy: number, oz: number, dx: number, dy: number, dz: number): void {
    const m = this.items;
    const b = at + ItemField.ObjectFromWorld;
    this.objOX = m[b] * ox + m[b + 1] * oy + m[b + 2] * oz + m[b + 3];
    this.objOY = m[b + 4] * ox + m[b + 5] * oy + m[b + 6] * oz + m[b + 7];
    this.objOZ = m[b + 8] * ox + m[b + 9] * oy + m[b + 10] * oz + m[b + 11];
    this.objDX = m[b] * dx + m[b + 1] * dy + m[b + 2] * dz;
    this.objDY = m[b + 4] * dx + m[b + 5] * dy + m[b + 6] * dz;
    this.objDZ = m[b + 8] * dx + m[b + 9] * dy + m[b + 10] * dz;
  }

  /** Whether an object-space point of item `at` lies inside its limits (bounds inclusive). */
  private insideLimits(at: number, x: number, y: number, z: number): boolean {
    const m = this.items;
    const axes = m[at + ItemField.LimitAxes];
    if (axes === 0) return true;
    const l = at + ItemField.Limits;
    if ((axes & 1) !== 0 && (x < m[l] || x > m[l + 1])) return false;
    if ((axes & 2) !== 0 && (y < m[l + 2] || y > m[l + 3])) return false;
    if ((axes & 4) !== 0 && (z < m[l + 4] || z > m[l + 5])) return false;
    return true;
  }

  /**
   * Whether a root t of item `at` (object-space ray in `obj*`) counts: in range, inside the
   * limits and, for shapes with an elliptic outline, inside it.
   */
  private rootCounts(at: number, shape: number, t: number, nearest: number): boolean {
    if (!(t > 0 && t < nearest)) return false;
    const x = this.objOX + t * this.objDX;
    const y = this.objOY + t * this.objDY;
    const z = this.objOZ + t * this.objDZ;
    if (shape === SHAPE_PORTAL && this.items[at + ItemField.RadiusSquared] - (x * x + 2 * y * y) < 0) return false;
    return this.insideLimits(at, x, y, z);
  }

  /**
   * The distance to item `at` along the world ray, or −1 for a miss; roots are tried nearest
   * first. A root on a texel of alpha 0 misses the item altogether (its far root is not tried).
   */
  private intersectItem(at: number, ox: number, oy: number, oz: number, dx: number, dy: number, dz: number, nearest: number): number {
    this.toObjectSpace(at, ox, oy, oz, dx, dy, dz);
    const m = this.items;
    const shape = m[at + ItemField.Shape];
    const px = this.objOX, py = this.objOY, pz = this.objOZ;
    const vx = this.objDX, vy = this.objDY, vz = this.objDZ;
    let t = -1;
    if (shape === SHAPE_PLANE || shape === SHAPE_PORTAL) {
      if (vz === 0) return -1;
      const root = -pz / vz;
      if (this.rootCounts(at, shape, root, nearest)) t = root;
    } else {
      // Coefficients of a·t² + b·t + c = 0 for the quadric in object space.
      let a: number, b: number, c: number;
      const r2 = m[at + ItemField.RadiusSquared];
      if (shape === SHAPE_SPHERE) {
        a = vx * vx + vy * vy + vz * vz;
        b = 2 * (px * vx + py * vy + pz * vz);
        c = px * px + py * py + pz * pz - r2;
      } else if (shape === SHAPE_CYLINDER) {
        a = vx * vx + vy * vy;
        b = 2 * (px * vx + py * vy);
        c = px * px + py * py - r2;
      } else {
        const k = m[at + ItemField.Radius];
        a = vx * vx + vy * vy - k * vz * vz;
        b = 2 * (px * vx + py * vy - k * pz * vz);
        c = px * px + py * py - k * pz * pz;
      }
      if (Math.abs(a) < LINEAR_EPSILON) {
        if (b === 0) return -1;
        const root = -c / b;
        if (this.rootCounts(at, shape, root, nearest)) t = root;
      } else {
        const discriminant = b * b - 4 * a * c;
        if (discriminant < 0) return -1;
        const s = Math.sqrt(discriminant);
        let near = (-b - s) / (2 * a);
        let far = (-b + s) / (2 * a);
        if (near > far) {
          const swap = near;
          near = far;
          far = swap;
        }
        if (this.rootCounts(at, shape, near, nearest)) t = near;
        else if (this.rootCounts(at, shape, far, nearest)) t = far;
      }
    }
    if (t < 0) return -1;
    if (m[at + ItemField.TextureHasHoles] !== 0) {
      this.surfaceColour(at, shape, px + t * vx, py + t * vy, pz + t * vz);
      if (this.surfaceAlpha === 0) return -1;
    }
    return t;
  }

  /** Finds the nearest hit along a world ray closer than `maxT`; fills `hit*`. Returns whether one was found. */
  private findNearest(ox: number, oy: number, oz: number, dx: number, dy: number, dz: number, maxT: number): boolean {
    let nearest = maxT;
    let found = -1;
    let fx = 0, fy = 0, fz = 0;
    for (let i = 0, at = 0; i < this.itemCount; i++, at += ITEM_STRIDE) {
      const t = this.intersectItem(at, ox, oy, oz, dx, dy, dz, nearest);
      if (t < 0) continue;
      nearest = t;
      found = at;
      fx = this.objOX + t * this.objDX;
      fy = this.objOY + t * this.objDY;
      fz = this.objOZ + t * this.objDZ;
    }
    this.hitItem = found;
    this.hitT = nearest;
    this.hitX = fx;
    this.hitY = fy;
    this.hitZ = fz;
    return found >= 0;
  }

  /** Whether anything lies on the segment from (o) along unit (d) shorter than `distance`. */
  private occluded(ox: number, oy: number, oz: number, dx: number, dy: number, dz: number, distance: number): boolean {
    this.rays.shadow++;
    for (let i = 0, at = 0; i < this.itemCount; i++, at += ITEM_STRIDE) {
      if (this.intersectItem(at, ox, oy, oz, dx, dy, dz, distance) >= 0) return true;
    }
    return false;
  }

  /**
   * The colour of item `at` at object-space point p, after texture, checkerboard and noise, into
   * `surfaceR/G/B`, and the texel's alpha into `surfaceAlpha`.
   */
  private surfaceColour(at: number, shape: number, x: number, y: number, z: number): void {
    const m = this.items;
    let r = m[at + ItemField.Color];
    let g = m[at + ItemField.Color + 1];
    let b = m[at + ItemField.Color + 2];
    let alpha = 1;
    const texture = m[at + ItemField.Texture];
    const checker = m[at + ItemField.CheckerSize];
    if (texture >= 0 || checker > 0) {
      // Spherical coordinates (shared by sphere, cylinder and cone), as fractions of the image.
      let uFraction = 0, vFraction = 0;
      if (shape !== SHAPE_PLANE && shape !== SHAPE_PORTAL) {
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
        const width = this.textureInfo[info + 1];
        const height = this.textureInfo[info + 2];
        const u = shape === SHAPE_PLANE || shape === SHAPE_PORTAL ? width / 2 - y : width * uFraction;
        const v = shape === SHAPE_PLANE || shape === SHAPE_PORTAL ? height / 2 - x : height * vFraction;
        const scale = m[at + ItemField.TextureScale];
        // The coefficient skips texels rather than resampling.
        let tx = Math.floor(Math.floor(u) * scale);
        let ty = Math.floor(Math.floor(v) * scale);
        let inside = true;
        if (m[at + ItemField.TextureRepeat] !== 0) {
          tx = floorMod(tx, width);
          ty = floorMod(ty, height);
        } else {
          inside = tx >= 0 && tx < width && ty >= 0 && ty < height;
        }
        if (inside) {
          const texel = (this.textureInfo[info] + ty * width + tx) * 4;
          r = this.texels[texel] / 255;
          g = this.texels[texel + 1] / 255;
          b = this.texels[texel + 2] / 255;
          alpha = this.texels[texel + 3] / 255;
        }
      }
      if (checker > 0) {
        const u = shape === SHAPE_PLANE || shape === SHAPE_PORTAL ? CHECKER_IMAGE_SIDE / 2 - y : CHECKER_IMAGE_SIDE * uFraction;
        const v = shape === SHAPE_PLANE || shape === SHAPE_PORTAL ? CHECKER_IMAGE_SIDE / 2 - x : CHECKER_IMAGE_SIDE * vFraction;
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
      for (let i = 0; i < octaves; i++) {
        n += weight * improvedNoise(frequency * x, frequency * y, frequency * z);
        weight *= persistence;
        frequency *= 2;
      }
      if (noiseMode === NOISE_RINGS) n = 20 * n - Math.floor(20 * n);
      else if (noiseMode === NOISE_COSINE) n = Math.cos(n);
      const share = (clampUnit(n) + 1) / 2;
      r += (m[at + ItemField.Color2] - r) * share;
      g += (m[at + ItemField.Color2 + 1] - g) * share;
      b += (m[at + ItemField.Color2 + 2] - b) * share;
    }
    this.surfaceR = r;
    this.surfaceG = g;
    this.surfaceB = b;
    this.surfaceAlpha = alpha;
  }

  /**
   * The unit world normal of item `at` at object-space point (x, y, z) into `normal*`: the
   * object-space normal goes out through worldFromObject as a direction, then is normalised.
   * Reads the object-space ray (`obj*`) for the plane, whose normal faces the ray.
   */
  private worldNormal(at: number, shape: number, x: number, y: number, z: number): void {
    const m = this.items;
    let nx: number, ny: number, nz: number;
    switch (shape) {
      case SHAPE_PLANE:
        nx = 0; ny = 0; nz = this.objDZ > 0 ? -1 : 1;
        break;
      case SHAPE_SPHERE:
        nx = x; ny = y; nz = z;
        break;
      case SHAPE_CYLINDER:
        nx = x; ny = y; nz = 0;
        break;
      case SHAPE_CONE: {
        // Exactly the 2012 program's expression (k is the radius key), which its renders show.
        const k = m[at + ItemField.Radius];
        nx = x; ny = y; nz = -z * Math.tan(k * k);
        break;
      }
      default:
        nx = 0; ny = 0; nz = 1;
    }
    const w = at + ItemField.WorldFromObject;
    let wx = m[w] * nx + m[w + 1] * ny + m[w + 2] * nz;
    let wy = m[w + 4] * nx + m[w + 5] * ny + m[w + 6] * nz;
    let wz = m[w + 8] * nx + m[w + 9] * ny + m[w + 10] * nz;
    const length = Math.sqrt(wx * wx + wy * wy + wz * wz);
    if (length > 0) {
      wx /= length; wy /= length; wz /= length;
    }
    this.normalX = wx;
    this.normalY = wy;
    this.normalZ = wz;
  }

  /**
   * The nearest hit along a world ray, as an object: for tests and tools, not for per-ray use
   * (it allocates its answer). Null for a miss.
   */
  probe(ox: number, oy: number, oz: number, dx: number, dy: number, dz: number): Probe | null {
    if (!this.findNearest(ox, oy, oz, dx, dy, dz, Infinity)) return null;
    const at = this.hitItem;
    const shape = this.items[at + ItemField.Shape];
    const objectPoint: [number, number, number] = [this.hitX, this.hitY, this.hitZ];
    const t = this.hitT;
    this.toObjectSpace(at, ox, oy, oz, dx, dy, dz);
    this.worldNormal(at, shape, objectPoint[0], objectPoint[1], objectPoint[2]);
    return {
      item: at / ITEM_STRIDE,
      t,
      point: [ox + t * dx, oy + t * dy, oz + t * dz],
      objectPoint,
      normal: [this.normalX, this.normalY, this.normalZ],
    };
  }

  /**
   * Traces one world ray (d normalised) at bounce `depth` into `red`, `green`, `blue`.
   * Intermediate colours are not clamped.
   */
  private trace(ox: number, oy: number, oz: number, dx: number, dy: number, dz: number, depth: number): void {
    if (!this.findNearest(ox, oy, oz, dx, dy, dz, Infinity)) {
      this.red = 0;
      this.green = 0;
      this.blue = 0;
      return;
    }
    const m = this.items;
    const at = this.hitItem;
    const t = this.hitT;
    const shape = m[at + ItemField.Shape];
    const lx = this.hitX, ly = this.hitY, lz = this.hitZ;

    this.toObjectSpace(at, ox, oy, oz, dx, dy, dz);
    this.worldNormal(at, shape, lx, ly, lz);
    const wnx = this.normalX, wny = this.normalY, wnz = this.normalZ;

    this.surfaceColour(at, shape, lx, ly, lz);
    const cr = this.surfaceR, cg = this.surfaceG, cb = this.surfaceB;
    let opacity = m[at + ItemField.Opacity] * this.surfaceAlpha;

    // Where light is gathered from: the hit, or for a portal the exit point on its partner.
    let px = ox + t * dx, py = oy + t * dy, pz = oz + t * dz;
    let exitDX = 0, exitDY = 0, exitDZ = 0;
    if (shape === SHAPE_PORTAL) {
      const partner = m[at + ItemField.PortalPartner] * ITEM_STRIDE;
      const odx = this.objDX, ody = this.objDY, odz = this.objDZ;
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
        let tlx = this.lights[l] - px, tly = this.lights[l + 1] - py, tlz = this.lights[l + 2] - pz;
        const lightDistance = Math.sqrt(tlx * tlx + tly * tly + tlz * tlz);
        if (lightDistance === 0) continue;
        tlx /= lightDistance; tly /= lightDistance; tlz /= lightDistance;
        if (this.occluded(px + SURFACE_OFFSET * tlx, py + SURFACE_OFFSET * tly, pz + SURFACE_OFFSET * tlz, tlx, tly, tlz, lightDistance - SURFACE_OFFSET)) {
          continue;
        }
        const lambert = Math.abs(wnx * tlx + wny * tly + wnz * tlz) * intensity;
        r += lambert * (cr + brightness) * this.lights[l + 3];
        g += lambert * (cg + brightness) * this.lights[l + 4];
        b += lambert * (cb + brightness) * this.lights[l + 5];
      }
    } else {
      r = cr; g = cg; b = cb;
    }
    r += cr * this.ambientR;
    g += cg * this.ambientG;
    b += cb * this.ambientB;

    if (depth < this.maxBounces) {
      if (opacity < 1) {
        this.rays.transmitted++;
        if (shape === SHAPE_PORTAL) {
          this.trace(px + SURFACE_OFFSET * exitDX, py + SURFACE_OFFSET * exitDY, pz + SURFACE_OFFSET * exitDZ, exitDX, exitDY, exitDZ, depth + 1);
        } else {
          this.trace(px + SURFACE_OFFSET * dx, py + SURFACE_OFFSET * dy, pz + SURFACE_OFFSET * dz, dx, dy, dz, depth + 1);
        }
        const share = 1 - opacity;
        r += (this.red - r) * share;
        g += (this.green - g) * share;
        b += (this.blue - b) * share;
      }
      const reflect = m[at + ItemField.Reflect];
      if (reflect > 0) {
        this.rays.reflected++;
        const hx = ox + t * dx, hy = oy + t * dy, hz = oz + t * dz;
        const along = 2 * (dx * wnx + dy * wny + dz * wnz);
        const rx = dx - along * wnx, ry = dy - along * wny, rz = dz - along * wnz;
        this.trace(hx + SURFACE_OFFSET * wnx, hy + SURFACE_OFFSET * wny, hz + SURFACE_OFFSET * wnz, rx, ry, rz, depth + 1);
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
