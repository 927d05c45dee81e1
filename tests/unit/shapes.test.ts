import { describe, expect, it } from 'vitest';
import { KernelProbe } from '../../src/tracer/index.ts';
import { buildClean } from '../support/scenes.ts';

/** The nearest hit of one ray in a scene of items, rounded for comparison. */
function probe(items: string, origin: [number, number, number], direction: [number, number, number], textures?: Map<string, { width: number; height: number; rgba: Uint8Array }>) {
  const { packed } = buildClean(items, textures);
  const length = Math.hypot(...direction);
  const hit = new KernelProbe(packed).probe(...origin, direction[0] / length, direction[1] / length, direction[2] / length);
  if (!hit) return null;
  const round = (v: readonly number[]) => v.map((x) => Math.round(x * 1e6) / 1e6 + 0);
  return { item: hit.item, t: Math.round(hit.t * 1e6) / 1e6, point: round(hit.point), normal: round(hit.normal), objectPoint: round(hit.objectPoint) };
}

const item = (body: string) => `item {\n${body}\n}\n`;

describe('shapes in object space', () => {
  it('plane: z = 0, normal facing the ray', () => {
    expect(probe(item('type plane'), [0, 0, 10], [0, 0, -1])).toMatchObject({ t: 10, point: [0, 0, 0], normal: [0, 0, 1] });
    expect(probe(item('type plane'), [3, 4, -2], [0, 0, 1])).toMatchObject({ t: 2, point: [3, 4, 0], normal: [0, 0, -1] });
    expect(probe(item('type plane'), [0, 0, 1], [1, 0, 0])).toBeNull();
  });

  it('sphere: nearest root first, normal = the hit point', () => {
    expect(probe(item('type sphere\n radius 5'), [-10, 0, 0], [1, 0, 0])).toMatchObject({ t: 5, point: [-5, 0, 0], normal: [-1, 0, 0] });
    // From inside only the far root lies ahead.
    expect(probe(item('type sphere\n radius 5'), [0, 0, 0], [0, 1, 0])).toMatchObject({ t: 5, normal: [0, 1, 0] });
    expect(probe(item('type sphere\n radius 5'), [-10, 6, 0], [1, 0, 0])).toBeNull();
  });

  it('cylinder: axis z, infinite, normal (x, y, 0)', () => {
    expect(probe(item('type cylinder\n radius 3'), [-10, 0, 7], [1, 0, 0])).toMatchObject({ t: 7, point: [-3, 0, 7], normal: [-1, 0, 0] });
    const slanted = probe(item('type cylinder\n radius 3'), [-10, 0, 0], [1, 0, 1]);
    expect(slanted?.point).toEqual([-3, 0, 7]);
    expect(slanted?.normal).toEqual([-1, 0, 0]);
    // Parallel to the axis: no root.
    expect(probe(item('type cylinder\n radius 3'), [-10, 0, 0], [0, 0, 1])).toBeNull();
  });

  it('cone: x² + y² = k·z², double, normal (x, y, −z·tan(k²))', () => {
    // k = 1: at z = 2 the radius is 2.
    const hit = probe(item('type cone\n radius 1'), [-10, 0, 2], [1, 0, 0]);
    expect(hit?.point).toEqual([-2, 0, 2]);
    const nz = -2 * Math.tan(1);
    const length = Math.hypot(-2, nz);
    expect(hit?.normal).toEqual([-2 / length, 0, nz / length].map((x) => Math.round(x * 1e6) / 1e6 + 0));
    // The lower nappe too.
    expect(probe(item('type cone\n radius 0.25'), [-10, 0, -4], [1, 0, 0])?.point).toEqual([-2, 0, -4]);
  });

  it('portal: the plane z = 0 inside the ellipse x² + 2y² ≤ r², normal (0, 0, 1)', () => {
    const portals = item('type portal\n radius 10\n portal_id 1') + item('type portal\n coords 100 0 0\n portal_id 1');
    expect(probe(portals, [9, 0, 5], [0, 0, -1])).toMatchObject({ item: 0, point: [9, 0, 0], normal: [0, 0, 1] });
    // y = 7.5: x² + 2y² = 112.5 > 100, outside the ellipse.
    expect(probe(portals, [0, 7.5, 5], [0, 0, -1])).toBeNull();
  });
});

describe('transforms', () => {
  it('moves and turns shapes: rays go in through T⁻¹, normals come out through T', () => {
    // A cylinder turned 90° about x lies along y.
    const hit = probe(item('type cylinder\n radius 2\n coords 0 0 10\n rot 90 0 0'), [0, 50, 30], [0, 0, -1]);
    expect(hit).toMatchObject({ t: 18, point: [0, 50, 12], normal: [0, 0, 1] });
  });

  it('keeps hit distances right under a group\'s size_mul', () => {
    const scene = item('type sphere\n radius 1\n group_id 1') + 'group {\n id 1\n coords 10 0 0\n size_mul 3\n}\n';
    // Scale(3)·Translate(10 0 0): the sphere's centre is at x = 30, its radius 3.
    expect(probe(scene, [0, 0, 0], [1, 0, 0])).toMatchObject({ t: 27, point: [27, 0, 0], normal: [-1, 0, 0], objectPoint: [-1, 0, 0] });
  });
});

