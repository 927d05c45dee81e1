/**
 * Triangle meshes in the tracer: the watertight ray–triangle test at known barycentrics, on edges
 * and vertices; the mesh hierarchy's structure and its walk against testing every triangle; the
 * icosphere's silhouette against the analytic sphere's; limits and texture holes that pass a
 * candidate triangle over; the packed sections (one copy per mesh, bytes per triangle) and
 * repacking. Watertightness under a million rays is `mesh-watertight.test.ts`.
 */

import { describe, expect, it } from 'vitest';
import { icosphere, terrain, torusKnot } from '../../src/meshes/generate.ts';
import type { Scene, TriangleMesh } from '../../src/scene-lang/index.ts';
import { renderWithWorkers } from '../../src/node/render-file.ts';
import { shownImage } from '../../src/node/render-image.ts';
import { KernelProbe, KernelRayCaster, packForWorkers, packScene, packSharedScene, renderSamples, repackScene, sharedScenesAvailable, type PackedScene } from '../../src/tracer/index.ts';
import { CAST_RAY_FIELDS, Header, MAX_MESH_DEPTH, MESH_NODE_BLOCKS, MESH_NODE_BYTES, MESH_NODE_WIDTH, MESH_STRIDE, MeshField, MeshNodeField } from '../../src/tracer/layout.ts';
import { MESH_LEAF_SIZE, buildMeshHierarchy, meshHierarchy } from '../../src/tracer/pack/mesh-bvh.ts';
import { sceneViews } from '../../src/tracer/pack/packed-scene.ts';
import { meshScene, meshTestScenes, octahedron, packedMeshScene, triangleMesh } from '../support/mesh-scenes.ts';
import { seededRandom } from '../../scripts/support/seeded-random.ts';

const ONE_ITEM = 'item {\n type sphere\n}\n';
const placedItem = (keys: string) => `item {\n type sphere\n ${keys.split(';').join('\n ')}\n}\n`;

/** The unit vector of (x, y, z). */
const unit = (x: number, y: number, z: number): [number, number, number] => {
  const length = Math.hypot(x, y, z);
  return [x / length, y / length, z / length];
};

describe('a smooth mesh\'s shading normal', () => {
  it('lies on the ray\'s side of the triangle it hit, at grazing hits near the silhouette too', () => {
    // A coarse sphere (80 triangles): its blended normals lean far from its faces, so near the
    // silhouette a blend can face away from a ray that hits the front of its triangle (turned, so
    // that triangles straddle the outline seen along x).
    const sphere = icosphere(1, 1);
    const tracer = new KernelProbe(packedMeshScene(placedItem('scale 10;rot 17 29 41'), [sphere], [{ mesh: 0, smooth: true }]).packed);
    const random = seededRandom(12);
    let grazing = 0;
    let hits = 0;
    for (let ray = 0; ray < 20_000; ray++) {
      // Rays along +x through points of a disc a little larger than the sphere's outline.
      const y = (random() * 2 - 1) * 10.5, z = (random() * 2 - 1) * 10.5;
      const hit = tracer.probe(-50, y, z, 1, 0, 0);
      if (!hit) continue;
      hits++;
      if (Math.hypot(y, z) > 9) grazing++;
      // d · n ≤ 0: the normal faces the ray (d is +x).
      expect(hit.normal[0]).toBeLessThanOrEqual(0);
    }
    expect(hits).toBeGreaterThan(10_000);
    expect(grazing).toBeGreaterThan(1_000);
  });
});

