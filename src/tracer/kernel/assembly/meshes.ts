/**
 * Triangle meshes: the hit test of a mesh item (a walk of the mesh's own wide hierarchy in object
 * space, with the watertight ray–triangle test of Woop, Benthin and Wald, 2013) and the normal of
 * its kept hit. `docs/architecture.md` (Triangle meshes) says why each step is as it is.
 */

import { ItemField, MESH_NODE_BLOCKS, MESH_NODE_BYTES, MESH_NODE_WIDTH, MatrixField, MeshField, MeshNodeField, ShapeTag, TRIANGLE_BYTES, VERTEX_BYTES } from '../../layout';
import { MESH_BYTES, MESH_ENTERS_BYTES, MESH_ENTRY_BYTES, MESH_RAY_BYTES, f64At, meshData, meshStack, meshes } from './bound-scene';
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

/** 1 + 2⁻²⁰: what the f32 slab test widens its leave distance by, to cover its own rounding. */
const SLAB_WIDENING: f32 = 1.00000095367431640625;
/** The largest finite f32 and the least normal one, as f64. */
const F32_LARGEST: f64 = 3.4028234663852886e38;
const F32_LEAST_NORMAL: f64 = 1.1754943508222875e-38;

/** f32 steps as f64 terms: |x|·2⁻²³ is at least a unit in the last place of the f32s near x, and the least f32 steps off zero. */
const F32_STEP: f64 = 1.1920928955078125e-7;
const F32_LEAST: f64 = 1.401298464324817e-45;

/**
 * An f32 at most x (x finite): x moved down by |x|·2⁻²³ and the least f32 step, held to the
 * largest finite f32, then rounded to the nearest f32, which moves it back up by at most half
 * a unit, less than the move (the f64 subtraction's own rounding is 2⁻⁵³ of x). One or two units
 * below the tightest, which costs a sliver of culling, in half the operations of rounding first,
 * comparing with x and selecting a stepped value (as this did: 4–8% of the terrain's cast,
 * paired, on the path to the first node's test).
 */
// @ts-ignore: decorator
@inline export function f32Below(x: f64): f32 {
  return <f32>Math.min(x - Math.abs(x) * F32_STEP - F32_LEAST, F32_LARGEST);
}

/** An f32 at least x (x finite, or +∞, which stays), as `f32Below` is at most. */
// @ts-ignore: decorator
@inline export function f32Above(x: f64): f32 {
  return <f32>Math.max(x + Math.abs(x) * F32_STEP + F32_LEAST, -F32_LARGEST);
}

/**
 * The f32 of the reciprocal r = 1/v, to a relative half unit, or NaN where it would not be (out
 * of f32's normal range), which leaves its axis out of the slab test; an exactly zero v keeps ±∞.
 */
// @ts-ignore: decorator
@inline function f32Reciprocal(v: f64, r: f64): f32 {
  const size = Math.abs(r);
  return select<f32>(<f32>r, <f32>NaN, v == 0 || (size <= F32_LARGEST && size >= F32_LEAST_NORMAL));
}

// The walk under way's per-ray terms, set once by `intersectMesh` before its loop. Globals, not
// locals: V8's optimising compiler schedules pure arithmetic late, next to its uses, and so made
// the shear's three divisions and the data's addresses anew for every triangle and node; a
// global's value is read, not remade. The slab test's terms lie in the scratch (`MESH_RAY_BYTES`).
/** The mesh's vertices, triangles and nodes. */
let meshVertices: usize = 0;
let meshTriangles: usize = 0;
let meshNodes: usize = 0;
/** The object-space origin on the permuted axes (kx, ky, kz), and the shear that makes the ray the z axis. */
let originKX: f64 = 0;
let originKY: f64 = 0;
let originKZ: f64 = 0;
let shearX: f64 = 0;
let shearY: f64 = 0;
let shearZ: f64 = 0;
/**
 * The object-space ray, and the edge functions and determinant of the nearest triangle hit so far:
 * read only on a rare path (limits, texture holes) or once the walk is over, so globals rather
 * than locals, which would stay live through the whole walk beside the slab test's vectors and
 * crowd them out of the registers.
 */
