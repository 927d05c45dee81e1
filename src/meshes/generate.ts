/**
 * Generated triangle meshes: pure functions of their parameters, for tests (an icosphere against
 * the analytic sphere), the gallery (a torus knot) and the benchmark (a terrain of a million
 * triangles). Every mesh is closed or a height field with triangles wound counter-clockwise seen
 * from outside (above), so the right-hand face normal points out; normals are exact where the
 * surface is known analytically (the sphere, the knot's tube, the height field's gradient).
 */

import type { TriangleMesh } from '../scene-lang/scene-graph.ts';

/** The icosahedron's 12 vertices (before normalising): cyclic permutations of (0, ±1, ±φ). */
function icosahedron(): { positions: number[]; triangles: number[] } {
  const phi = (1 + Math.sqrt(5)) / 2;
  const positions = [
    -1, phi, 0, 1, phi, 0, -1, -phi, 0, 1, -phi, 0,
    0, -1, phi, 0, 1, phi, 0, -1, -phi, 0, 1, -phi,
    phi, 0, -1, phi, 0, 1, -phi, 0, -1, -phi, 0, 1,
  ];
  // Counter-clockwise seen from outside.
  const triangles = [
    0, 11, 5, 0, 5, 1, 0, 1, 7, 0, 7, 10, 0, 10, 11,
    1, 5, 9, 5, 11, 4, 11, 10, 2, 10, 7, 6, 7, 1, 8,
    3, 9, 4, 3, 4, 2, 3, 2, 6, 3, 6, 8, 3, 8, 9,
    4, 9, 5, 2, 4, 11, 6, 2, 10, 8, 6, 7, 9, 8, 1,
  ];
  return { positions, triangles };
}

/**
 * A sphere of `radius` about the origin: the icosahedron with every triangle split in four
 * `subdivisions` times, 20·4^k triangles and 10·4^k + 2 shared vertices. Each vertex is a unit
 * direction times `radius`, so it lies on the sphere to rounding, and its normal is that direction.
 * No texture coordinates (a seamless sphere has none that are continuous).
 */
export function icosphere(subdivisions: number, radius: number): TriangleMesh {
  if (!Number.isInteger(subdivisions) || subdivisions < 0 || subdivisions > 10) {
    throw new RangeError(`icosphere: subdivisions must be an integer in [0, 10], not ${subdivisions}`);
  }
  const { positions: corners, triangles: faces } = icosahedron();
  // Unit directions, refined in place; the midpoint of an edge is made once and shared.
  const directions: number[] = [];
  const addDirection = (x: number, y: number, z: number): number => {
    const length = Math.hypot(x, y, z);
    directions.push(x / length, y / length, z / length);
    return directions.length / 3 - 1;
  };
  for (let i = 0; i < corners.length; i += 3) addDirection(corners[i], corners[i + 1], corners[i + 2]);
  let triangles = faces;
  for (let level = 0; level < subdivisions; level++) {
    const midpoints = new Map<number, number>();
    const vertexCount = directions.length / 3;
    const midpoint = (a: number, b: number): number => {
      const key = a < b ? a * vertexCount + b : b * vertexCount + a;
      let index = midpoints.get(key);
      if (index === undefined) {
        index = addDirection(
          directions[3 * a] + directions[3 * b],
          directions[3 * a + 1] + directions[3 * b + 1],
          directions[3 * a + 2] + directions[3 * b + 2],
        );
        midpoints.set(key, index);
      }
      return index;
    };
    const finer: number[] = [];
    for (let t = 0; t < triangles.length; t += 3) {
      const a = triangles[t], b = triangles[t + 1], c = triangles[t + 2];
      const ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
      finer.push(a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca);
    }
    triangles = finer;
  }
  const normals = new Float64Array(directions);
  const positions = new Float64Array(normals.length);
  for (let i = 0; i < normals.length; i++) positions[i] = normals[i] * radius;
  return { positions, triangles: new Uint32Array(triangles), normals, uvs: null };
}

