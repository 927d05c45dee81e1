/**
 * Triangle meshes: the hit test of a mesh item (a walk of the mesh's own hierarchy in object
 * space, with the watertight ray–triangle test of Woop, Benthin and Wald, 2013) and the normal of
 * its kept hit. `docs/architecture.md` (Triangle meshes) says why each step is as it is.
 */

import { ItemField, MatrixField, MeshField, NodeField, ShapeTag, TRIANGLE_BYTES, VERTEX_BYTES } from '../../layout';
import { MESH_BYTES, NODE_BYTES, f64At, meshData, meshStack, meshes } from './bound-scene';
import * as query from './query';
import { setUnitNormal } from './query';
import * as surface from './surface';
import { textureShowsHole } from './surface';

/**
 * −1 when the last `meshWorldNormal` turned the triangle's own normal (by its winding: outward for
 * a closed mesh wound counter-clockwise seen from outside) to face the ray, else 1: its product
 * with the normal is the outward one refraction tells entering from leaving by.
 */
export let facing: f64 = 1;

/**
 * Whether mesh item `at` has a triangle hit that counts, the nearest one's distance (any one's,
 * for an any-hit query) in `query.rootT`, as `intersect` answers.
 */
export function intersectMesh(at: usize): bool {
  const mesh = f64At(at, ItemField.Mesh);
  if (mesh < 0) return false;
  const record = meshes + <usize>mesh * MESH_BYTES;
  if (f64At(record, MeshField.NodeCount) == 0) return false;
  const nodes = meshData + <usize>f64At(record, MeshField.NodesAt);
  const vertices = meshData + <usize>f64At(record, MeshField.VerticesAt);
  const triangles = meshData + <usize>f64At(record, MeshField.TrianglesAt);
  const ox = query.rayOX, oy = query.rayOY, oz = query.rayOZ, dx = query.rayDX, dy = query.rayDY, dz = query.rayDZ;
  const o = at + (<usize>ItemField.ObjectFromWorld << 3);
  const px = load<f64>(o, MatrixField.XX << 3) * ox + load<f64>(o, MatrixField.XY << 3) * oy + load<f64>(o, MatrixField.XZ << 3) * oz + load<f64>(o, MatrixField.XW << 3);
  const py = load<f64>(o, MatrixField.YX << 3) * ox + load<f64>(o, MatrixField.YY << 3) * oy + load<f64>(o, MatrixField.YZ << 3) * oz + load<f64>(o, MatrixField.YW << 3);
  const pz = load<f64>(o, MatrixField.ZX << 3) * ox + load<f64>(o, MatrixField.ZY << 3) * oy + load<f64>(o, MatrixField.ZZ << 3) * oz + load<f64>(o, MatrixField.ZW << 3);
  const vx = load<f64>(o, MatrixField.XX << 3) * dx + load<f64>(o, MatrixField.XY << 3) * dy + load<f64>(o, MatrixField.XZ << 3) * dz;
  const vy = load<f64>(o, MatrixField.YX << 3) * dx + load<f64>(o, MatrixField.YY << 3) * dy + load<f64>(o, MatrixField.YZ << 3) * dz;
  const vz = load<f64>(o, MatrixField.ZX << 3) * dx + load<f64>(o, MatrixField.ZY << 3) * dy + load<f64>(o, MatrixField.ZZ << 3) * dz;
  const ax = Math.abs(vx), ay = Math.abs(vy), az = Math.abs(vz);
  const kz: i32 = ax >= ay ? (ax >= az ? 0 : 2) : ay >= az ? 1 : 2;
  let kx: i32 = kz == 2 ? 0 : kz + 1;
  let ky: i32 = kx == 2 ? 0 : kx + 1;
  const dkz = kz == 0 ? vx : kz == 1 ? vy : vz;
  if (dkz < 0) {
    const swap = kx;
    kx = ky;
    ky = swap;
  }
  const dkx = kx == 0 ? vx : kx == 1 ? vy : vz;
  const dky = ky == 0 ? vx : ky == 1 ? vy : vz;
  const okx = kx == 0 ? px : kx == 1 ? py : pz;
  const oky = ky == 0 ? px : ky == 1 ? py : pz;
  const okz = kz == 0 ? px : kz == 1 ? py : pz;
  const shearX = dkx / dkz, shearY = dky / dkz, shearZ = 1 / dkz;
  // Byte offsets of the permuted axes within a vertex.
  const bx = <usize>kx << 3, by = <usize>ky << 3, bz = <usize>kz << 3;

  const any = query.anyHit;
  const tieItem = at < query.limitItem;
  const axes = <i32>f64At(at, ItemField.LimitAxes);
  const holes = f64At(at, ItemField.TextureHasHoles) != 0;
  let bestT = query.limitT;
  let bestTriangle: i32 = -1;
  let bestU: f64 = 0, bestV: f64 = 0, bestW: f64 = 0, bestDet: f64 = 1;

  const ix = 1 / vx, iy = 1 / vy, iz = 1 / vz;
  // The x and y slabs in the two lanes of f64x2 vectors (a node's min x, y and max x, y are
  // adjacent), with the tracer's arithmetic lane by lane: pmin(a, b) is `b < a ? b : a` and
  // pmax(a, b) is `a < b ? b : a`, the very comparisons of its swaps and updates. Built without
  // SIMD (`ASC_FEATURE_SIMD` is a compile-time constant: the other branch is not compiled), each
  // lane is written out with those comparisons, in scalar instructions.
  const lowerFirstX = vx >= 0, lowerFirstY = vy >= 0, lowerFirstZ = vz >= 0;
  const stack = meshStack;
  store<i32>(stack, 0);
  let top: usize = 1;
  while (top > 0) {
    top--;
    const node = load<i32>(stack + (top << 2));
    const n = nodes + <usize>node * NODE_BYTES;
    let enterX: f64, enterY: f64, leaveX: f64, leaveY: f64;
    if (ASC_FEATURE_SIMD) {
      // Made here, not before the loop: a vector local cannot outlive the branch the scalar build
      // drops (measured against vectors made before the loop: no difference beyond a shared
      // machine's noise, 39–61 ms against 48–61 ms best of 15 on four mesh scenes).
      const originXY = f64x2.replace_lane(f64x2.splat(px), 1, py);
      const inverseXY = f64x2.replace_lane(f64x2.splat(ix), 1, iy);
      const zero = f64x2.splat(0);
      const near = f64x2.mul(f64x2.sub(v128.load(n, NodeField.Min << 3, 8), originXY), inverseXY);
      const far = f64x2.mul(f64x2.sub(v128.load(n, NodeField.Max << 3, 8), originXY), inverseXY);
      // Per lane: t1, t2 swapped into order, then `enter` raised to t1 and `leave` lowered to t2.
      const enters = f64x2.pmax(zero, f64x2.pmin(near, far));
      const leaves = f64x2.pmin(f64x2.splat(bestT), f64x2.pmax(far, near));
      enterX = f64x2.extract_lane(enters, 0); enterY = f64x2.extract_lane(enters, 1);
      leaveX = f64x2.extract_lane(leaves, 0); leaveY = f64x2.extract_lane(leaves, 1);
    } else {
      const nearX = (f64At(n, NodeField.Min) - px) * ix, farX = (f64At(n, NodeField.Max) - px) * ix;
      const nearY = (f64At(n, NodeField.Min + 1) - py) * iy, farY = (f64At(n, NodeField.Max + 1) - py) * iy;
      // pmin(near, far), pmax(0, that); pmax(far, near), pmin(bestT, that): lane by lane.
      const lowX = farX < nearX ? farX : nearX, lowY = farY < nearY ? farY : nearY;
      const highX = farX < nearX ? nearX : farX, highY = farY < nearY ? nearY : farY;
      enterX = 0 < lowX ? lowX : 0; enterY = 0 < lowY ? lowY : 0;
      leaveX = highX < bestT ? highX : bestT; leaveY = highY < bestT ? highY : bestT;
    }
    let enter = enterY > enterX ? enterY : enterX;
    let leave = leaveY < leaveX ? leaveY : leaveX;
    let t1 = (f64At(n, NodeField.Min + 2) - pz) * iz, t2 = (f64At(n, NodeField.Max + 2) - pz) * iz;
    if (t1 > t2) { const swap = t1; t1 = t2; t2 = swap; }
    if (t1 > enter) enter = t1;
    if (t2 < leave) leave = t2;
    if (enter > leave) continue;
    const kind = <i32>f64At(n, NodeField.Kind);
    const next = <i32>f64At(n, NodeField.Next);
    if (kind < 0) {
      const axis = -1 - kind;
      const lowerFirst = axis == 0 ? lowerFirstX : axis == 1 ? lowerFirstY : lowerFirstZ;
      store<i32>(stack + (top << 2), lowerFirst ? next : node + 1);
      store<i32>(stack + ((top + 1) << 2), lowerFirst ? node + 1 : next);
      top += 2;
      continue;
    }
    for (let triangle = next; triangle < next + kind; triangle++) {
      const corners = triangles + <usize>triangle * TRIANGLE_BYTES;
      const va = vertices + <usize>load<i32>(corners) * VERTEX_BYTES;
      const vb = vertices + <usize>load<i32>(corners, 4) * VERTEX_BYTES;
      const vc = vertices + <usize>load<i32>(corners, 8) * VERTEX_BYTES;
      const aKz = load<f64>(va + bz) - okz, bKz = load<f64>(vb + bz) - okz, cKz = load<f64>(vc + bz) - okz;
      const aX = load<f64>(va + bx) - okx - shearX * aKz, aY = load<f64>(va + by) - oky - shearY * aKz;
      const bX = load<f64>(vb + bx) - okx - shearX * bKz, bY = load<f64>(vb + by) - oky - shearY * bKz;
      const cX = load<f64>(vc + bx) - okx - shearX * cKz, cY = load<f64>(vc + by) - oky - shearY * cKz;
      const u = cX * bY - cY * bX;
      const v = aX * cY - aY * cX;
      const w = bX * aY - bY * aX;
      if ((u < 0 || v < 0 || w < 0) && (u > 0 || v > 0 || w > 0)) continue;
      const det = u + v + w;
      if (det == 0) continue;
      const t = (u * (shearZ * aKz) + v * (shearZ * bKz) + w * (shearZ * cKz)) / det;
      if (!(t > 0 && (t < bestT || (t == bestT && (bestTriangle < 0 ? tieItem : triangle < bestTriangle))))) continue;
      if (axes != 0) {
        const x = px + t * vx, y = py + t * vy, z = pz + t * vz;
        if ((axes & 1) != 0 && (x < f64At(at, ItemField.Limits) || x > f64At(at, ItemField.Limits + 1))) continue;
        if ((axes & 2) != 0 && (y < f64At(at, ItemField.Limits + 2) || y > f64At(at, ItemField.Limits + 3))) continue;
        if ((axes & 4) != 0 && (z < f64At(at, ItemField.Limits + 4) || z > f64At(at, ItemField.Limits + 5))) continue;
      }
      if (holes) {
        surface.surfaceTriangle = triangle;
        surface.surfaceW0 = u / det;
        surface.surfaceW1 = v / det;
        surface.surfaceW2 = w / det;
        surface.setSurfacePoint(px + t * vx, py + t * vy, pz + t * vz);
        if (textureShowsHole(at, ShapeTag.Mesh)) continue;
      }
      bestT = t;
      bestTriangle = triangle;
      bestU = u; bestV = v; bestW = w; bestDet = det;
      if (any) break;
    }
    if (any && bestTriangle >= 0) break;
  }
  if (bestTriangle < 0) return false;
  if (!any) {
    query.keptTriangle = bestTriangle;
    query.keptW0 = bestU / bestDet;
    query.keptW1 = bestV / bestDet;
    query.keptW2 = bestW / bestDet;
  }
  query.rootT = bestT;
  return true;
}

