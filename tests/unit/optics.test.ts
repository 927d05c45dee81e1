/**
 * Refraction and soft shadows against the textbook: Snell's law and Schlick's reflectance in the
 * pure `refract`, a glass slab that displaces a ray by t·sin(θ − θt)/cos θt and lets it out
 * parallel, a ball lens that focuses a paraxial beam at nR/(2(n − 1)) from its centre, total
 * internal reflection past asin(1/n); then the integrator end to end (where a bent camera ray
 * lands, which media it crosses), and the visible share of a disc light in a penumbra.
 */

import { describe, expect, it } from 'vitest';
import { keySummary } from '../../src/app/rt-completion.ts';
import { MAX_BOUNCES, MAX_SHADOW_SAMPLES, keySpec } from '../../src/scene-lang/keys.ts';
import { GOLDEN_ANGLE, MEDIUM_STACK_DEPTH } from '../../src/tracer/layout.ts';
import { KernelProbe, renderSamples, type PackedScene } from '../../src/tracer/index.ts';
import { KernelChecks } from '../../src/tracer/kernel/checks.ts';
import { build, buildClean, located } from '../support/scenes.ts';

type Vec = [number, number, number];
const dot = (a: Vec, b: Vec) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const unit = (a: Vec): Vec => {
  const length = Math.hypot(a[0], a[1], a[2]);
  return [a[0] / length, a[1] / length, a[2] / length];
};

/** The kernel's maths, over any scene. */
const checks = new KernelChecks(buildClean('item {\n type sphere\n}\n').packed);

/** The kernel's `refract` for direction d, normal n (either side: it is turned to face d) and indices n1 → n2. */
function bend(d: Vec, n: Vec, n1: number, n2: number): { direction: Vec | null; reflectance: number } {
  const facing: Vec = dot(d, n) < 0 ? n : [-n[0], -n[1], -n[2]];
  return checks.refract(d, facing, n1, n2);
}

/** A ray at `degrees` from the −z normal of a horizontal surface, travelling down and along +x. */
const downAt = (degrees: number): Vec => [Math.sin((degrees * Math.PI) / 180), 0, -Math.cos((degrees * Math.PI) / 180)];
const UP: Vec = [0, 0, 1];