describe('the watertight ray–triangle test', () => {
  // One triangle in the z = 0 plane: A at the origin, B on x, C on y.
  const single = triangleMesh([0, 0, 0, 4, 0, 0, 0, 4, 0], [0, 1, 2]);
  const weightsAt = (w: readonly number[]) => [w[1] * 4, w[2] * 4];

  it('hits at the barycentric weights of the point it aims at, with the distance along the ray', () => {
    const tracer = new KernelProbe(packedMeshScene(ONE_ITEM, [single], [{ mesh: 0 }]).packed);
    for (const w of [[1 / 3, 1 / 3, 1 / 3], [0.25, 0.25, 0.5], [0.7, 0.1, 0.2], [0.05, 0.9, 0.05]]) {
      const [x, y] = weightsAt(w);
      const down = tracer.probe(x, y, 10, 0, 0, -1)!;
      expect(down.t).toBeCloseTo(10, 12);
      for (let k = 0; k < 3; k++) expect(down.weights[k]).toBeCloseTo(w[k], 12);
      expect(down.normal).toEqual([0, 0, 1]);
      // From below, slanted: the same point and weights, the normal turned to face the ray.
      const o = [x + 3, y - 2, -6];
      const d = unit(x - o[0], y - o[1], -o[2]);
      const up = tracer.probe(o[0], o[1], o[2], d[0], d[1], d[2])!;
      expect(up.t).toBeCloseTo(Math.hypot(3, 2, 6), 12);
      for (let k = 0; k < 3; k++) expect(up.weights[k]).toBeCloseTo(w[k], 12);
      expect(up.normal).toEqual([-0, -0, -1]);
    }
  });

  it('keeps t and the weights through the item transform, the normal through its inverse transpose', () => {
    const { scene, packed } = packedMeshScene(placedItem('coords 5 -3 2;rot 30 45 60'), [single], [{ mesh: 0 }]);
    const tracer = new KernelProbe(packed);
    const m = scene.items.worldFromObject;
    const world = (x: number, y: number, z: number) => [0, 1, 2].map((r) => m[r] * x + m[4 + r] * y + m[8 + r] * z + m[12 + r]);
    const w = [0.2, 0.3, 0.5];
    const [x, y] = weightsAt(w);
    const target = world(x, y, 0);
    const o = world(x + 1, y + 2, 7);
    const d = unit(target[0] - o[0], target[1] - o[1], target[2] - o[2]);
    const hit = tracer.probe(o[0], o[1], o[2], d[0], d[1], d[2])!;
    expect(hit.t).toBeCloseTo(Math.hypot(1, 2, 7), 10);
    for (let k = 0; k < 3; k++) expect(hit.weights[k]).toBeCloseTo(w[k], 10);
    for (let k = 0; k < 3; k++) expect(hit.point[k]).toBeCloseTo(target[k], 10);
    // The object's +z, in world space (a rotation: its own inverse transpose).
    for (let k = 0; k < 3; k++) expect(hit.normal[k]).toBeCloseTo(m[8 + k], 12);
  });

  it('hits exactly on edges and vertices, and misses just outside them', () => {
    const tracer = new KernelProbe(packedMeshScene(ONE_ITEM, [single], [{ mesh: 0 }]).packed);
    // The weights, with a zero of either sign as 0.
    const weights = (x: number, y: number) => tracer.probe(x, y, 5, 0, 0, -1)?.weights.map((w) => w + 0);
    expect(weights(2, 0)).toEqual([0.5, 0.5, 0]);
    expect(weights(0, 2)).toEqual([0.5, 0, 0.5]);
    expect(weights(2, 2)).toEqual([0, 0.5, 0.5]);
    expect(weights(0, 0)).toEqual([1, 0, 0]);
    expect(weights(4, 0)).toEqual([0, 1, 0]);
    expect(weights(0, 4)).toEqual([0, 0, 1]);
    expect(tracer.probe(2, -1e-12, 5, 0, 0, -1)).toBeNull();
    expect(tracer.probe(-1e-12, 2, 5, 0, 0, -1)).toBeNull();
    expect(tracer.probe(2 + 1e-12, 2, 5, 0, 0, -1)).toBeNull();
    expect(tracer.probe(4 + 1e-12, 0, 5, 0, 0, -1)).toBeNull();
    // Edge-on, and parallel above it: no hit.
    expect(tracer.probe(-1, 1, 0, 1, 0, 0)).toBeNull();
    expect(tracer.probe(-1, 1, 1, 1, 0, 0)).toBeNull();
    // Behind the origin: no hit.
    expect(tracer.probe(1, 1, -1, 0, 0, -1)).toBeNull();
  });

  it('finds the shared edge and the shared vertex of neighbouring triangles', () => {
    // A square of two triangles sharing the diagonal from (0, 0) to (1, 1), and a fan of six about the origin.
    const square = triangleMesh([0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0], [0, 1, 2, 0, 2, 3]);
    const fan = triangleMesh(
      [0, 0, 0, ...Array.from({ length: 6 }, (_, k) => [Math.cos((k * Math.PI) / 3), Math.sin((k * Math.PI) / 3), 0]).flat()],
      Array.from({ length: 6 }, (_, k) => [0, 1 + k, 1 + ((k + 1) % 6)]).flat(),
    );
    const squareTracer = new KernelProbe(packedMeshScene(ONE_ITEM, [square], [{ mesh: 0 }]).packed);
    for (const s of [0.1, 0.25, 1 / 3, 0.5, 0.9]) expect(squareTracer.probe(s, s, 3, 0, 0, -1)).not.toBeNull();
    const fanTracer = new KernelProbe(packedMeshScene(ONE_ITEM, [fan], [{ mesh: 0 }]).packed);
    const random = seededRandom(5);
    for (let i = 0; i < 200; i++) {
      const d = unit(random() - 0.5, random() - 0.5, -1);
      expect(fanTracer.probe(-3 * d[0], -3 * d[1], -3 * d[2], d[0], d[1], d[2])?.t).toBeCloseTo(3, 12);
    }
  });
});

