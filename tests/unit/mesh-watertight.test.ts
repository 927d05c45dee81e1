/**
 * Watertightness: a million rays from outside a closed mesh, each aimed exactly at one of its
 * vertices or at a point on one of its edges (where two triangles meet: the rays a test that is
 * not watertight lets slip through), and entering it there, must all hit it. The item rotates,
 * moves and scales the mesh unevenly, so the test runs in object space, on rays that are not of
 * unit length there.
 *
 * A ray only grazing the surface (along a silhouette edge, or touching a vertex from outside every
 * face around it) meets it in a single point, which a test may count or not: such rays are not
 * asked. So each ray comes from in front of every face at its target, which for a convex mesh is
 * outside it, and then the exact ray passes through the solid.
 */

import { describe, expect, it } from 'vitest';
import { icosphere } from '../../src/meshes/generate.ts';
import { KernelProbe, packScene } from '../../src/tracer/index.ts';
import type { TriangleMesh } from '../../src/scene-lang/index.ts';
import { meshScene, triangleMesh } from '../support/mesh-scenes.ts';
import { seededRandom } from '../../scripts/support/seeded-random.ts';

const RAYS = 1_000_000;

/**
 * A closed cube of n × n squares a face, each split in two triangles, wound outwards, with its
 * corners at 0 and n: every vertex exactly representable, where a test that is not watertight
 * leaks most (a ray through a vertex meets the same numbers in every triangle around it).
 */
function gridCube(n: number): TriangleMesh {
  const positions: number[] = [];
  const index = new Map<string, number>();
  const vertex = (x: number, y: number, z: number) => {
    const key = `${x},${y},${z}`;
    if (!index.has(key)) {
      index.set(key, positions.length / 3);
      positions.push(x, y, z);
    }
    return index.get(key)!;
  };
  const triangles: number[] = [];
  // Each face: an axis, its side (0 or n), and the two axes across it in the order that winds it outwards.
  for (let axis = 0; axis < 3; axis++) {
    for (const side of [0, n]) {
      const [u, v] = side === n ? [(axis + 1) % 3, (axis + 2) % 3] : [(axis + 2) % 3, (axis + 1) % 3];
      const at = (i: number, j: number) => {
        const c = [0, 0, 0];
        c[axis] = side;
        c[u] = i;
        c[v] = j;
        return vertex(c[0], c[1], c[2]);
      };
      for (let i = 0; i < n; i++) {
        for (let j = 0; j < n; j++) {
          const [a, b, c, d] = [at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)];
          // Alternate the diagonal, so vertices meet four or eight triangles.
          if ((i + j) % 2 === 0) triangles.push(a, b, c, a, c, d);
          else triangles.push(a, b, d, b, c, d);
        }
      }
    }
  }
  return triangleMesh(positions, triangles);
}

/**
 * Traces `rays` rays at the vertices and edges of the closed, convex `mesh` drawn by the item of
 * `text` (its transform scaled by `scale` along the object axes) and returns how many missed.
 */
