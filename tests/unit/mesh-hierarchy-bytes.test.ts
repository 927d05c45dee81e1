/**
 * The mesh hierarchy's build (`buildMeshHierarchy`) writes the same bytes as it did when these
 * digests were taken: the packed nodes, the triangles in leaf order and the padded box. A change
 * that only makes the build faster must leave every digest as it is (images, and the walk's
 * measurements, depend on the exact tree); one that means to change the tree changes them here,
 * on purpose, with the images checked.
 */

import { createHash } from 'node:crypto';
import { describe, expect, it } from 'vitest';
import { icosphere, terrain, torusKnot } from '../../src/meshes/generate.ts';
import type { TriangleMesh } from '../../src/scene-lang/scene-graph.ts';
import { buildMeshHierarchy } from '../../src/tracer/pack/mesh-bvh.ts';
import { terrainMesh } from '../../bench/terrain.ts';

/** The first 16 hex digits of the SHA-256 of the hierarchy's node count, nodes, triangles and bounds. */
function hierarchyDigest(mesh: TriangleMesh): string {
  const h = buildMeshHierarchy(mesh);
  return createHash('sha256')
    .update(new Uint8Array(Int32Array.of(h.nodeCount).buffer))
    .update(new Uint8Array(h.nodes))
    .update(new Uint8Array(h.triangles.buffer, h.triangles.byteOffset, h.triangles.byteLength))
    .update(new Uint8Array(h.bounds.buffer, h.bounds.byteOffset, h.bounds.byteLength))
    .digest('hex')
    .slice(0, 16);
}

/** A mesh of these positions and corners, with no normals' meaning (the build reads positions alone). */
function meshOf(positions: ArrayLike<number>, triangles: ArrayLike<number>): TriangleMesh {
  return { positions: Float64Array.from(positions), triangles: Uint32Array.from(triangles), normals: new Float64Array(positions.length), uvs: null };
}

/** A seeded soup of `count` triangles: small ones scattered in a box, some repeated, some on ±0 planes. */
function soup(count: number, seed: number): TriangleMesh {
  let state = seed >>> 0;
  const random = () => ((state = (Math.imul(state, 1664525) + 1013904223) >>> 0) / 2 ** 32);
  const positions: number[] = [];
  const triangles: number[] = [];
  for (let t = 0; t < count; t++) {
    if (t % 17 === 16) {
      // A repeat of an earlier triangle: the same corners, the same code.
      const earlier = Math.floor(random() * t);
      triangles.push(triangles[3 * earlier], triangles[3 * earlier + 1], triangles[3 * earlier + 2]);
      continue;
    }
    const x = random() * 200 - 100, y = random() * 50 - 25, z = random() * 80;
    const size = random() < 0.05 ? 20 : 0.5;
    for (let k = 0; k < 3; k++) {
      const flat = t % 29 === 0 ? (k === 0 ? -0 : 0) : z + random() * size;
      positions.push(x + random() * size, y + random() * size, flat);
      triangles.push(positions.length / 3 - 1);
    }
  }
  return meshOf(positions, triangles);
}

describe('the mesh hierarchy build', () => {
  it('writes the same bytes for the benchmark\'s terrain of a million triangles', () => {
    expect(hierarchyDigest(terrainMesh())).toBe('280a35b84a6335c9');
  });

  it('writes the same bytes for generated meshes', () => {
    expect(hierarchyDigest(terrain(160, { size: 60, height: 5 }))).toBe('e7130d9c77e1ec47');
    expect(hierarchyDigest(terrain(40, { size: 10, height: 0 }))).toBe('d7acd119b69599d0');
    expect(hierarchyDigest(torusKnot())).toBe('bd2e60daffcce13a');
    expect(hierarchyDigest(icosphere(4, 2))).toBe('34afc242e3e78646');
  });

  it('writes the same bytes for a soup of triangles, repeats and ±0 among them', () => {
    expect(hierarchyDigest(soup(30_000, 7))).toBe('dd51dc8e29a36d81');
    expect(hierarchyDigest(soup(3_000, 11))).toBe('f04bdea2079d9c81');
  });

  it('writes the same bytes for the edge cases: one code, one triangle, none, and vertices no triangle uses', () => {
    const same = meshOf([0, 0, 0, 1, 0, 0, 0, 1, 0], Array.from({ length: 3 * 1000 }, (_, k) => k % 3));
    expect(hierarchyDigest(same)).toBe('6e8da8fde0fe3ba1');
    expect(hierarchyDigest(meshOf([0, 0, 0, 1, 0, 0, 0, 1, 0], [0, 1, 2]))).toBe('c2b365f3633aefff');
    expect(hierarchyDigest(meshOf([], []))).toBe('dd9bc70e1e4b48b6');
    // Far vertices no triangle uses: the codes' cube is the triangles' box, not the vertices'.
    const unused = soup(2_000, 3);
    const far = meshOf([...unused.positions, 1e6, -1e6, 5e5, -3e5, 2e6, -7], unused.triangles);
    expect(hierarchyDigest(far)).toBe('a04111f189e45272');
  });
});