export interface TorusKnotOptions {
  /** Turns around the torus's axis. */
  readonly p?: number;
  /** Turns through the torus's hole. */
  readonly q?: number;
  /** The torus's radius, from its axis to the centre of the knot's path. */
  readonly radius?: number;
  /** The radius of the tube swept along the path. */
  readonly tube?: number;
  /** Vertices along the path and around the tube. */
  readonly tubularSegments?: number;
  readonly radialSegments?: number;
}

/** A point of the (p, q) torus-knot path at parameter u into `out` (offset o). */
function knotPoint(u: number, p: number, q: number, radius: number, out: Float64Array, o: number): void {
  const quOverP = (q / p) * u;
  const r = radius * (2 + Math.cos(quOverP)) * 0.5;
  out[o] = r * Math.cos(u);
  out[o + 1] = r * Math.sin(u);
  out[o + 2] = radius * Math.sin(quOverP) * 0.5;
}

/**
 * A tube of radius `tube` swept along a (p, q) torus knot about the z axis, closed (the path and
 * the tube wrap, so vertices are shared across both seams): 2·tubularSegments·radialSegments
 * triangles. The tube's frame follows the path (tangent, and the path's sum with a point just
 * ahead, as three.js does), so a vertex is its path point plus `tube` along a unit direction,
 * which is its exact normal. Texture coordinates are null (they would need a seam).
 */
export function torusKnot(options: TorusKnotOptions = {}): TriangleMesh {
  const { p = 2, q = 3, radius = 1, tube = 0.3, tubularSegments = 256, radialSegments = 32 } = options;
  if (!(tubularSegments >= 3 && radialSegments >= 3 && Number.isInteger(tubularSegments) && Number.isInteger(radialSegments))) {
    throw new RangeError('torusKnot: segments must be integers of at least 3');
  }
  const vertexCount = tubularSegments * radialSegments;
  const positions = new Float64Array(3 * vertexCount);
  const normals = new Float64Array(3 * vertexCount);
  const here = new Float64Array(3);
  const ahead = new Float64Array(3);
  for (let i = 0; i < tubularSegments; i++) {
    const u = (i / tubularSegments) * p * Math.PI * 2;
    knotPoint(u, p, q, radius, here, 0);
    knotPoint(u + 0.01, p, q, radius, ahead, 0);
    // Tangent T, then B = T × (here + ahead) and N = B × T: an orthonormal frame across the path.
    let tx = ahead[0] - here[0], ty = ahead[1] - here[1], tz = ahead[2] - here[2];
    const sx = ahead[0] + here[0], sy = ahead[1] + here[1], sz = ahead[2] + here[2];
    let bx = ty * sz - tz * sy, by = tz * sx - tx * sz, bz = tx * sy - ty * sx;
    let nx = by * tz - bz * ty, ny = bz * tx - bx * tz, nz = bx * ty - by * tx;
    const bLength = Math.hypot(bx, by, bz), nLength = Math.hypot(nx, ny, nz), tLength = Math.hypot(tx, ty, tz);
    bx /= bLength; by /= bLength; bz /= bLength;
    nx /= nLength; ny /= nLength; nz /= nLength;
    tx /= tLength; ty /= tLength; tz /= tLength;
    for (let j = 0; j < radialSegments; j++) {
      const v = (j / radialSegments) * Math.PI * 2;
      const cx = Math.cos(v), cy = Math.sin(v);
      let dx = cx * nx + cy * bx, dy = cx * ny + cy * by, dz = cx * nz + cy * bz;
      const length = Math.hypot(dx, dy, dz);
      dx /= length; dy /= length; dz /= length;
      const k = 3 * (i * radialSegments + j);
      positions[k] = here[0] + tube * dx;
      positions[k + 1] = here[1] + tube * dy;
      positions[k + 2] = here[2] + tube * dz;
      normals[k] = dx;
      normals[k + 1] = dy;
      normals[k + 2] = dz;
    }
  }
  const triangles = new Uint32Array(6 * vertexCount);
  let t = 0;
  for (let i = 0; i < tubularSegments; i++) {
    const nextI = (i + 1) % tubularSegments;
    for (let j = 0; j < radialSegments; j++) {
      const nextJ = (j + 1) % radialSegments;
      const a = i * radialSegments + j, b = nextI * radialSegments + j;
      const c = nextI * radialSegments + nextJ, d = i * radialSegments + nextJ;
      // Around the tube the angle runs N → B, and (N, B, T) is right-handed, so (a, d, b) and
      // (b, d, c) are counter-clockwise seen from outside the tube.
      triangles[t++] = a; triangles[t++] = d; triangles[t++] = b;
      triangles[t++] = b; triangles[t++] = d; triangles[t++] = c;
    }
  }
  return { positions, triangles, normals, uvs: null };
}