function missedRays(mesh: TriangleMesh, text: string, scale: readonly number[], rays: number, seed: number) {
  const scene = meshScene(text, [mesh], [{ mesh: 0 }]);
  // worldFromObject · diag(scale), and its inverse (column-major 4×4s).
  const world = scene.items.worldFromObject;
  const object = scene.items.objectFromWorld;
  for (let column = 0; column < 3; column++) for (let row = 0; row < 3; row++) world[column * 4 + row] *= scale[column];
  for (let column = 0; column < 4; column++) for (let row = 0; row < 3; row++) object[column * 4 + row] /= scale[row];
  const tracer = new KernelProbe(packScene(scene));
  const toWorld = (x: number, y: number, z: number, out: number[]) => {
    for (let row = 0; row < 3; row++) out[row] = world[row] * x + world[4 + row] * y + world[8 + row] * z + world[12 + row];
  };

  const p = mesh.positions;
  const t = mesh.triangles;
  const triangles = t.length / 3;
  // Each face's outward normal (object space), and the faces around each vertex and each edge.
  const faceNormals = new Float64Array(triangles * 3);
  const vertexFaces: number[][] = Array.from({ length: p.length / 3 }, () => []);
  const edgeFaces = new Map<string, number[]>();
  const edgeKey = (a: number, b: number) => (a < b ? `${a},${b}` : `${b},${a}`);
  for (let f = 0; f < triangles; f++) {
    const [a, b, c] = [t[f * 3] * 3, t[f * 3 + 1] * 3, t[f * 3 + 2] * 3];
    const e1 = [p[b] - p[a], p[b + 1] - p[a + 1], p[b + 2] - p[a + 2]];
    const e2 = [p[c] - p[a], p[c + 1] - p[a + 1], p[c + 2] - p[a + 2]];
    faceNormals.set([e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]], f * 3);
    for (let k = 0; k < 3; k++) {
      vertexFaces[t[f * 3 + k]].push(f);
      const key = edgeKey(t[f * 3 + k], t[f * 3 + ((k + 1) % 3)]);
      edgeFaces.set(key, [...(edgeFaces.get(key) ?? []), f]);
    }
  }
  // Closed: every edge has two faces.
  expect([...edgeFaces.values()].every((faces) => faces.length === 2)).toBe(true);

  const random = seededRandom(seed);
  const target = [0, 0, 0];
  const origin = [0, 0, 0];
  let missed = 0;
  let firstMiss: number[] | null = null;
  for (let ray = 0; ray < rays; ) {
    const triangle = Math.floor(random() * triangles);
    const corner = Math.floor(random() * 3);
    const ia = t[triangle * 3 + corner], ib = t[triangle * 3 + ((corner + 1) % 3)];
    const a = ia * 3, b = ib * 3;
    // A third of the rays at a vertex, the rest at a point along an edge (half of those within 1e-9 of its ends).
    const kind = ray % 3;
    const s = kind === 0 ? 0 : kind === 1 ? random() : random() < 0.5 ? 1e-9 * random() : 1 - 1e-9 * random();
    const x = p[a] + s * (p[b] - p[a]), y = p[a + 1] + s * (p[b + 1] - p[a + 1]), z = p[a + 2] + s * (p[b + 2] - p[a + 2]);
    // From a random direction w in object space, in front of every face at the target.
    const u = 2 * random() - 1, phi = 2 * Math.PI * random(), distance = 1 + 100 * random();
    const r = Math.sqrt(1 - u * u);
    const wx = r * Math.cos(phi), wy = r * Math.sin(phi), wz = u;
    // Within 1e-9 of a vertex, the rounding of the target moves it off the edge by more than the
    // solid is wide there unless the ray is in front of every face around the vertex too.
    const faces = kind === 0 || (kind === 2 && s < 0.5) ? vertexFaces[ia] : kind === 2 ? vertexFaces[ib] : edgeFaces.get(edgeKey(ia, ib))!;
    if (!faces.every((f) => faceNormals[f * 3] * wx + faceNormals[f * 3 + 1] * wy + faceNormals[f * 3 + 2] * wz > 0)) continue;
    ray++;
    toWorld(x, y, z, target);
    toWorld(x + distance * wx, y + distance * wy, z + distance * wz, origin);
    let dx = target[0] - origin[0], dy = target[1] - origin[1], dz = target[2] - origin[2];
    const length = Math.hypot(dx, dy, dz);
    dx /= length; dy /= length; dz /= length;
    if (tracer.probe(origin[0], origin[1], origin[2], dx, dy, dz) === null) {
      missed++;
      firstMiss ??= [ray, origin[0], origin[1], origin[2], dx, dy, dz];
    }
  }
  return { missed, firstMiss };
}

describe('the watertight ray–triangle test', () => {
  it(`lets none of ${RAYS} rays aimed at the edges and vertices of closed meshes through`, () => {
    // An icosphere turned, moved and scaled unevenly; a cube of exact vertices as it is, and turned.
    const sphere = missedRays(icosphere(3, 10), 'item {\n type sphere\n coords 3 -2 1\n rot 17 29 41\n}\n', [1, 2, 0.5], RAYS / 2, 1234);
    const cube = missedRays(gridCube(6), 'item {\n type sphere\n}\n', [1, 1, 1], RAYS / 4, 99);
    const turned = missedRays(gridCube(6), 'item {\n type sphere\n rot 0 0 45\n}\n', [1, 1, 1], RAYS / 4, 7);
    expect({ sphere, cube, turned }).toEqual({ sphere: { missed: 0, firstMiss: null }, cube: { missed: 0, firstMiss: null }, turned: { missed: 0, firstMiss: null } });
  });

  it('hits rays along the axes exactly through the vertices and edges of a cube, where edge functions are exactly zero', () => {
    const n = 6;
    const tracer = new KernelProbe(packScene(meshScene('item {\n type sphere\n}\n', [gridCube(n)], [{ mesh: 0 }])));
    const missed: number[][] = [];
    let rays = 0;
    // Every point of the half-unit grid on each face: vertices, edge midpoints (straight and diagonal), square centres.
    for (let axis = 0; axis < 3; axis++) {
      for (const side of [0, n]) {
        for (let i = 0; i <= 2 * n; i++) {
          for (let j = 0; j <= 2 * n; j++) {
            const o = [0, 0, 0];
            const d = [0, 0, 0];
            o[axis] = side === n ? n + 5 : -5;
            d[axis] = side === n ? -1 : 1;
            o[(axis + 1) % 3] = i / 2;
            o[(axis + 2) % 3] = j / 2;
            rays++;
            if (tracer.probe(o[0], o[1], o[2], d[0], d[1], d[2])?.t !== 5) missed.push(o);
          }
        }
      }
    }
    expect(rays).toBe(6 * 13 * 13);
    expect(missed).toEqual([]);
  });
});
