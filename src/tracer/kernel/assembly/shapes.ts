/**
 * The cheap hit test of each shape: given the world ray in `ray*` and the distance a root must
 * fall short of (`limitT`, with `limitItem` for ties), whether the item has a root that counts,
 * the nearest one's distance in `rootT`. Nothing else is computed for a candidate: no hit point, normal or colour.
 * Then the normal of the kept hit, from its object-space point.
 *
 * WebAssembly has no fused multiply-add and rounds as JavaScript does, so the roots are the same
 * bits on every host.
 */

import { ItemField, LINEAR_EPSILON, MatrixField, ShapeTag } from '../../layout';
import * as meshes from './meshes';
import { intersectMesh } from './meshes';
import * as query from './query';
import { counts, rayDX, rayDY, rayDZ, rayOX, rayOY, rayOZ, setUnitNormal } from './query';
import { f64At } from './bound-scene';
import * as surface from './surface';
import { textureShowsHole } from './surface';

/**
 * Whether item `at` has a root that counts; the nearest one's distance goes to `query.rootT`.
 * (Answered through a global, not returned: see `rootT`.) Roots are tried nearest first; one
 * counts when 0 < t < limitT, its object-space point lies inside the limits (bounds inclusive)
 * and, for a portal, inside its ellipse. A root on a texel of alpha 0 misses the item altogether
 * (its far root is not tried).
 */