let objectOX: f64 = 0;
let objectOY: f64 = 0;
let objectOZ: f64 = 0;
let objectDX: f64 = 0;
let objectDY: f64 = 0;
let objectDZ: f64 = 0;
let bestU: f64 = 0;
let bestV: f64 = 0;
let bestW: f64 = 0;
let bestDet: f64 = 1;
/** Byte offsets of the permuted axes within a vertex. */
let byteKX: usize = 0;
let byteKY: usize = 0;
let byteKZ: usize = 0;
/** Byte offsets within a node of each axis's near and far planes' field (`MeshNodeField`), by the ray's signs. */
let nearX: usize = 0;
let nearY: usize = 0;
let nearZ: usize = 0;
let farX: usize = 0;
let farY: usize = 0;
let farZ: usize = 0;

// Where each slab term lies in the scratch's first `MESH_RAY_BYTES`: a splat of four f32 each
// (the scalar build reads the first).
const NEAR_OX: usize = 0;
const NEAR_OY: usize = 16;
const NEAR_OZ: usize = 32;
const FAR_OX: usize = 48;
const FAR_OY: usize = 64;
const FAR_OZ: usize = 80;
const RECIPROCAL_X: usize = 96;
const RECIPROCAL_Y: usize = 112;
const RECIPROCAL_Z: usize = 128;

/** The address of slot `k` of the node at `n`, as its block's fields are addressed: lane k & 3 of block k >> 2. */
// @ts-ignore: decorator
@inline function slotAt(n: usize, k: usize): usize {
  return n + (k >> 2) * MESH_NODE_BYTES + ((k & 3) << 2);
}

/** Writes slab term `value` at `at` of the scratch: its splat, or for the scalar build the one f32. */
// @ts-ignore: decorator
@inline function setSlabTerm(at: usize, value: f32): void {
  if (ASC_FEATURE_SIMD) v128.store(at, f32x4.splat(value));
  else store<f32>(at, value);
}

if (MESH_NODE_BLOCKS != 4) ERROR('intersectMesh tests a node\'s blocks one by one, four at most: MESH_NODE_BLOCKS must be 4');

/**
 * The slots of the node block at `block` that the ray enters before its reach (bits 0–3), and
 * their enter distances stored at `enterAt`: the f32x4 slab test of `intersectMesh`, whose terms
 * are the scratch's (`NEAR_OX` and on) and the splat of its reach.
 */
// @ts-ignore: decorator
@inline function blockEntered(block: usize, enterAt: usize, nearOX: v128, nearOY: v128, nearOZ: v128, farOX: v128, farOY: v128, farOZ: v128, fx: v128, fy: v128, fz: v128, reaches: v128): i32 {
  const enterX = f32x4.mul(f32x4.sub(v128.load(block + nearX), nearOX), fx);
  const enterY = f32x4.mul(f32x4.sub(v128.load(block + nearY), nearOY), fy);
  const enterZ = f32x4.mul(f32x4.sub(v128.load(block + nearZ), nearOZ), fz);
  const leaveX = f32x4.mul(f32x4.sub(v128.load(block + farX), farOX), fx);
  const leaveY = f32x4.mul(f32x4.sub(v128.load(block + farY), farOY), fy);
  const leaveZ = f32x4.mul(f32x4.sub(v128.load(block + farZ), farOZ), fz);
  const enter = f32x4.pmax(f32x4.pmax(f32x4.pmax(f32x4.splat(0), enterX), enterY), enterZ);
  const leave = f32x4.pmin(f32x4.pmin(f32x4.pmin(reaches, leaveX), leaveY), leaveZ);
  v128.store(enterAt, enter);
  return i32x4.bitmask(f32x4.le(enter, f32x4.mul(leave, f32x4.splat(SLAB_WIDENING))));
}