describe('refract: Snell and Schlick', () => {
  it('bends by n1·sin θi = n2·sin θt into a unit direction in the plane of incidence', () => {
    for (const degrees of [0, 10, 30, 45, 60, 80, 89]) {
      const { direction } = bend(downAt(degrees), UP, 1, 1.5);
      const t = direction!;
      expect(Math.hypot(...t)).toBeCloseTo(1, 14);
      expect(t[1]).toBe(0);
      expect(t[2]).toBeLessThan(0);
      expect(1.5 * Math.hypot(t[0], t[1])).toBeCloseTo(Math.sin((degrees * Math.PI) / 180), 14);
    }
  });

  it('reflects R0 = ((n1 − n2)/(n1 + n2))² = 0.04 at normal incidence, more towards grazing, 1 at grazing', () => {
    expect(bend(downAt(0), UP, 1, 1.5).reflectance).toBeCloseTo(0.04, 15);
    expect(bend([0, 0, 1], UP, 1.5, 1).reflectance).toBeCloseTo(0.04, 15);
    const shares = [0, 30, 60, 75, 85].map((degrees) => bend(downAt(degrees), UP, 1, 1.5).reflectance);
    for (let i = 1; i < shares.length; i++) expect(shares[i]).toBeGreaterThan(shares[i - 1]);
    expect(bend([1, 0, 0], UP, 1, 1.5).reflectance).toBe(1);
    // No change of medium, no reflection at normal incidence, and no bend at all.
    const same = bend(downAt(40), UP, 1.33, 1.33);
    expect(same.direction![0]).toBeCloseTo(downAt(40)[0], 15);
  });

  it('reflects totally above the critical angle asin(1/n) and transmits below it, F rising to 1 at it', () => {
    const n = 1.5;
    const critical = (Math.asin(1 / n) * 180) / Math.PI;
    // Leaving glass upwards: the normal faces down, into the glass.
    const upAt = (degrees: number): Vec => [Math.sin((degrees * Math.PI) / 180), 0, Math.cos((degrees * Math.PI) / 180)];
    for (const degrees of [critical + 0.01, critical + 5, 60, 89]) {
      const { direction, reflectance } = bend(upAt(degrees), UP, n, 1);
      expect(direction).toBeNull();
      expect(reflectance).toBe(1);
    }
    for (const degrees of [0, 20, critical - 5, critical - 0.01]) {
      const { direction, reflectance } = bend(upAt(degrees), UP, n, 1);
      expect(direction).not.toBeNull();
      expect(reflectance).toBeLessThan(1);
      // Leaving, the ray bends away from the normal: sin θt = n·sin θi.
      expect(Math.hypot(direction![0], direction![1])).toBeCloseTo(n * Math.sin((degrees * Math.PI) / 180), 12);
    }
    // Schlick on the less dense side: F → 1 as θ → critical from below, continuous with TIR.
    expect(bend(upAt(critical - 1e-6), UP, n, 1).reflectance).toBeGreaterThan(0.99);
    // Reversibility: a ray that enters and one that leaves along the same path share F.
    const entering = bend(downAt(50), UP, 1, n);
    const leaving = bend([-entering.direction![0], 0, -entering.direction![2]], UP, n, 1);
    expect(leaving.reflectance).toBeCloseTo(entering.reflectance, 12);
  });

  it('spreads disc points over the unit disc, one per equal area, from the golden angle', () => {
    expect(GOLDEN_ANGLE).toBe(Math.PI * (3 - Math.sqrt(5)));
    const count = 200;
    let inner = 0;
    for (let k = 0; k < count; k++) {
      const [u, v] = checks.discPoint(k, count, 0.3);
      const r = Math.hypot(u, v);
      expect(r).toBeLessThan(1);
      if (r < Math.SQRT1_2) inner++;
    }
    // The inner disc of radius 1/√2 holds half the area, so half the points.
    expect(inner).toBe(count / 2);
  });

  it('has room in the medium stack for every bounce', () => {
    expect(MEDIUM_STACK_DEPTH).toBeGreaterThan(MAX_BOUNCES);
  });
});

/** The nearest hit of a ray in `packed`, with its unit normal; fails the test on a miss. */
function hitOf(tracer: KernelProbe, origin: Vec, direction: Vec) {
  const hit = tracer.probe(...origin, ...direction);
  expect(hit).not.toBeNull();
  return { point: [...hit!.point] as Vec, normal: [...hit!.normal] as Vec };
}

/** Follows a ray from `origin` along `direction` through surfaces, bending it at each from index `indices[i]` to `indices[i + 1]`. */
function follow(tracer: KernelProbe, origin: Vec, direction: Vec, indices: readonly number[]) {
  let o = origin, d = direction;
  for (let i = 0; i + 1 < indices.length; i++) {
    const { point, normal } = hitOf(tracer, o, d);
    d = bend(d, normal, indices[i], indices[i + 1]).direction!;
    // Step off the surface along the new direction, so the next probe does not find it again.
    o = [point[0] + 1e-7 * d[0], point[1] + 1e-7 * d[1], point[2] + 1e-7 * d[2]];
  }
  return { origin: o, direction: d };
}

/** A slab of glass between z = 0 and z = −thickness: the top plane's outside is up, the bottom's down. */
const slab = (thickness: number, n: number, below = '') =>
  `global {\n max_reflect 6\n}\n` +
  `item {\n type plane\n opacity 0\n refract_index ${n}\n}\n` +
  `item {\n type plane\n coords 0 0 ${-thickness}\n rot 180 0 0\n opacity 0\n refract_index ${n}\n}\n` +
  below;