describe('the mesh hierarchy', () => {
  const meshes: [string, TriangleMesh][] = [
    ['an icosphere', icosphere(4, 10)],
    ['a terrain', terrain(40, { size: 50, height: 6 })],
    ['an octahedron', octahedron(3)],
    ['one triangle', triangleMesh([0, 0, 0, 1, 0, 0, 0, 1, 0], [0, 1, 2])],
  ];

  it.each(meshes)('of %s holds every triangle once, in leaves of at most a few, inside every box above it', (_, mesh) => {
    const { nodes, nodeCount, rootBlocks, triangles, bounds } = buildMeshHierarchy(mesh);
    const count = mesh.triangles.length / 3;
    expect(triangles.length).toBe(count * 3);
    // The leaf order is a permutation of the triangles, each keeping its corners in order.
    const key = (t: ArrayLike<number>, i: number) => `${t[i * 3]},${t[i * 3 + 1]},${t[i * 3 + 2]}`;
    const original = Array.from({ length: count }, (_, i) => key(mesh.triangles, i)).sort();
    expect(Array.from({ length: count }, (_, i) => key(triangles, i)).sort()).toEqual(original);
    expect(nodeCount).toBe(nodes.byteLength / MESH_NODE_BYTES);
    const floats = new Float32Array(nodes);
    const words = new Int32Array(nodes);
    const covered = new Uint8Array(count);
    // Each block belongs to one node, visited once.
    const visited = new Uint8Array(nodeCount);
    const p = mesh.positions;
    const walk = (node: number, blocks: number, depth: number, box: readonly number[]): void => {
      expect(depth).toBeLessThan(MAX_MESH_DEPTH);
      expect(blocks).toBeGreaterThan(0);
      expect(blocks).toBeLessThanOrEqual(MESH_NODE_BLOCKS);
      let slots = 0;
      for (let k = 0; k < blocks * MESH_NODE_WIDTH; k++) {
        const block = node + Math.floor(k / MESH_NODE_WIDTH);
        const at = block * (MESH_NODE_BYTES / 4) + (k % MESH_NODE_WIDTH);
        if (k % MESH_NODE_WIDTH === 0) visited[block]++;
        const slot = [MeshNodeField.MinX, MeshNodeField.MinY, MeshNodeField.MinZ, MeshNodeField.MaxX, MeshNodeField.MaxY, MeshNodeField.MaxZ].map((f) => floats[at + f]);
        const child = words[at + MeshNodeField.Child];
        const size = words[at + MeshNodeField.Count];
        if (size === 0) {
          // An empty slot: an inverted box, after the filled ones.
          expect(slot).toEqual([Infinity, Infinity, Infinity, -Infinity, -Infinity, -Infinity]);
          continue;
        }
        expect(k).toBe(slots++);
        for (let a = 0; a < 3; a++) expect(slot[a] >= box[a] && slot[a + 3] <= box[a + 3]).toBe(true);
        if (size < 0) {
          expect(child).toBeGreaterThan(node);
          walk(child, -size, depth + 1, slot);
          continue;
        }
        expect(size).toBeLessThanOrEqual(MESH_LEAF_SIZE);
        for (let t = child; t < child + size; t++) {
          covered[t]++;
          for (let c = 0; c < 3; c++) {
            for (let a = 0; a < 3; a++) {
              const v = p[triangles[t * 3 + c] * 3 + a];
              expect(v >= slot[a] && v <= slot[a + 3]).toBe(true);
            }
          }
        }
      }
      // A node's last block holds a filled slot: no block is empty.
      expect(slots).toBeGreaterThan((blocks - 1) * MESH_NODE_WIDTH);
    };
    // The root's slots are rounded outward to f32 from the triangles (at most two f32 steps past them).
    walk(0, rootBlocks, 0, Array.from(bounds, (b, k) => b + (k < 3 ? -1 : 1) * Math.abs(b) * 2 ** -22));
    expect(covered.every((c) => c === 1)).toBe(true);
    expect(visited.every((v) => v === 1)).toBe(true);
  });

  it('is built once per mesh, however many items draw it and however often it is packed', () => {
    const mesh = octahedron(2);
    expect(meshHierarchy(mesh)).toBe(meshHierarchy(mesh));
    const once = packedMeshScene(ONE_ITEM, [mesh], [{ mesh: 0 }]).packed;
    const thrice = packedMeshScene(ONE_ITEM + placedItem('coords 10 0 0') + placedItem('coords 20 0 0'), [mesh], [{ mesh: 0 }, { mesh: 0 }, { mesh: 0 }]).packed;
    expect(sceneViews(thrice).header[Header.MeshCount]).toBe(1);
    expect(sceneViews(thrice).header[Header.MeshDataBytes]).toBe(sceneViews(once).header[Header.MeshDataBytes]);
  });

  /** `packed` with each mesh's root made one leaf of all its triangles, in a box of all space: the walk becomes a loop over every one. */
  function everyTriangle(packed: PackedScene): PackedScene {
    const copy = { buffer: packed.buffer.slice(0), byteOffset: packed.byteOffset, byteLength: packed.byteLength };
    const views = sceneViews(copy);
    const data = views.meshData;
    const floats = new Float32Array(data.buffer, data.byteOffset, data.byteLength >> 2);
    const words = new Int32Array(data.buffer, data.byteOffset, data.byteLength >> 2);
    for (let r = 0; r < views.meshes.length; r += MESH_STRIDE) {
      const root = views.meshes[r + MeshField.NodesAt] / 4;
      views.meshes[r + MeshField.RootBlocks] = 1;
      for (let k = 0; k < MESH_NODE_WIDTH; k++) {
        const filled = k === 0;
        for (const min of [MeshNodeField.MinX, MeshNodeField.MinY, MeshNodeField.MinZ]) floats[root + min + k] = filled ? -Infinity : Infinity;
        for (const max of [MeshNodeField.MaxX, MeshNodeField.MaxY, MeshNodeField.MaxZ]) floats[root + max + k] = filled ? Infinity : -Infinity;
        words[root + MeshNodeField.Child + k] = 0;
        words[root + MeshNodeField.Count + k] = filled ? views.meshes[r + MeshField.TriangleCount] : 0;
      }
    }
    return copy;
  }

  it('finds the nearest triangle a loop over every triangle finds, for random rays', () => {
    const scene = meshScene(
      placedItem('coords 0 0 0;rot 10 20 30') + placedItem('coords 8 3 -2;rot 80 0 10') + placedItem('coords -5 -5 5'),
      [icosphere(3, 6), terrain(24, { size: 30, height: 4 })],
      [{ mesh: 0 }, { mesh: 1 }, { mesh: 0, smooth: true }],
    );
    const packed = packScene(scene);
    const fast = new KernelProbe(packed);
    const brute = new KernelProbe(everyTriangle(packed));
    const random = seededRandom(21);
    let hits = 0;
    for (let i = 0; i < 20000; i++) {
      const o = [random() * 60 - 30, random() * 60 - 30, random() * 60 - 30];
      const d = unit(random() - 0.5, random() - 0.5, random() - 0.5);
      const a = fast.probe(o[0], o[1], o[2], d[0], d[1], d[2]);
      const b = brute.probe(o[0], o[1], o[2], d[0], d[1], d[2]);
      if (a?.t !== b?.t || a?.triangle !== b?.triangle || a?.item !== b?.item) expect({ i, a }).toEqual({ i, a: b });
      if (a) hits++;
    }
    expect(hits).toBeGreaterThan(1500);
  });

  it('answers a batch cast as the probe does, nearest hits and shadow rays alike, in every engine', () => {
    const scene = meshScene(
      placedItem('coords 0 0 0;rot 10 20 30') + placedItem('coords 8 3 -2;rot 80 0 10'),
      [icosphere(3, 6), terrain(24, { size: 30, height: 4 })],
      [{ mesh: 0 }, { mesh: 1, smooth: true }],
    );
    const packed = packScene(scene);
    const probe = new KernelProbe(packed);
    const random = seededRandom(34);
    const count = 4000;
    const rays = new Float64Array(count * CAST_RAY_FIELDS);
    const nearest: number[] = [];
    const blocked: number[] = [];
    for (let i = 0; i < count; i++) {
      // From anywhere towards the items, most rays hitting one.
      const o = [random() * 60 - 30, random() * 60 - 30, random() * 60 - 30];
      const d = unit(random() * 16 - 8 - o[0], random() * 16 - 8 - o[1], random() * 16 - 8 - o[2]);
      // A shadow ray's reach: somewhere along the ray, so that some rays stop short of their hit.
      const reach = random() * 50;
      rays.set([...o, ...d, reach], i * CAST_RAY_FIELDS);
      const hit = probe.probe(o[0], o[1], o[2], d[0], d[1], d[2]);
      nearest.push(hit ? hit.t : -1);
      blocked.push(hit && hit.t < reach ? 1 : 0);
    }
    expect(blocked.filter((b) => b).length).toBeGreaterThan(1000);
    expect(nearest.filter((t) => t >= 0).length - blocked.filter((b) => b).length).toBeGreaterThan(1000);
    for (const engine of ['simd', 'scalar', 'js'] as const) {
      const caster = new KernelRayCaster(packed, count, engine);
      caster.load(rays);
      caster.cast(count, false);
      expect([engine, Array.from(caster.answers(count))]).toEqual([engine, nearest]);
      caster.cast(count, true);
      expect([engine, Array.from(caster.answers(count))]).toEqual([engine, blocked]);
    }
  });
});