/**
 * The unit world normal of mesh item `at` at the kept triangle into `query.normal*`: geometric
 * or (smooth) blended, facing the object-space ray direction (dx, dy, dz), through the transpose of
 * objectFromWorld. Inlined (once per hit, in `trace` and the probe): the `js` engine would box
 * its three doubles otherwise.
 */
// @ts-ignore: decorator
@inline export function meshWorldNormal(at: usize, dx: f64, dy: f64, dz: f64): void {
  const record = meshes + <usize>f64At(at, ItemField.Mesh) * MESH_BYTES;
  const vertices = meshData + <usize>f64At(record, MeshField.VerticesAt);
  const corners = meshData + <usize>f64At(record, MeshField.TrianglesAt) + (<usize>query.keptTriangle * TRIANGLE_BYTES);
  const ia = <usize>load<i32>(corners), ib = <usize>load<i32>(corners, 4), ic = <usize>load<i32>(corners, 8);
  const a = vertices + ia * VERTEX_BYTES, b = vertices + ib * VERTEX_BYTES, c = vertices + ic * VERTEX_BYTES;
  const e1x = load<f64>(b) - load<f64>(a), e1y = load<f64>(b, 8) - load<f64>(a, 8), e1z = load<f64>(b, 16) - load<f64>(a, 16);
  const e2x = load<f64>(c) - load<f64>(a), e2y = load<f64>(c, 8) - load<f64>(a, 8), e2z = load<f64>(c, 16) - load<f64>(a, 16);
  let nx = e1y * e2z - e1z * e2y;
  let ny = e1z * e2x - e1x * e2z;
  let nz = e1x * e2y - e1y * e2x;
  facing = nx * dx + ny * dy + nz * dz > 0 ? -1 : 1;
  if (f64At(at, ItemField.Smooth) != 0) {
    const normals = meshData + <usize>f64At(record, MeshField.NormalsAt);
    const na = normals + ia * VERTEX_BYTES, nb = normals + ib * VERTEX_BYTES, nc = normals + ic * VERTEX_BYTES;
    const w0 = query.keptW0, w1 = query.keptW1, w2 = query.keptW2;
    const bx = w0 * load<f64>(na) + w1 * load<f64>(nb) + w2 * load<f64>(nc);
    const by = w0 * load<f64>(na, 8) + w1 * load<f64>(nb, 8) + w2 * load<f64>(nc, 8);
    const bz = w0 * load<f64>(na, 16) + w1 * load<f64>(nb, 16) + w2 * load<f64>(nc, 16);
    // The triangle's own normal where the blend faces away from the ray (a blend cannot face it).
    if (facing * (bx * dx + by * dy + bz * dz) < 0) {
      nx = bx; ny = by; nz = bz;
    }
  }
  nx *= facing; ny *= facing; nz *= facing;
  const o = at + (<usize>ItemField.ObjectFromWorld << 3);
  setUnitNormal(
    load<f64>(o, MatrixField.XX << 3) * nx + load<f64>(o, MatrixField.YX << 3) * ny + load<f64>(o, MatrixField.ZX << 3) * nz,
    load<f64>(o, MatrixField.XY << 3) * nx + load<f64>(o, MatrixField.YY << 3) * ny + load<f64>(o, MatrixField.ZY << 3) * nz,
    load<f64>(o, MatrixField.XZ << 3) * nx + load<f64>(o, MatrixField.YZ << 3) * ny + load<f64>(o, MatrixField.ZZ << 3) * nz,
  );
}