/**
 * Whether mesh item `at` has a triangle hit that counts, the nearest one's distance (any one's,
 * for an any-hit query) in `query.rootT`, as `intersect` answers.
 */
export function intersectMesh(at: usize): bool {
  const mesh = f64At(at, ItemField.Mesh);
  if (mesh < 0) return false;
  const record = meshes + <usize>mesh * MESH_BYTES;
  if (f64At(record, MeshField.NodeCount) == 0) return false;
  meshNodes = meshData + <usize>f64At(record, MeshField.NodesAt);
  meshVertices = meshData + <usize>f64At(record, MeshField.VerticesAt);
  meshTriangles = meshData + <usize>f64At(record, MeshField.TrianglesAt);
  const ox = query.rayOX, oy = query.rayOY, oz = query.rayOZ, dx = query.rayDX, dy = query.rayDY, dz = query.rayDZ;
  const o = at + (<usize>ItemField.ObjectFromWorld << 3);
  const px = load<f64>(o, MatrixField.XX << 3) * ox + load<f64>(o, MatrixField.XY << 3) * oy + load<f64>(o, MatrixField.XZ << 3) * oz + load<f64>(o, MatrixField.XW << 3);
  const py = load<f64>(o, MatrixField.YX << 3) * ox + load<f64>(o, MatrixField.YY << 3) * oy + load<f64>(o, MatrixField.YZ << 3) * oz + load<f64>(o, MatrixField.YW << 3);
  const pz = load<f64>(o, MatrixField.ZX << 3) * ox + load<f64>(o, MatrixField.ZY << 3) * oy + load<f64>(o, MatrixField.ZZ << 3) * oz + load<f64>(o, MatrixField.ZW << 3);
  const vx = load<f64>(o, MatrixField.XX << 3) * dx + load<f64>(o, MatrixField.XY << 3) * dy + load<f64>(o, MatrixField.XZ << 3) * dz;
  const vy = load<f64>(o, MatrixField.YX << 3) * dx + load<f64>(o, MatrixField.YY << 3) * dy + load<f64>(o, MatrixField.YZ << 3) * dz;
  const vz = load<f64>(o, MatrixField.ZX << 3) * dx + load<f64>(o, MatrixField.ZY << 3) * dy + load<f64>(o, MatrixField.ZZ << 3) * dz;
  objectOX = px; objectOY = py; objectOZ = pz;
  objectDX = vx; objectDY = vy; objectDZ = vz;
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
  originKX = kx == 0 ? px : kx == 1 ? py : pz;
  originKY = ky == 0 ? px : ky == 1 ? py : pz;
  originKZ = kz == 0 ? px : kz == 1 ? py : pz;
  shearX = dkx / dkz;
  shearY = dky / dkz;
  // 1 / dkz, which is one of the reciprocals below: the same division, once.
  const ix = 1 / vx, iy = 1 / vy, iz = 1 / vz;
  shearZ = kz == 0 ? ix : kz == 1 ? iy : iz;
  byteKX = <usize>kx << 3;
  byteKY = <usize>ky << 3;
  byteKZ = <usize>kz << 3;

  const any = query.anyHit;
  const tieItem = at < query.limitItem;
  const axes = <i32>f64At(at, ItemField.LimitAxes);
  const holes = f64At(at, ItemField.TextureHasHoles) != 0;
  let bestT = query.limitT;
  let bestTriangle: i32 = -1;

  // The slab tests are f32, four children at once (`MeshNodeField`). They only cull, so they must
  // keep every box the f64 ray truly enters before bestT. Each slab distance is taken from the
  // ray's origin rounded to the f32 on the side that can only bring the slab nearer (its near
  // plane) or farther (its far plane), so each is a bound before rounding; the reciprocal's, the
  // subtraction's and the product's rounding (3 units of 2⁻²⁴ at most, relative) are then covered
  // by widening the leave distance by 2⁻²⁰ before it is compared. A NaN (0·∞, a ray in a slab's
  // plane) leaves its axis out: `pmax(acc, t)` is `acc < t ? t : acc` and keeps acc, which only
  // culls less. A reciprocal outside f32's normal range is made NaN so (only an exactly zero
  // component keeps its ∞). Distances below 2⁻¹²⁶ are not covered: no hit lies that close.
  const ascendX = ix >= 0, ascendY = iy >= 0, ascendZ = iz >= 0;
  nearX = ascendX ? MeshNodeField.MinX << 2 : MeshNodeField.MaxX << 2;
  farX = ascendX ? MeshNodeField.MaxX << 2 : MeshNodeField.MinX << 2;
  nearY = ascendY ? MeshNodeField.MinY << 2 : MeshNodeField.MaxY << 2;
  farY = ascendY ? MeshNodeField.MaxY << 2 : MeshNodeField.MinY << 2;
  nearZ = ascendZ ? MeshNodeField.MinZ << 2 : MeshNodeField.MaxZ << 2;
  farZ = ascendZ ? MeshNodeField.MaxZ << 2 : MeshNodeField.MinZ << 2;
  const terms = meshStack;
  setSlabTerm(terms + NEAR_OX, ascendX ? f32Above(px) : f32Below(px));
  setSlabTerm(terms + NEAR_OY, ascendY ? f32Above(py) : f32Below(py));
  setSlabTerm(terms + NEAR_OZ, ascendZ ? f32Above(pz) : f32Below(pz));
  setSlabTerm(terms + FAR_OX, ascendX ? f32Below(px) : f32Above(px));
  setSlabTerm(terms + FAR_OY, ascendY ? f32Below(py) : f32Above(py));
  setSlabTerm(terms + FAR_OZ, ascendZ ? f32Below(pz) : f32Above(pz));
  setSlabTerm(terms + RECIPROCAL_X, f32Reciprocal(vx, ix));
  setSlabTerm(terms + RECIPROCAL_Y, f32Reciprocal(vy, iy));
  setSlabTerm(terms + RECIPROCAL_Z, f32Reciprocal(vz, iz));
  // bestT rounded up, and widened as above for the enter distances kept on the stack.
  let reach = f32Above(bestT);
  let reachWide: f32 = reach * SLAB_WIDENING;
  // The enter distances of the node just tested, slot by slot, then the stack's entries (`MESH_ENTRY_BYTES`).
  const enters = meshStack + MESH_RAY_BYTES;
  const entries = enters + MESH_ENTERS_BYTES;
  let top: usize = 0;
  // The slot being visited: the root node first.
  let child: i32 = 0;
  let count: i32 = -<i32>f64At(record, MeshField.RootBlocks);
  while (true) {
    if (count < 0) {
      // A node of −count blocks, four slots each (`MeshNodeField`): slot k is lane k & 3 of block k >> 2.
      const n = meshNodes + <usize>child * MESH_NODE_BYTES;
      const blocks = <usize>-count;
      let mask: i32 = 0;
      if (ASC_FEATURE_SIMD) {
        // The ray's terms, read from the scratch once per node rather than once per block (3% of
        // the terrain's cast): locals of this branch, as a vector local cannot outlive the branch
        // the scalar build drops.
        const nearOX = v128.load(terms, NEAR_OX), nearOY = v128.load(terms, NEAR_OY), nearOZ = v128.load(terms, NEAR_OZ);
        const farOX = v128.load(terms, FAR_OX), farOY = v128.load(terms, FAR_OY), farOZ = v128.load(terms, FAR_OZ);
        const fx = v128.load(terms, RECIPROCAL_X), fy = v128.load(terms, RECIPROCAL_Y), fz = v128.load(terms, RECIPROCAL_Z);
        const reaches = f32x4.splat(reach);
        // The blocks one after another, not in a loop (camera rays 3.5% faster on the terrain, shadow
        // rays the same): a node has one to `MESH_NODE_BLOCKS` blocks, four.
        mask = blockEntered(n, enters, nearOX, nearOY, nearOZ, farOX, farOY, farOZ, fx, fy, fz, reaches);
        if (blocks > 1) {
          mask |= blockEntered(n + MESH_NODE_BYTES, enters + 16, nearOX, nearOY, nearOZ, farOX, farOY, farOZ, fx, fy, fz, reaches) << 4;
          if (blocks > 2) {
            mask |= blockEntered(n + 2 * MESH_NODE_BYTES, enters + 32, nearOX, nearOY, nearOZ, farOX, farOY, farOZ, fx, fy, fz, reaches) << 8;
            if (blocks > 3) mask |= blockEntered(n + 3 * MESH_NODE_BYTES, enters + 48, nearOX, nearOY, nearOZ, farOX, farOY, farOZ, fx, fy, fz, reaches) << 12;
          }
        }
      } else {
        // The same arithmetic slot by slot: pmax(acc, t) is `acc < t ? t : acc`, pmin(acc, t) is `t < acc ? t : acc`.
        const nearOX = load<f32>(terms, NEAR_OX), nearOY = load<f32>(terms, NEAR_OY), nearOZ = load<f32>(terms, NEAR_OZ);
        const farOX = load<f32>(terms, FAR_OX), farOY = load<f32>(terms, FAR_OY), farOZ = load<f32>(terms, FAR_OZ);
        const fx = load<f32>(terms, RECIPROCAL_X), fy = load<f32>(terms, RECIPROCAL_Y), fz = load<f32>(terms, RECIPROCAL_Z);
        for (let k: usize = 0; k < blocks * <usize>MESH_NODE_WIDTH; k++) {
          const s = slotAt(n, k);
          const enterX: f32 = (load<f32>(s + nearX) - nearOX) * fx;
          const enterY: f32 = (load<f32>(s + nearY) - nearOY) * fy;
          const enterZ: f32 = (load<f32>(s + nearZ) - nearOZ) * fz;
          const leaveX: f32 = (load<f32>(s + farX) - farOX) * fx;
          const leaveY: f32 = (load<f32>(s + farY) - farOY) * fy;
          const leaveZ: f32 = (load<f32>(s + farZ) - farOZ) * fz;
          let enter: f32 = 0;
          enter = enter < enterX ? enterX : enter;
          enter = enter < enterY ? enterY : enter;
          enter = enter < enterZ ? enterZ : enter;
          let leave: f32 = reach;
          leave = leaveX < leave ? leaveX : leave;
          leave = leaveY < leave ? leaveY : leave;
          leave = leaveZ < leave ? leaveZ : leave;
          store<f32>(enters + (k << 2), enter);
          if (enter <= leave * SLAB_WIDENING) mask |= 1 << <i32>k;
        }
      }
      if (mask != 0) {
        if ((mask & (mask - 1)) == 0) {
          // One child entered: straight into it.
          const s = slotAt(n, <usize>ctz<i32>(mask));
          child = load<i32>(s, MeshNodeField.Child << 2);
          count = load<i32>(s, MeshNodeField.Count << 2);
          continue;
        }
        // Several: onto the stack, then into the top one. For the nearest hit they are sorted so
        // that the nearest is on top; any hit will do for an any-hit query, which must visit every
        // box it enters unless it finds one, so it takes them as they come.
        const first = top;
        let left = mask;
        while (left != 0) {
          const k = <usize>ctz<i32>(left);
          left &= left - 1;
          const enter = load<f32>(enters + (k << 2));
          let j = top;
          while (!any && j > first && load<f32>(entries + ((j - 1) << 4), 8) < enter) {
            const from = entries + ((j - 1) << 4);
            store<i32>(from, load<i32>(from), MESH_ENTRY_BYTES);
            store<i32>(from, load<i32>(from, 4), MESH_ENTRY_BYTES + 4);
            store<f32>(from, load<f32>(from, 8), MESH_ENTRY_BYTES + 8);
            j--;
          }
          const s = slotAt(n, k);
          const entry = entries + (j << 4);
          store<i32>(entry, load<i32>(s, MeshNodeField.Child << 2));
          store<i32>(entry, load<i32>(s, MeshNodeField.Count << 2), 4);
          store<f32>(entry, enter, 8);
          top++;
        }
        top--;
        const nearest = entries + (top << 4);
        child = load<i32>(nearest);
        count = load<i32>(nearest, 4);
        continue;
      }
    } else {
      const before = bestTriangle;
      for (let triangle = child; triangle < child + count; triangle++) {
        const corners = meshTriangles + <usize>triangle * TRIANGLE_BYTES;
        const va = meshVertices + <usize>load<i32>(corners) * VERTEX_BYTES;
        const vb = meshVertices + <usize>load<i32>(corners, 4) * VERTEX_BYTES;
        const vc = meshVertices + <usize>load<i32>(corners, 8) * VERTEX_BYTES;
        const okx = originKX, oky = originKY, okz = originKZ, sx = shearX, sy = shearY;
        const bx = byteKX, by = byteKY, bz = byteKZ;
        const aKz = load<f64>(va + bz) - okz, bKz = load<f64>(vb + bz) - okz, cKz = load<f64>(vc + bz) - okz;
        const aX = load<f64>(va + bx) - okx - sx * aKz, aY = load<f64>(va + by) - oky - sy * aKz;
        const bX = load<f64>(vb + bx) - okx - sx * bKz, bY = load<f64>(vb + by) - oky - sy * bKz;
        const cX = load<f64>(vc + bx) - okx - sx * cKz, cY = load<f64>(vc + by) - oky - sy * cKz;
        const u = cX * bY - cY * bX;
        const v = aX * cY - aY * cX;
        const w = bX * aY - bY * aX;
        if ((u < 0 || v < 0 || w < 0) && (u > 0 || v > 0 || w > 0)) continue;
        const det = u + v + w;
        if (det == 0) continue;
        const sz = shearZ;
        const t = (u * (sz * aKz) + v * (sz * bKz) + w * (sz * cKz)) / det;
        if (!(t > 0 && (t < bestT || (t == bestT && (bestTriangle < 0 ? tieItem : triangle < bestTriangle))))) continue;
        if (axes != 0) {
          const x = objectOX + t * objectDX, y = objectOY + t * objectDY, z = objectOZ + t * objectDZ;
          if ((axes & 1) != 0 && (x < f64At(at, ItemField.Limits) || x > f64At(at, ItemField.Limits + 1))) continue;
          if ((axes & 2) != 0 && (y < f64At(at, ItemField.Limits + 2) || y > f64At(at, ItemField.Limits + 3))) continue;
          if ((axes & 4) != 0 && (z < f64At(at, ItemField.Limits + 4) || z > f64At(at, ItemField.Limits + 5))) continue;
        }
        if (holes) {
          surface.surfaceTriangle = triangle;
          surface.surfaceW0 = u / det;
          surface.surfaceW1 = v / det;
          surface.surfaceW2 = w / det;
          surface.setSurfacePoint(objectOX + t * objectDX, objectOY + t * objectDY, objectOZ + t * objectDZ);
          if (textureShowsHole(at, ShapeTag.Mesh)) continue;
        }
        bestT = t;
        bestTriangle = triangle;
        bestU = u; bestV = v; bestW = w; bestDet = det;
        if (any) break;
      }
      if (bestTriangle != before) {
        if (any) break;
        reach = f32Above(bestT);
        reachWide = reach * SLAB_WIDENING;
      }
    }
    // Back to the nearest slot on the stack that the ray still reaches before bestT.
    let resumed = false;
    while (top > 0) {
      top--;
      const entry = entries + (top << 4);
      if (load<f32>(entry, 8) <= reachWide) {
        child = load<i32>(entry);
        count = load<i32>(entry, 4);
        resumed = true;
        break;
      }
    }
    if (!resumed) break;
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