describe('the icosphere of 80 000 triangles', () => {
  const RADIUS = 60;
  const SCENE = `global {\n width 200\n height 160\n distscreen 300\n}\neye {\n coords -300 0 0\n}\nitem {\n type sphere\n radius ${RADIUS}\n coords 0 8 -5\n}\n`;

  it('covers the pixels of the analytic sphere of its radius, to within a pixel of the silhouette', () => {
    const mesh = icosphere(6, RADIUS);
    expect(mesh.triangles.length / 3).toBe(81920);
    const mask = (packed: PackedScene) => {
      const { image } = renderSamples(packed, 'simd');
      const covered = new Uint8Array(200 * 160);
      for (let i = 0; i < covered.length; i++) covered[i] = image.samples[i * 3] > 0 ? 1 : 0;
      return covered;
    };
    const sphere = mask(packedMeshScene(SCENE, [], []).packed);
    const triangles = mask(packedMeshScene(SCENE, [mesh], [{ mesh: 0 }]).packed);
    let differing = 0;
    let inside = 0;
    for (let y = 0; y < 160; y++) {
      for (let x = 0; x < 200; x++) {
        const i = y * 200 + x;
        inside += sphere[i];
        if (sphere[i] === triangles[i]) continue;
        differing++;
        // A pixel that differs lies on the analytic silhouette: a neighbour of it is on the other side.
        let boundary = false;
        for (let dy = -1; dy <= 1; dy++) for (let dx = -1; dx <= 1; dx++) if (sphere[(y + dy) * 200 + x + dx] !== sphere[i]) boundary = true;
        expect({ x, y, boundary }).toEqual({ x, y, boundary: true });
      }
    }
    expect(inside).toBeGreaterThan(8000);
    expect(differing).toBeLessThan(inside / 100);
  });
});