describe('a ray through a glass slab', () => {
  it('comes out parallel, displaced sideways by t·sin(θ − θt)/cos θt', () => {
    const n = 1.5;
    const thickness = 40;
    const tracer = new KernelProbe(buildClean(slab(thickness, n)).packed);
    for (const degrees of [15, 45, 70]) {
      const theta = (degrees * Math.PI) / 180;
      const thetaT = Math.asin(Math.sin(theta) / n);
      const d = downAt(degrees);
      const start: Vec = [-30 * d[0], 0, -30 * d[2]];
      const out = follow(tracer, start, d, [1, n, 1]);
      for (let k = 0; k < 3; k++) expect(out.direction[k]).toBeCloseTo(d[k], 13);
      // The distance between the incoming line and the outgoing one.
      const between: Vec = [out.origin[0] - start[0], out.origin[1] - start[1], out.origin[2] - start[2]];
      const along = dot(between, d);
      const displacement = Math.hypot(between[0] - along * d[0], between[1] - along * d[1], between[2] - along * d[2]);
      expect(displacement).toBeCloseTo((thickness * Math.sin(theta - thetaT)) / Math.cos(thetaT), 6);
    }
  });

  it('lands a camera ray, in the integrator, where the bent path does, not where the straight one would', () => {
    // The floor's texture tells where a ray lands: texel row ty = ⌊128 − x⌋ is written in red.
    const side = 256;
    const rgba = new Uint8Array(side * side * 4);
    for (let ty = 0; ty < side; ty++) for (let tx = 0; tx < side; tx++) rgba.set([ty, 0, 0, 255], (ty * side + tx) * 4);
    const floorZ = -70;
    const n = 1.5;
    const thickness = 40;
    const floor = `item {\n type plane\n coords 0 0 ${floorZ}\n tex ramp.png\n}\n`;
    const { packed } = buildClean(slab(thickness, n, floor), new Map([['ramp.png', { width: side, height: side, rgba }]]));
    const tracer = new KernelProbe(packed);
    const degrees = 45;
    const d = downAt(degrees);
    const start: Vec = [-60, 0, 60];
    const traced = tracer.trace(...start, ...d);
    expect(traced.rays.transmitted).toBeGreaterThanOrEqual(2);
    // Through each face, (1 − F) of the light goes on; what the faces reflect inside adds < 0.2%.
    const first = bend(d, UP, 1, n);
    const second = bend(first.direction!, UP, n, 1);
    const through = (1 - first.reflectance) * (1 - second.reflectance);
    const row = (traced.colour[0] * 255) / through;
    const bent = follow(tracer, start, d, [1, n, 1]);
    const landX = bent.origin[0] + ((floorZ - bent.origin[2]) / bent.direction[2]) * bent.direction[0];
    const straightX = start[0] + ((floorZ - start[2]) / d[2]) * d[0];
    expect(Math.abs(row - Math.floor(128 - landX))).toBeLessThan(1);
    expect(Math.abs(row - Math.floor(128 - straightX))).toBeGreaterThan(10);
  });
});

describe('a ball lens', () => {
  it('focuses a paraxial parallel beam at f = nR/(2(n − 1)) from its centre', () => {
    const n = 1.5;
    const radius = 50;
    const focal = (n * radius) / (2 * (n - 1));
    const tracer = new KernelProbe(buildClean(`item {\n type sphere\n radius ${radius}\n opacity 0\n refract_index ${n}\n}\n`).packed);
    // Rays parallel to +x at height h cross the axis short of f by the ball's spherical
    // aberration, which grows as h²: about f·(h/R)² here. At h ≤ R/100 that is < 0.01 of 75.
    for (const h of [0.1, 0.25, 0.5]) {
      const out = follow(tracer, [-200, 0, h], [1, 0, 0], [1, n, 1]);
      const crossing = out.origin[0] - (out.origin[2] / out.direction[2]) * out.direction[0];
      expect(Math.abs(crossing - focal)).toBeLessThan(focal * (h / radius) ** 2 * 1.5);
      expect(crossing).toBeLessThan(focal);
    }
  });
});

/** A camera ray from `origin` along `direction` through `packed`: its colour and its rays. */
function cameraRay(packed: PackedScene, origin: Vec, direction: Vec) {
  return new KernelProbe(packed).trace(...origin, ...unit(direction));
}

