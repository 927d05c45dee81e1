import { describe, expect, it } from 'vitest';
import { icosphere, terrain, torusKnot } from '../../src/meshes/generate.ts';
import type { TriangleMesh } from '../../src/scene-lang/scene-graph.ts';

/** The unnormalised right-hand normal of triangle t. */
function faceNormal(mesh: TriangleMesh, t: number): [number, number, number] {
  const p = mesh.positions;
  const [a, b, c] = [mesh.triangles[3 * t], mesh.triangles[3 * t + 1], mesh.triangles[3 * t + 2]];
  const e1 = [p[3 * b] - p[3 * a], p[3 * b + 1] - p[3 * a + 1], p[3 * b + 2] - p[3 * a + 2]];
  const e2 = [p[3 * c] - p[3 * a], p[3 * c + 1] - p[3 * a + 1], p[3 * c + 2] - p[3 * a + 2]];
  return [e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]];
}

/** Every directed edge occurs once and its reverse once: the surface is closed and consistently wound. */
function expectClosedAndConsistent(mesh: TriangleMesh): void {
  const vertexCount = mesh.positions.length / 3;
  const directed = new Set<number>();
  for (let t = 0; t < mesh.triangles.length; t += 3) {
    for (let e = 0; e < 3; e++) {
      const from = mesh.triangles[t + e], to = mesh.triangles[t + ((e + 1) % 3)];
      const key = from * vertexCount + to;
      expect(directed.has(key)).toBe(false);
      directed.add(key);
    }
  }
  for (const key of directed) {
    const from = Math.floor(key / vertexCount), to = key % vertexCount;
    expect(directed.has(to * vertexCount + from)).toBe(true);
  }
}

/** Every face normal points the way of its vertices' normals, and every normal is unit. */
function expectOutwardUnitNormals(mesh: TriangleMesh): void {
  const n = mesh.normals;
  expect(n.length).toBe(mesh.positions.length);
  for (let v = 0; v < n.length; v += 3) expect(Math.abs(Math.hypot(n[v], n[v + 1], n[v + 2]) - 1)).toBeLessThan(1e-12);
  let wrong = 0;
  for (let t = 0; t < mesh.triangles.length / 3; t++) {
    const face = faceNormal(mesh, t);
    for (let k = 0; k < 3; k++) {
      const v = mesh.triangles[3 * t + k];
      if (face[0] * n[3 * v] + face[1] * n[3 * v + 1] + face[2] * n[3 * v + 2] <= 0) wrong++;
    }
  }
  expect(wrong).toBe(0);
}

describe('icosphere', () => {
  it('has 20·4^k triangles over 10·4^k + 2 shared vertices', () => {
    for (let k = 0; k <= 4; k++) {
      const mesh = icosphere(k, 1);
      expect(mesh.triangles.length / 3).toBe(20 * 4 ** k);
      expect(mesh.positions.length / 3).toBe(10 * 4 ** k + 2);
      expect(mesh.uvs).toBeNull();
    }
  });

  it('puts every vertex on the sphere with the exact normal', () => {
    const radius = 2.5;
    const mesh = icosphere(3, radius);
    const { positions: p, normals: n } = mesh;
    for (let v = 0; v < p.length; v += 3) {
      expect(Math.abs(Math.hypot(p[v], p[v + 1], p[v + 2]) - radius)).toBeLessThan(1e-14 * radius * 4);
      for (let c = 0; c < 3; c++) expect(p[v + c]).toBe(n[v + c] * radius);
    }
  });

  it('is closed and wound counter-clockwise seen from outside', () => {
    const mesh = icosphere(2, 1);
    expectClosedAndConsistent(mesh);
    expectOutwardUnitNormals(mesh);
  });

  it('rejects a subdivision count it cannot mean', () => {
    expect(() => icosphere(-1, 1)).toThrow(RangeError);
    expect(() => icosphere(1.5, 1)).toThrow(RangeError);
  });
});

describe('torus knot', () => {
  it('is a closed tube of 2·tubular·radial triangles with outward unit normals', () => {
    const mesh = torusKnot({ tubularSegments: 64, radialSegments: 8 });
    expect(mesh.triangles.length / 3).toBe(2 * 64 * 8);
    expect(mesh.positions.length / 3).toBe(64 * 8);
    expectClosedAndConsistent(mesh);
    expectOutwardUnitNormals(mesh);
  });

  it('places each vertex one tube radius from the path along its normal', () => {
    const tube = 0.25;
    const mesh = torusKnot({ tube, tubularSegments: 32, radialSegments: 6 });
    // The tube's centre at a path point is the mean of its ring (a regular polygon about it).
    for (let i = 0; i < 32; i++) {
      const centre = [0, 0, 0];
      for (let j = 0; j < 6; j++) for (let c = 0; c < 3; c++) centre[c] += mesh.positions[3 * (i * 6 + j) + c] / 6;
      for (let j = 0; j < 6; j++) {
        const v = 3 * (i * 6 + j);
        for (let c = 0; c < 3; c++) expect(mesh.positions[v + c] - tube * mesh.normals[v + c]).toBeCloseTo(centre[c], 12);
      }
    }
  });
});

describe('terrain', () => {
  it('has 2·side² triangles, and about a million at side 707', () => {
    const small = terrain(10);
    expect(small.triangles.length / 3).toBe(200);
    expect(small.positions.length / 3).toBe(121);
    expect(terrain(707).triangles.length / 3).toBe(999_698);
  });

  it('is deterministic, bounded by its height and faces up', () => {
    const a = terrain(40, { size: 50, height: 3 });
    const b = terrain(40, { size: 50, height: 3 });
    expect(a.positions).toEqual(b.positions);
    expect(a.triangles).toEqual(b.triangles);
    for (let v = 0; v < a.positions.length; v += 3) {
      expect(Math.abs(a.positions[v + 2])).toBeLessThanOrEqual(3);
      expect(Math.abs(a.positions[v])).toBeLessThanOrEqual(25);
    }
    expectOutwardUnitNormals(a);
    for (let t = 0; t < a.triangles.length / 3; t++) expect(faceNormal(a, t)[2]).toBeGreaterThan(0);
  });

  it('gives normals of the height field that agree with its finite differences', () => {
    const side = 800, size = 100;
    const mesh = terrain(side, { size, height: 8 });
    const row = side + 1, step = size / side;
    const z = (i: number, j: number) => mesh.positions[3 * (j * row + i) + 2];
    // Central differences over one and two steps, combined (Richardson) so their error is O(step⁴).
    const derivative = (f: (d: number) => number) => (4 * (f(1) - f(-1)) / (2 * step) - (f(2) - f(-2)) / (4 * step)) / 3;
    for (const [i, j] of [[10, 10], [400, 75], [702, 797], [246, 500]]) {
      const dhdx = derivative((d) => z(i + d, j));
      const dhdy = derivative((d) => z(i, j + d));
      const length = Math.hypot(dhdx, dhdy, 1);
      const v = 3 * (j * row + i);
      expect(mesh.normals[v]).toBeCloseTo(-dhdx / length, 5);
      expect(mesh.normals[v + 1]).toBeCloseTo(-dhdy / length, 5);
      expect(mesh.normals[v + 2]).toBeCloseTo(1 / length, 5);
    }
  });

  it('spans texture coordinates 0 to 1 across the square', () => {
    const mesh = terrain(4);
    expect(mesh.uvs).not.toBeNull();
    expect([mesh.uvs![0], mesh.uvs![1]]).toEqual([0, 0]);
    expect([mesh.uvs![2 * 24], mesh.uvs![2 * 24 + 1]]).toEqual([1, 1]);
  });
});