describe('what passes a candidate triangle over', () => {
  // Two unit squares, one above the other: z = 0 (first) and z = −1.
  const layers = triangleMesh(
    [0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, -1, 1, 0, -1, 1, 1, -1, 0, 1, -1],
    [0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7],
    [0.1, 0.5, 0.1, 0.5, 0.1, 0.5, 0.1, 0.5, 0.9, 0.5, 0.9, 0.5, 0.9, 0.5, 0.9, 0.5],
  );

  it('limits cut the nearer triangle, and the walk goes on to the next', () => {
    const cut = new KernelProbe(packedMeshScene(placedItem('limits 0 0 0 0 -2 -0.5'), [layers], [{ mesh: 0 }]).packed);
    expect(cut.probe(0.3, 0.6, 5, 0, 0, -1)?.t).toBeCloseTo(6, 12);
    const whole = new KernelProbe(packedMeshScene(ONE_ITEM, [layers], [{ mesh: 0 }]).packed);
    expect(whole.probe(0.3, 0.6, 5, 0, 0, -1)?.t).toBe(5);
  });

  it('a texture hole at the nearer triangle’s texture coordinates lets the ray on', () => {
    // Texel 0 (u < 0.5) is a hole, texel 1 is opaque; the upper square maps to u = 0.1, the lower to 0.9.
    const textures = new Map([['holes.png', { width: 2, height: 1, rgba: new Uint8Array([255, 0, 0, 0, 0, 255, 0, 255]) }]]);
    const holed = new KernelProbe(packedMeshScene(placedItem('tex holes.png'), [layers], [{ mesh: 0 }], textures).packed);
    expect(holed.probe(0.3, 0.6, 5, 0, 0, -1)?.t).toBeCloseTo(6, 12);
    // A shadow ray does not stop at the hole either, and the lower square still casts a shadow:
    // from the floor under both squares the light is hidden; from (1.12, 0.5) on the floor the
    // way to it crosses the upper square's hole alone (at x ≈ 0.98 there, 1.02 at the lower one).
    const lit = new KernelProbe(packedMeshScene(
      'light {\n coords 0.5 0.5 10\n}\nitem {\n type plane\n coords 0 0 -3\n}\n' + placedItem('tex holes.png'),
      [layers], [{ mesh: 0 }], textures,
    ).packed);
    const floorShare = (x: number, y: number) => {
      const hit = lit.probe(x, y, -10, 0, 0, 1)!;
      expect(hit.point).toEqual([x, y, -3]);
      return hit.lights;
    };
    expect(floorShare(0.5, 0.5)).toEqual([0]);
    expect(floorShare(1.12, 0.5)).toEqual([1]);
    expect(floorShare(1.2, 0.5)).toEqual([1]);
    expect(floorShare(1.05, 0.5)).toEqual([0]);
  });
});