describe('the integrator', () => {
  // Looking up from under water (index 1.33) at a red sky, over a blue floor.
  const underWater = buildClean(
    'global {\n max_reflect 3\n}\n' +
      'item {\n type plane\n opacity 0\n refract_index 1.33\n}\n' +
      'item {\n type plane\n coords 0 0 100\n color FF0000\n}\n' +
      'item {\n type plane\n coords 0 0 -100\n color 0000FF\n}\n',
  ).packed;
  const critical = Math.asin(1 / 1.33);

  it('reflects totally from under a water surface above the critical angle, and sees the sky below it', () => {
    const looking = (angle: number): Vec => [Math.sin(angle), 0, Math.cos(angle)];
    const steep = cameraRay(underWater, [0, 0, -50], looking(critical - 0.05));
    expect(steep.rays.transmitted).toBe(1);
    expect(steep.colour[0]).toBeGreaterThan(0.5);
    const shallow = cameraRay(underWater, [0, 0, -50], looking(critical + 0.05));
    expect(shallow.rays.transmitted).toBe(0);
    expect(shallow.rays.reflected).toBe(1);
    expect(shallow.colour[0]).toBe(0);
    expect(shallow.colour[2]).toBe(1);
  });

  it('uses the pair of indices of the media a ray crosses: a glass ball under water', () => {
    // Red marks where a ray lands on the floor, as in the slab test.
    const side = 256;
    const rgba = new Uint8Array(side * side * 4);
    for (let ty = 0; ty < side; ty++) for (let tx = 0; tx < side; tx++) rgba.set([ty, 0, 0, 255], (ty * side + tx) * 4);
    const scene =
      'global {\n max_reflect 8\n}\n' +
      'item {\n type plane\n coords 0 0 0\n opacity 0\n refract_index 1.33\n}\n' +
      'item {\n type sphere\n coords 0 0 -60\n radius 30\n opacity 0\n refract_index 1.5\n}\n' +
      'item {\n type plane\n coords 0 0 -120\n tex ramp.png\n}\n';
    const { packed } = buildClean(scene, new Map([['ramp.png', { width: side, height: side, rgba }]]));
    const tracer = new KernelProbe(packed);
    const d = unit([0.3, 0, -1]);
    const start: Vec = [-40, 0, 50];
    const traced = tracer.trace(...start, ...d);
    const landing = (indices: number[]) => {
      const out = follow(tracer, start, d, indices);
      return out.origin[0] + ((-120 - out.origin[2]) / out.direction[2]) * out.direction[0];
    };
    // Air → water → glass → water: the right pairs put the ray on one row, wrong ones elsewhere.
    const right = landing([1, 1.33, 1.5, 1.33]);
    const glassFromAir = landing([1, 1.33, 1.5, 1]);
    // The weight of the straight-on path: (1 − F) at each of the three surfaces.
    let weight = 1;
    let o = start, dir = d;
    const indices = [1, 1.33, 1.5, 1.33];
    for (let i = 0; i < 3; i++) {
      const { point, normal } = hitOf(tracer, o, dir);
      const bent = bend(dir, normal, indices[i], indices[i + 1]);
      weight *= 1 - bent.reflectance;
      dir = bent.direction!;
      o = [point[0] + 1e-7 * dir[0], point[1] + 1e-7 * dir[1], point[2] + 1e-7 * dir[2]];
    }
    const row = (traced.colour[0] * 255) / weight;
    expect(Math.abs(right - glassFromAir)).toBeGreaterThan(3);
    expect(Math.abs(row - Math.floor(128 - right))).toBeLessThan(1.5);
    expect(Math.abs(row - Math.floor(128 - glassFromAir))).toBeGreaterThan(2);
  });

  it('counts a bent ray as transmitted and its Fresnel share as reflected, and stops at the ray-tree limit', () => {
    const glass = buildClean('global {\n max_reflect 2\n}\nitem {\n type sphere\n radius 10\n opacity 0\n refract_index 1.5\n}\n').packed;
    const ray = cameraRay(glass, [-50, 0, 0], [1, 0, 0]);
    // Hit, then (depth 1) the far side from inside: each splits in two; depth 2 may not split.
    expect(ray.rays.transmitted).toBe(2);
    expect(ray.rays.reflected).toBe(2);
  });
});

describe('the key table', () => {
  it('gives each optics key a default the hover and completions show', () => {
    expect(keySummary(keySpec('light', 'size')!)).toBe('1 number · default 0');
    expect(keySummary(keySpec('light', 'samples')!)).toBe('1 whole number · default 1');
    // No number stands for "none": the doc says it.
    expect(keySummary(keySpec('item', 'refract_index')!)).toBe('1 number');
    expect(keySpec('item', 'refract_index')!.doc).toMatch(/Default none: straight through\.$/);
  });
});