describe('limits', () => {
  it('cuts a shape to an object-space box, bounds inclusive', () => {
    const bowl = item('type sphere\n radius 5\n limits 0 0 0 0 -5 0');
    // The upper half is cut away, so a ray from above sees the inside of the lower half.
    expect(probe(bowl, [0, 0, 20], [0, 0, -1])).toMatchObject({ t: 25, point: [0, 0, -5], normal: [0, 0, -1] });
    // z = 0 exactly is inside.
    expect(probe(bowl, [-10, 0, 0], [1, 0, 0])).toMatchObject({ point: [-5, 0, 0] });
    expect(probe(bowl, [-10, 0, 1], [1, 0, 0])).toBeNull();
  });

  it('leaves an axis whose min ≥ max uncut', () => {
    const strip = item('type plane\n limits -1 1 5 5 0 0');
    expect(probe(strip, [0, 100, 1], [0, 0, -1])).not.toBeNull();
    expect(probe(strip, [2, 0, 1], [0, 0, -1])).toBeNull();
  });
});

describe('textures with holes', () => {
  const holes = new Map([['h.png', { width: 2, height: 1, rgba: new Uint8Array([255, 255, 255, 0, 255, 255, 255, 255]) }]]);

  it('misses an item altogether where the root lies on a texel of alpha 0', () => {
    // Plane texture coordinates are (w/2 − y, h/2 − x): y = 0.5 gives u = 0.5 (texel 0, a hole), y = −0.5 texel 1.
    const scene = item('type plane\n tex h.png') + item('type plane\n coords 0 0 -10');
    expect(probe(scene, [0.25, 0.5, 5], [0, 0, -1], holes)).toMatchObject({ item: 1, t: 15 });
    expect(probe(scene, [0.25, -0.5, 5], [0, 0, -1], holes)).toMatchObject({ item: 0, t: 5 });
  });

  it('does not try the far root of a sphere whose near root is a hole', () => {
    const white = new Map([['w.png', { width: 1, height: 1, rgba: new Uint8Array([9, 9, 9, 0]) }]]);
    expect(probe(item('type sphere\n radius 5\n tex w.png'), [-10, 0, 0], [1, 0, 0], white)).toBeNull();
  });

  it('cuts texels of the colour key', () => {
    const keyed = new Map([['k.png', { width: 2, height: 1, rgba: new Uint8Array([0, 54, 255, 255, 1, 2, 3, 255]) }]]);
    const scene = item('type plane\n tex k.png\n tex_cut 1\n tex_color_cut 0036FF');
    const { packed } = buildClean(scene, keyed);
    const tracer = new KernelProbe(packed);
    expect(tracer.probe(0.25, 0.5, 5, 0, 0, -1)).toBeNull();
    expect(tracer.probe(0.25, -0.5, 5, 0, 0, -1)).not.toBeNull();
  });
});

describe('world-space spheres', () => {
  it('hit where the object-space test hits', () => {
    // A limit that cuts nothing sends the same sphere down the object-space path.
    const placed = 'coords 3 -4 5\n rot 10 20 30\n radius 6';
    const world = new KernelProbe(buildClean(item(`type sphere\n ${placed}`)).packed);
    const object = new KernelProbe(buildClean(item(`type sphere\n ${placed}\n limits -1000 1000 0 0 0 0`)).packed);
    let state = 3;
    const random = () => {
      state = (Math.imul(state, 1664525) + 1013904223) >>> 0;
      return state / 2 ** 32 - 0.5;
    };
    let hits = 0;
    for (let i = 0; i < 2000; i++) {
      const o = [3 + 30 * random(), -4 + 30 * random(), 5 + 30 * random()];
      const d = [random(), random(), random()];
      const length = Math.hypot(d[0], d[1], d[2]);
      const a = world.probe(o[0], o[1], o[2], d[0] / length, d[1] / length, d[2] / length);
      const b = object.probe(o[0], o[1], o[2], d[0] / length, d[1] / length, d[2] / length);
      expect(a === null).toBe(b === null);
      if (!a || !b) continue;
      hits++;
      expect(a.t).toBeCloseTo(b.t, 9);
      for (let k = 0; k < 3; k++) expect(a.normal[k]).toBeCloseTo(b.normal[k], 9);
    }
    expect(hits).toBeGreaterThan(100);
  });
});