export interface TerrainOptions {
  /** The width and depth of the square, centred on the origin in x and y. */
  readonly size?: number;
  /** The largest height above (and depth below) z = 0. */
  readonly height?: number;
}

/** The sines the terrain sums: wave numbers (in cycles over the square) and a weight. */
const TERRAIN_WAVES: readonly (readonly [kx: number, ky: number, phase: number, weight: number])[] = [
  [1.0, 0.6, 0.3, 0.5],
  [-0.7, 1.3, 1.1, 0.25],
  [2.9, 2.3, 2.0, 0.12],
  [-4.1, 5.3, 0.7, 0.08],
  [9.7, -7.9, 1.9, 0.05],
];
const TERRAIN_WEIGHT = TERRAIN_WAVES.reduce((sum, wave) => sum + wave[3], 0);

/**
 * A height field z = h(x, y) over a `size`-wide square: (side + 1)² vertices on a regular grid,
 * 2·side² triangles (side 707 gives 999 698). h is a fixed sum of sines (deterministic, with no
 * seed to keep), scaled so |h| ≤ `height`; normals come from its exact gradient, and texture
 * coordinates run from 0 to 1 across the square.
 */
export function terrain(side: number, options: TerrainOptions = {}): TriangleMesh {
  const { size = 100, height = 8 } = options;
  if (!Number.isInteger(side) || side < 1 || side > 4096) {
    throw new RangeError(`terrain: side must be an integer in [1, 4096], not ${side}`);
  }
  const row = side + 1;
  const vertexCount = row * row;
  const positions = new Float64Array(3 * vertexCount);
  const normals = new Float64Array(3 * vertexCount);
  const uvs = new Float64Array(2 * vertexCount);
  const amplitude = height / TERRAIN_WEIGHT;
  const waveScale = (2 * Math.PI) / size;
  for (let j = 0; j < row; j++) {
    for (let i = 0; i < row; i++) {
      const s = i / side, t = j / side;
      const x = (s - 0.5) * size, y = (t - 0.5) * size;
      let h = 0, dhdx = 0, dhdy = 0;
      for (const [kx, ky, phase, weight] of TERRAIN_WAVES) {
        const angle = waveScale * (kx * x + ky * y) + phase;
        h += weight * Math.sin(angle);
        const slope = weight * Math.cos(angle) * waveScale;
        dhdx += slope * kx;
        dhdy += slope * ky;
      }
      h *= amplitude;
      dhdx *= amplitude;
      dhdy *= amplitude;
      const v = j * row + i;
      positions[3 * v] = x;
      positions[3 * v + 1] = y;
      positions[3 * v + 2] = h;
      // The normal of z = h(x, y) is (−∂h/∂x, −∂h/∂y, 1), normalised.
      const length = Math.hypot(dhdx, dhdy, 1);
      normals[3 * v] = -dhdx / length;
      normals[3 * v + 1] = -dhdy / length;
      normals[3 * v + 2] = 1 / length;
      uvs[2 * v] = s;
      uvs[2 * v + 1] = t;
    }
  }
  const triangles = new Uint32Array(6 * side * side);
  let k = 0;
  for (let j = 0; j < side; j++) {
    for (let i = 0; i < side; i++) {
      const a = j * row + i, b = a + 1, c = a + row + 1, d = a + row;
      // x grows with i and y with j, so a → b → c is counter-clockwise seen from above (+z).
      triangles[k++] = a; triangles[k++] = b; triangles[k++] = c;
      triangles[k++] = a; triangles[k++] = c; triangles[k++] = d;
    }
  }
  return { positions, triangles, normals, uvs };
}