describe('the compiler', () => {
  it('bounds refract_index and samples, and warns where they have no effect, on the entry', () => {
    const scene = (item: string, light = '') =>
      located(build(`light {\n coords 0 0 50\n${light}}\nitem {\n type sphere\n${item}}\n`).diagnostics);
    expect(scene(' refract_index 0.5\n opacity 50\n')[0]).toMatch(/^error 6:/);
    expect(scene(' refract_index 11\n opacity 50\n')[0]).toMatch(/^error 6:/);
    expect(scene(' refract_index 1.5\n opacity 50\n')).toEqual([]);
    expect(scene(' refract_index 1.5\n')).toEqual([
      'warning 6:2-19 refract_index has no effect on an opaque item (opacity 100): no light goes through it to bend; give it an opacity below 100',
    ]);
    expect(scene('', ' samples 8\n')).toEqual([
      'warning 3:2-11 samples 8 has no effect on a point light: every shadow ray would go to the same point; give the light a size (its diameter) for soft shadows',
    ]);
    expect(scene('', ` size 10\n samples ${MAX_SHADOW_SAMPLES}\n`)).toEqual([]);
    expect(scene('', ` size 10\n samples ${MAX_SHADOW_SAMPLES + 1}\n`)[0]).toMatch(/^error 4:/);
    expect(scene('', ' size -1\n')[0]).toMatch(/^error 3:/);
    const portal = located(
      build(
        'item {\n type portal\n portal_id 1\n refract_index 1.5\n}\nitem {\n type portal\n coords 50 0 0\n portal_id 1\n}\n',
      ).diagnostics,
    );
    expect(portal).toEqual(['warning 4:2-19 refract_index has no effect on a portal: rays through it go out of its partner, unbent']);
  });
});

describe('a disc light', () => {
  // A disc light 40 across at height 200 over a floor; an opaque board at height 100 covers x < 0.
  const H = 200, h = 100, D = 40;
  const scene = (samples: number) =>
    buildClean(
      `light {\n coords 0 0 ${H}\n size ${D}\n samples ${samples}\n}\n` +
        `item {\n type plane\n coords 0 0 ${h}\n limits -1000 0 -1000 1000 0 0\n}\n` +
        'item {\n type plane\n}\n',
    ).packed;

  /** The share of the light the probe reports at floor point (x, 0, 0), reached by a ray from below. */
  const shareAt = (probe: KernelProbe, x: number) => {
    const hit = probe.probe(x, 0, -10, 0, 0, 1)!;
    expect(hit.point).toEqual([x, 0, 0]);
    return hit.lights[0];
  };

  /** The share of the disc (facing the point) seen from floor point (x, 0, 0), by a fine grid over it. */
  function exactShare(x: number): number {
    const w = unit([-x, 0, H]);
    const a = unit([w[2], 0, -w[0]]);
    const b: Vec = [0, 1, 0];
    let seen = 0, all = 0;
    const steps = 600;
    for (let i = 0; i < steps; i++) {
      for (let j = 0; j < steps; j++) {
        const u = ((i + 0.5) / steps) * 2 - 1, v = ((j + 0.5) / steps) * 2 - 1;
        if (u * u + v * v > 1) continue;
        all++;
        const q: Vec = [(D / 2) * (u * a[0] + v * b[0]), (D / 2) * (u * a[1] + v * b[1]), H + (D / 2) * (u * a[2] + v * b[2])];
        // Where the ray from the point to q crosses the board's height.
        const crossing = x + ((q[0] - x) * h) / q[2];
        if (crossing >= 0) seen++;
      }
    }
    return seen / all;
  }

  it('lights a point in the penumbra by the visible fraction of the disc, within the sampling error', () => {
    const samples = 256;
    const tracer = new KernelProbe(scene(samples));
    // The penumbra on the floor spans x in (−D/2, D/2)·h/(H − h) around 0.
    for (const x of [-15, -8, -3, 0, 4, 10, 16]) {
      const share = shareAt(tracer, x);
      const exact = exactShare(x);
      expect(exact).toBeGreaterThan(0.02);
      expect(exact).toBeLessThan(0.98);
      expect(share).toBeGreaterThan(0);
      expect(share).toBeLessThan(1);
      // Each point stands for 1/256 of the disc; a straight cut across it passes ~√256 of their
      // cells, each of which may fall either way: an error of about 16/256/2 ≈ 0.03.
      expect(Math.abs(share - exact)).toBeLessThan(0.035);
    }
  });

  it('lights a point out of the penumbra fully, and one in the umbra not at all', () => {
    const tracer = new KernelProbe(scene(64));
    expect(shareAt(tracer, 40)).toBe(1);
    expect(shareAt(tracer, -40)).toBe(0);
  });

  it('is a point light, byte for byte, with size 0, whatever its samples', () => {
    const text = (light: string) =>
      `global {\n width 64\n height 48\n}\neye {\n coords -200 0 60\n rot 0 15 0\n}\nlight {\n coords -50 80 120\n${light}}\n` +
      'item {\n type sphere\n radius 30\n}\nitem {\n type plane\n coords 0 0 -30\n checkerboard 20\n}\n';
    const plain = renderSamples(buildClean(text('')).packed);
    for (const light of [' size 0\n samples 1\n', ' size 0\n samples 16\n']) {
      const keyed = renderSamples(build(text(light)).packed!);
      expect(keyed.image.samples).toEqual(plain.image.samples);
      expect(keyed.rays).toEqual(plain.rays);
    }
  });

  it('spends `samples` shadow rays per hit, and lights by the share, deterministically', () => {
    const text = `global {\n width 48\n height 32\n}\neye {\n coords -200 0 60\n rot 0 15 0\n}\nlight {\n coords -50 80 120\n size 30\n samples 9\n}\n` +
      'item {\n type sphere\n radius 30\n}\nitem {\n type plane\n coords 0 0 -30\n}\n';
    const first = renderSamples(buildClean(text).packed);
    const again = renderSamples(buildClean(text).packed);
    expect(again.image.samples).toEqual(first.image.samples);
    expect(first.rays.shadow).toBe(9 * first.rays.camera - 9 * countMisses(first.image.samples));
  });
});