describe('the packed mesh sections', () => {
  it('take at most 64 bytes per triangle besides the hierarchy, with normals and texture coordinates, and the hierarchy at most 24', () => {
    const mesh = terrain(100);
    const { packed } = packedMeshScene(placedItem('checkerboard 5'), [mesh], [{ mesh: 0, smooth: true }]);
    const views = sceneViews(packed);
    const record = views.meshes;
    expect(record[MeshField.NormalsAt]).toBeGreaterThan(0);
    expect(record[MeshField.UvsAt]).toBeGreaterThan(0);
    const triangles = mesh.triangles.length / 3;
    const hierarchyBytes = record[MeshField.NodeCount] * MESH_NODE_BYTES;
    expect((views.header[Header.MeshDataBytes] - hierarchyBytes) / triangles).toBeLessThanOrEqual(64);
    // The wide hierarchy's nodes (the triangles' leaf order is their list itself, no index list).
    expect(hierarchyBytes / triangles).toBeLessThanOrEqual(24);
    // Without smooth or a texture the normals and texture coordinates are left out.
    const plain = sceneViews(packedMeshScene(ONE_ITEM, [mesh], [{ mesh: 0 }]).packed);
    expect([plain.meshes[MeshField.NormalsAt], plain.meshes[MeshField.UvsAt]]).toEqual([-1, -1]);
  });

  it('number the vertices in the order the leaf-ordered triangles first use them, each with the mesh vertex’s position, normal and texture coordinates', () => {
    const mesh = terrain(30);
    const { packed } = packedMeshScene(placedItem('checkerboard 5'), [mesh], [{ mesh: 0, smooth: true }]);
    const views = sceneViews(packed);
    const record = views.meshes;
    const data = views.meshData;
    const numbers = new Float64Array(data.buffer, data.byteOffset, data.byteLength >> 3);
    const words = new Int32Array(data.buffer, data.byteOffset, data.byteLength >> 2);
    const leafOrder = meshHierarchy(mesh).triangles;
    const corners = words.subarray(record[MeshField.TrianglesAt] / 4, record[MeshField.TrianglesAt] / 4 + leafOrder.length);
    const parts: [number, number, Float64Array][] = [
      [record[MeshField.VerticesAt] / 8, 3, mesh.positions],
      [record[MeshField.NormalsAt] / 8, 3, mesh.normals],
      [record[MeshField.UvsAt] / 8, 2, mesh.uvs!],
    ];
    let firstUses = 0;
    let outOfOrder = 0;
    let differing = 0;
    corners.forEach((vertex, k) => {
      if (vertex > firstUses) outOfOrder++;
      if (vertex === firstUses) firstUses++;
      for (const [at, width, values] of parts) {
        for (let c = 0; c < width; c++) if (!Object.is(numbers[at + vertex * width + c], values[leafOrder[k] * width + c])) differing++;
      }
    });
    expect({ outOfOrder, differing }).toEqual({ outOfOrder: 0, differing: 0 });
    // Every vertex of the terrain is a corner, so each is numbered by its first use.
    expect(firstUses).toBe(mesh.positions.length / 3);
  });

  const bytes = (packed: PackedScene) => new Uint8Array(packed.buffer, packed.byteOffset, packed.byteLength);
  // Mesh items enough for a scene hierarchy of more than one leaf, which a repack keeps.
  const BASE =
    'global {\n width 48\n height 32\n}\nlight {\n coords 0 50 50\n}\n' +
    placedItem('color 336699') +
    [30, 60, 90, 120, 150].map((x) => placedItem(`coords ${x} 0 0`)).join('');
  const SIX = Array.from({ length: 6 }, () => ({ mesh: 0 }));
  const variants: [string, (mesh: TriangleMesh, other: TriangleMesh) => Scene][] = [
    ['a colour', (mesh) => meshScene(BASE.replace('336699', 'ff0000'), [mesh], SIX)],
    ['smooth', (mesh) => meshScene(BASE, [mesh], [{ mesh: 0, smooth: true }, ...SIX.slice(1)])],
    ['a move', (mesh) => meshScene(BASE.replace('coords 30 0 0', 'coords 31 0 0'), [mesh], SIX)],
    ['a checkerboard', (mesh) => meshScene(BASE.replace('color 336699', 'checkerboard 4'), [mesh], SIX)],
    ['another mesh of the same size', (_, other) => meshScene(BASE, [other], SIX)],
    ['a second mesh', (mesh, other) => meshScene(BASE, [mesh, other], [...SIX.slice(1), { mesh: 1 }])],
  ];

  it.each(variants)('repack after %s to the bytes of a fresh pack', (_, edit) => {
    const mesh = terrain(12, { size: 20 });
    const other = terrain(12, { size: 22 });
    const before = meshScene(BASE, [mesh], SIX);
    const after = edit(mesh, other);
    const repacked = repackScene({ scene: before, packed: packScene(before) }, after);
    expect(bytes(repacked)).toEqual(bytes(packScene(after)));
  });

  it('rewrites only the edited item for a change of colour, keeping the mesh sections', () => {
    const mesh = terrain(12, { size: 20 });
    const before = meshScene(BASE, [mesh], SIX);
    const repacked = repackScene({ scene: before, packed: packScene(before) }, variants[0][1](mesh, mesh));
    expect(repacked.rewrittenItems).toBe(1);
  });

  it.skipIf(!sharedScenesAvailable())('are carried by a scene packed into shared memory', () => {
    const scene = meshScene(BASE, [terrain(12, { size: 20 })], [{ mesh: 0, smooth: true }, ...SIX.slice(1)]);
    const shared = packSharedScene(scene);
    expect(shared.buffer).toBeInstanceOf(SharedArrayBuffer);
    expect(bytes(shared)).toEqual(bytes(packScene(scene)));
    expect(renderSamples(shared).image.samples).toEqual(renderSamples(packScene(scene)).image.samples);
  });
});