export function intersect(at: usize): bool {
  const ox = rayOX, oy = rayOY, oz = rayOZ, dx = rayDX, dy = rayDY, dz = rayDZ;
  if (f64At(at, ItemField.WorldSphere) != 0) {
    // A plain sphere, in world space: |o + t·d − c|² = R², with |d| = 1.
    const cx = ox - f64At(at, ItemField.WorldCentre);
    const cy = oy - f64At(at, ItemField.WorldCentre + 1);
    const cz = oz - f64At(at, ItemField.WorldCentre + 2);
    const half = cx * dx + cy * dy + cz * dz;
    const discriminant = half * half - (cx * cx + cy * cy + cz * cz - f64At(at, ItemField.WorldRadiusSquared));
    if (discriminant < 0) return false;
    const root = Math.sqrt(discriminant);
    let t = -half - root;
    if (!counts(t, at)) {
      t = -half + root;
      if (!counts(t, at)) return false;
    }
    query.rootT = t;
    return true;
  }
  const o = at + (<usize>ItemField.ObjectFromWorld << 3);
  const shape = <i32>f64At(at, ItemField.Shape);
  if (shape == ShapeTag.Mesh) return intersectMesh(at);
  // The object-space z row first: a plane or portal is decided on it alone, mostly as a miss.
  const pz = load<f64>(o, MatrixField.ZX << 3) * ox + load<f64>(o, MatrixField.ZY << 3) * oy + load<f64>(o, MatrixField.ZZ << 3) * oz + load<f64>(o, MatrixField.ZW << 3);
  const vz = load<f64>(o, MatrixField.ZX << 3) * dx + load<f64>(o, MatrixField.ZY << 3) * dy + load<f64>(o, MatrixField.ZZ << 3) * dz;
  const flat = shape == ShapeTag.Plane || shape == ShapeTag.Portal;
  let near: f64 = -1;
  let far: f64 = -1;
  if (flat) {
    if (vz == 0) return false;
    near = -pz / vz;
    if (!counts(near, at)) return false;
  }
  const px = load<f64>(o, MatrixField.XX << 3) * ox + load<f64>(o, MatrixField.XY << 3) * oy + load<f64>(o, MatrixField.XZ << 3) * oz + load<f64>(o, MatrixField.XW << 3);
  const py = load<f64>(o, MatrixField.YX << 3) * ox + load<f64>(o, MatrixField.YY << 3) * oy + load<f64>(o, MatrixField.YZ << 3) * oz + load<f64>(o, MatrixField.YW << 3);
  const vx = load<f64>(o, MatrixField.XX << 3) * dx + load<f64>(o, MatrixField.XY << 3) * dy + load<f64>(o, MatrixField.XZ << 3) * dz;
  const vy = load<f64>(o, MatrixField.YX << 3) * dx + load<f64>(o, MatrixField.YY << 3) * dy + load<f64>(o, MatrixField.YZ << 3) * dz;
  if (!flat) {
    // Coefficients of a·t² + b·t + c = 0 for the quadric in object space.
    let a: f64, b: f64, c: f64;
    if (shape == ShapeTag.Sphere) {
      a = vx * vx + vy * vy + vz * vz;
      b = 2 * (px * vx + py * vy + pz * vz);
      c = px * px + py * py + pz * pz - f64At(at, ItemField.RadiusSquared);
    } else if (shape == ShapeTag.Cylinder) {
      a = vx * vx + vy * vy;
      b = 2 * (px * vx + py * vy);
      c = px * px + py * py - f64At(at, ItemField.RadiusSquared);
    } else {
      const k = f64At(at, ItemField.Radius);
      a = vx * vx + vy * vy - k * vz * vz;
      b = 2 * (px * vx + py * vy - k * pz * vz);
      c = px * px + py * py - k * pz * pz;
    }
    if (Math.abs(a) < LINEAR_EPSILON) {
      if (b == 0) return false;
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
  const axes = <i32>f64At(at, ItemField.LimitAxes);
  let t: f64 = -1;
  for (let attempt = 0; attempt < 2; attempt++) {
    const candidate = attempt == 0 ? near : far;
    if (!counts(candidate, at)) continue;
    const x = px + candidate * vx;
    const y = py + candidate * vy;
    const z = pz + candidate * vz;
    if (shape == ShapeTag.Portal && f64At(at, ItemField.RadiusSquared) - (x * x + 2 * y * y) < 0) continue;
    if (axes != 0) {
      if ((axes & 1) != 0 && (x < f64At(at, ItemField.Limits) || x > f64At(at, ItemField.Limits + 1))) continue;
      if ((axes & 2) != 0 && (y < f64At(at, ItemField.Limits + 2) || y > f64At(at, ItemField.Limits + 3))) continue;
      if ((axes & 4) != 0 && (z < f64At(at, ItemField.Limits + 4) || z > f64At(at, ItemField.Limits + 5))) continue;
    }
    t = candidate;
    break;
  }
  if (t < 0) return false;
  if (f64At(at, ItemField.TextureHasHoles) != 0) {
    surface.setSurfacePoint(px + t * vx, py + t * vy, pz + t * vz);
    if (textureShowsHole(at, shape)) return false;
  }
  query.rootT = t;
  return true;
}

// @ts-ignore: decorator
@external('host', 'tan') declare function hostTan(x: f64): f64;

/**
 * The unit world normal of item `at` at object-space point (x, y, z) into `query.normal*`: the
 * object-space normal goes out through worldFromObject as a direction, then is normalised. A
 * plane's faces the ray, whose object-space z direction is `objectDZ`.
 */
// @ts-ignore: decorator
@inline export function worldNormal(at: usize, shape: i32, x: f64, y: f64, z: f64, objectDZ: f64): void {
  let nx: f64, ny: f64, nz: f64;
  switch (shape) {
    case ShapeTag.Plane:
      nx = 0; ny = 0; nz = objectDZ > 0 ? -1 : 1;
      break;
    case ShapeTag.Sphere:
      nx = x; ny = y; nz = z;
      break;
    case ShapeTag.Cylinder:
      nx = x; ny = y; nz = 0;
      break;
    case ShapeTag.Cone: {
      // Exactly the 2012 program's expression (k is the radius key), which its renders show.
      const k = f64At(at, ItemField.Radius);
      nx = x; ny = y; nz = -z * hostTan(k * k);
      break;
    }
    default:
      nx = 0; ny = 0; nz = 1;
  }
  const w = at + (<usize>ItemField.WorldFromObject << 3);
  setUnitNormal(
    load<f64>(w, MatrixField.XX << 3) * nx + load<f64>(w, MatrixField.XY << 3) * ny + load<f64>(w, MatrixField.XZ << 3) * nz,
    load<f64>(w, MatrixField.YX << 3) * nx + load<f64>(w, MatrixField.YY << 3) * ny + load<f64>(w, MatrixField.YZ << 3) * nz,
    load<f64>(w, MatrixField.ZX << 3) * nx + load<f64>(w, MatrixField.ZY << 3) * ny + load<f64>(w, MatrixField.ZZ << 3) * nz,
  );
}

/**
 * The sign that turns the kept hit's normal (`worldNormal`, `meshWorldNormal`, which face the
 * ray for planes and meshes) outward: away from what a sphere, cylinder or cone encloses, to the
 * +z side of a plane in its own space, to a mesh's winding side. The one side rule of refraction
 * (entering or leaving) and of emission. `objectDZ` is the ray's object-space z direction.
 */
// @ts-ignore: decorator
@inline export function outwardSign(shape: i32, objectDZ: f64): f64 {
  return shape == ShapeTag.Plane && objectDZ > 0 ? -1 : shape == ShapeTag.Mesh ? meshes.facing : 1;
}