/** Samples whose camera ray hit nothing (black, with this scene's white items and no ambient). */
function countMisses(samples: Uint8Array): number {
  let misses = 0;
  for (let i = 0; i < samples.length; i += 3) if (samples[i] === 0 && samples[i + 1] === 0 && samples[i + 2] === 0) misses++;
  return misses;
}

describe('shadows of refracting items', () => {
  // The eye looks along +x at a wall (x = 150); the light is high above it, and a see-through
  // sheet at z = 150 lies across the light's path to the wall, not across the eye's.
  const scene = (sheet: string) =>
    'global {\n width 9\n height 9\n distscreen 100\n max_reflect 2\n}\neye {\n coords 0 0 0\n}\nlight {\n coords 100 0 300\n}\n' +
    'item {\n type plane\n coords 150 0 0\n rot 0 90 0\n}\n' +
    `item {\n type plane\n coords 150 0 150\n limits -60 60 -60 60 0 0\n ${sheet}\n}\n`;
  // The centre pixel (its ray through the pixel's corner, half a pixel off the axis), lit at about
  // |n·l| = 50/√(50² + 300²) of white, or black in shadow.
  const centre = (sheet: string) => renderSamples(buildClean(scene(sheet)).packed).image.samples[(4 * 9 + 4) * 3];
  const lit = Math.floor(255 * (50 / Math.hypot(50, 300)));

  it('a see-through refracting item lets shadow rays through; other items still block them', () => {
    expect(Math.abs(centre('opacity 10\n refract_index 1.5') - lit)).toBeLessThanOrEqual(2);
    expect(centre('opacity 10')).toBe(0);
    // An opaque item with an index (which the compiler warns has no effect) still casts its shadow.
    expect(centre('refract_index 1.5')).toBe(0);
  });

  it('are seen by the probe as shading sees them: a light share of 1 behind a see-through refracting sheet, 0 behind others', () => {
    // A ray along +x from the eye reaches the wall at (150, 0, 0), under the sheet.
    const share = (sheet: string) => new KernelProbe(buildClean(scene(sheet)).packed).probe(0, 0, 0, 1, 0, 0)!.lights;
    expect(share('opacity 10\n refract_index 1.5')).toEqual([1]);
    expect(share('opacity 10')).toEqual([0]);
    expect(share('refract_index 1.5')).toEqual([0]);
  });
});