describe('a mesh scene rendered by worker threads', () => {
  it('gives the same bytes with one worker and with three, as the kernel does on the calling thread', async () => {
    const scene = meshTestScenes({ knot: torusKnot({ radius: 8, tube: 2.5, tubularSegments: 64, radialSegments: 8 }), terrain: terrain(20, { size: 60, height: 4 }), sphere: icosphere(2, 9) })[
      'reflective and transparent'
    ]();
    const one = await renderWithWorkers(packForWorkers(scene), 1);
    const three = await renderWithWorkers(packForWorkers(scene), 3);
    const alone = packScene(scene);
    expect(one.image.data).toEqual(three.image.data);
    expect(one.image.data).toEqual(shownImage(alone, renderSamples(alone).image).data);
    expect(one.rays).toEqual(three.rays);
  });
});

describe('a refracting mesh', () => {
  it('bends light as the glass sphere it approximates does: its winding tells entering from leaving', () => {
    const text =
      'global {\n width 100\n height 75\n distscreen 125\n max_reflect 8\n}\neye {\n coords -200 0 30\n rot 0 8 0\n}\nlight {\n coords -100 100 200\n}\n' +
      'item {\n type plane\n coords 0 0 -40\n checkerboard 10\n}\nitem {\n type plane\n coords 120 0 0\n rot 0 -90 0\n checkerboard 15\n color ff8040\n}\n' +
      'item {\n type sphere\n radius 40\n opacity 0\n refract_index 1.5\n}\n';
    const sphere = renderSamples(packScene(meshScene(text, [], [])));
    const mesh = renderSamples(packScene(meshScene(text, [icosphere(6, 40)], [{ mesh: 0, smooth: true }])));
    // Bent through both surfaces: the mesh's winding must tell entering from leaving, as the
    // sphere's normal does, or the rays would not split alike.
    expect(mesh.rays.transmitted).toBeGreaterThan(0);
    expect(Math.abs(mesh.rays.transmitted - sphere.rays.transmitted)).toBeLessThan(sphere.rays.transmitted / 100);
    let far = 0;
    for (let i = 0; i < sphere.image.samples.length; i++) if (Math.abs(sphere.image.samples[i] - mesh.image.samples[i]) > 24) far++;
    expect(far).toBeLessThan(sphere.image.samples.length / 200);
  });
});
