/**
 * The kernel's path integrator (`tracePathTile`) against what is known exactly: a white furnace,
 * the direct light of a point light on a diffuse plane, emitters alone at `bounces 0`; and its
 * bookkeeping: any split of a pixel's samples adds up to the same sums, nothing non-finite.
 * Scenes are switched to the path integrator field by field (`tests/support/path-scenes.ts`).
 */

import { describe, expect, it } from 'vitest';
import { srgbToLinear } from '../../src/tracer/colour-space.ts';
import { PATH_SUM_FIELDS, PATH_SUM_QUANTUM, PathSumField } from '../../src/tracer/layout.ts';
import { packScene } from '../../src/tracer/index.ts';
import { meshScene, triangleMesh } from '../support/mesh-scenes.ts';
import { CORNELL_BOX, CORNELL_ITEMS, CORNELL_PANEL, asPathScene, meanRadiance, pathScene, tracePathFrame } from '../support/path-scenes.ts';
import { buildClean } from '../support/scenes.ts';

/** A diffuse sphere filling the middle of the image, under the sky alone. */
const FURNACE = 'global {\n width 40\n height 30\n distscreen 100\n}\neye {\n coords -100 0 0\n}\nitem {\n type sphere\n radius 20\n}\n';

/**
 * Pixels whose own and 8 neighbours' first samples all hit item `item`: for a convex silhouette
 * the pixel's square lies inside it whole.
 */
function coveredPixels(frame: { width: number; height: number; ids: Int32Array }, item: number): [number, number][] {
  const covered: [number, number][] = [];
  const shows = (x: number, y: number) => frame.ids[y * frame.width + x] === item;
  for (let y = 1; y < frame.height - 1; y++) {
    for (let x = 1; x < frame.width - 1; x++) {
      if ([-1, 0, 1].every((dy) => [-1, 0, 1].every((dx) => shows(x + dx, y + dy)))) covered.push([x, y]);
    }
  }
  return covered;
}

describe('the path integrator', () => {
  it.each([0.3, 0.8])('shows a sphere of albedo %s under a uniform sky L as albedo·L at every pixel it covers (white furnace)', (albedo) => {
    const sky = [0.5, 1, 2] as const;
    const frame = tracePathFrame(pathScene(FURNACE, { sky, items: [{ albedo: [albedo, albedo, albedo] }] }), 0, 16);
    const covered = coveredPixels(frame, 0);
    expect(covered.length).toBeGreaterThan(200);
    for (const [x, y] of covered) {
      const [r, g, b] = meanRadiance(frame, x, y, 16);
      // Convex: every bounce leaves for the sky, so each sample is albedo·L but for the quantum.
      expect([r / sky[0], g / sky[1], b / sky[2]].map((c) => Math.abs(c - albedo) < 1e-4)).toEqual([true, true, true]);
    }
    // Around it, the sky itself.
    expect(meanRadiance(frame, 0, 0, 16)).toEqual(sky);
  });

  it('lets a sphere of albedo 1 vanish into the sky', () => {
    const sky = [0.25, 0.5, 1] as const;
    const frame = tracePathFrame(pathScene(FURNACE, { sky, items: [{ albedo: [1, 1, 1] }] }), 0, 8);
    expect(frame.ids.filter((id) => id === 0).length).toBeGreaterThan(200);
    for (let y = 0; y < frame.height; y++) {
      for (let x = 0; x < frame.width; x++) {
        const [r, g, b] = meanRadiance(frame, x, y, 8);
        expect(Math.max(Math.abs(r - sky[0]), Math.abs(g - sky[1]), Math.abs(b - sky[2]))).toBeLessThan(1e-4);
      }
    }
  });

  it('lights a diffuse plane from a point light with albedo/π · I·cosθ / r² (within 1%)', () => {
    // The eye at the origin looks along +x at the plane x = 100; the light hangs in front of it.
    const width = 40, height = 30, distscreen = 40;
    const text = `global {\n width ${width}\n height ${height}\n distscreen ${distscreen}\n}\neye {\n coords 0 0 0\n}\nlight {\n coords 40 10 5\n}\nitem {\n type plane\n coords 100 0 0\n rot 0 90 0\n}\n`;
    const albedo = 0.5;
    const intensity = [3000, 2000, 1000] as const;
    const frame = tracePathFrame(pathScene(text, { items: [{ albedo: [albedo, albedo, albedo] }], lights: [intensity] }), 0, 16);
    const checked = [[20, 15], [0, 0], [39, 29], [5, 25], [33, 4], [12, 18]];
    for (const [x, y] of checked) {
      // The pixel centre's ray: the camera's (distscreen, (W/2 − x)/1, (H/2 − y)/1), unrotated.
      const cy = width / 2 - (x + 0.5), cz = height / 2 - (y + 0.5);
      const point = [100, (100 * cy) / distscreen, (100 * cz) / distscreen];
      const toLight = [40 - point[0], 10 - point[1], 5 - point[2]];
      const r2 = toLight[0] ** 2 + toLight[1] ** 2 + toLight[2] ** 2;
      const cosine = Math.abs(toLight[0]) / Math.sqrt(r2);
      const expected = intensity.map((i) => ((albedo / Math.PI) * i * cosine) / r2);
      const seen = meanRadiance(frame, x, y, 16);
      seen.forEach((c, k) => expect(Math.abs(c / expected[k] - 1), `pixel ${x},${y} channel ${k}`).toBeLessThan(0.01));
    }
  });

  it('adds up to the same sums whether a pixel traces samples [0, n) at once or [0, k) and [k, n)', () => {
    const packed = pathScene(CORNELL_BOX, { items: CORNELL_ITEMS });
    const whole = tracePathFrame(packed, 0, 7);
    const head = tracePathFrame(packed, 0, 3);
    const tail = tracePathFrame(packed, 3, 7);
    let lit = 0;
    for (let k = 0; k < whole.sums.length; k++) {
      expect(head.sums[k] + tail.sums[k]).toBe(whole.sums[k]);
      if (whole.sums[k] > 0) lit++;
    }
    expect(lit).toBeGreaterThan(whole.sums.length / 2);
    // Every channel sum is a whole number of quanta.
    for (let k = 0; k < whole.sums.length; k += PATH_SUM_FIELDS) expect(Number.isInteger(whole.sums[k + PathSumField.Red] / PATH_SUM_QUANTUM)).toBe(true);
    expect(head.ids).toEqual(whole.ids);
  });

  it('sees only emitters at bounces 0', () => {
    const frame = tracePathFrame(pathScene(CORNELL_BOX, { items: CORNELL_ITEMS, bounces: 0 }), 0, 4);
    const emission = CORNELL_ITEMS[CORNELL_PANEL].emission!;
    let panel = 0;
    for (let y = 0; y < frame.height; y++) {
      for (let x = 0; x < frame.width; x++) {
        const [r, g, b] = meanRadiance(frame, x, y, 4);
        // Each sample sees the panel's emission or nothing: a pixel is a share of the emission.
        const share = r / emission[0];
        expect([g, b]).toEqual([share * emission[1], share * emission[2]].map((c) => expect.closeTo(c, 4)));
        expect(Number.isInteger(Math.round(share * 4 * 1e6) / 1e6)).toBe(true);
        if (frame.ids[y * frame.width + x] === CORNELL_PANEL) panel++;
        else if (y > frame.height / 2) expect(r + g + b).toBe(0);
      }
    }
    expect(panel).toBeGreaterThan(10);
  });

  it('lights the box more with more bounces, and at bounces 1 with direct light alone', () => {
    // The light reflected by everything but the panel (seen directly at every count of bounces).
    const reflected = (bounces: number) => {
      const frame = tracePathFrame(pathScene(CORNELL_BOX, { items: CORNELL_ITEMS, bounces }), 0, 4);
      let sum = 0;
      for (let k = 0; k < frame.ids.length; k++) if (frame.ids[k] !== CORNELL_PANEL) sum += frame.sums[k * PATH_SUM_FIELDS + PathSumField.Green];
      return sum;
    };
    const [none, direct, some, many] = [0, 1, 2, 8].map(reflected);
    // None but the panel's edges at 0; the first bounce adds most, the next ones less and less.
    expect(direct).toBeGreaterThan(none * 3);
    expect(some).toBeGreaterThan(direct * 1.1);
    expect(many).toBeGreaterThan(some * 1.05);
    expect(many - some).toBeLessThan(some - direct);
  });

  it('counts no sample whose radiance is not finite', () => {
    const frame = tracePathFrame(pathScene(CORNELL_BOX, { items: CORNELL_ITEMS }), 0, 4);
    expect(frame.rays.camera).toBe(frame.width * frame.height * 4);
    expect(frame.nonFinite).toBe(0);
    expect(frame.sums.every(Number.isFinite)).toBe(true);
  });

  it('shows a glass sphere under a uniform sky as the sky (energy kept through Fresnel, refraction and total internal reflection)', () => {
    const sky = [0.4, 0.6, 0.8] as const;
    const text = FURNACE.replace('radius 20\n', 'radius 20\n opacity 0\n refract_index 1.5\n');
    const frame = tracePathFrame(pathScene(text, { sky, bounces: 64, items: [{ albedo: [1, 1, 1] }] }), 0, 64);
    const covered = coveredPixels(frame, 0);
    expect(covered.length).toBeGreaterThan(200);
    const mean = [0, 0, 0];
    for (const [x, y] of covered) meanRadiance(frame, x, y, 64).forEach((c, k) => (mean[k] += c / covered.length));
    mean.forEach((c, k) => expect(Math.abs(c / sky[k] - 1), `channel ${k}`).toBeLessThan(0.01));
  });

  it('passes straight through an item of opacity 0 without refract_index', () => {
    const sky = [0.4, 0.6, 0.8] as const;
    const frame = tracePathFrame(pathScene(FURNACE.replace('radius 20\n', 'radius 20\n opacity 0\n'), { sky, items: [{ albedo: [0.5, 0.5, 0.5] }] }), 0, 4);
    expect(frame.ids.filter((id) => id === 0).length).toBeGreaterThan(200);
    for (let k = 0; k < frame.sums.length; k += PATH_SUM_FIELDS) expect(Math.abs(frame.sums[k + PathSumField.Blue] / 4 - sky[2])).toBeLessThan(1e-4);
    expect(frame.rays.transmitted).toBeGreaterThan(0);
  });

  it("reflects a uniform sky off a GGX sphere seen head-on by GGX's directional albedo", () => {
    // E(μo = 1) = ∫ D(h)·G2(wo, wi) / 4 dωi for F = 1 (the mirror is untinted), by quadrature.
    const alpha = 0.25, a2 = alpha * alpha;
    const lambda = (mu: number) => (Math.sqrt(1 + (a2 * (1 - mu * mu)) / (mu * mu)) - 1) / 2;
    let albedoOfGgx = 0;
    const steps = 200000;
    for (let i = 0; i < steps; i++) {
      const theta = ((i + 0.5) / steps) * (Math.PI / 2);
      const mu = Math.cos(theta);
      const hz = Math.cos(theta / 2);
      const d = a2 / (Math.PI * (hz * hz * (a2 - 1) + 1) ** 2);
      albedoOfGgx += ((d / (1 + lambda(mu))) / 4) * Math.sin(theta) * 2 * Math.PI * ((Math.PI / 2) / steps);
    }
    expect(albedoOfGgx).toBeGreaterThan(0.9);
    expect(albedoOfGgx).toBeLessThan(1);
    const sky = [1, 1, 1] as const;
    const text = FURNACE.replace('radius 20\n', 'radius 20\n reflect 100\n');
    const frame = tracePathFrame(pathScene(text, { sky, items: [{ roughness: alpha }] }), 0, 256);
    let mean = 0;
    for (let y = 14; y <= 16; y++) for (let x = 19; x <= 21; x++) mean += meanRadiance(frame, x, y, 256)[1] / 9;
    expect(Math.abs(mean / albedoOfGgx - 1)).toBeLessThan(0.01);
  });

  // A diffuse plane at x = 100 facing the eye at the origin, lit by one emitter only (bounces 1).
  const LIT_PLANE = 'global {\n width 40\n height 30\n distscreen 40\n}\neye {\n coords 0 0 0\n}\nitem {\n type plane\n coords 100 0 0\n rot 0 90 0\n}\n';
  /** The mean of `radiance(p)` over the points p of the plane pixel (x, y) covers (16×16 of them). */
  const overPixel = (x: number, y: number, radiance: (p: number[]) => number) => {
    let sum = 0;
    for (let i = 0; i < 16; i++) for (let j = 0; j < 16; j++) sum += radiance([100, (100 * (20 - (x + (i + 0.5) / 16))) / 40, (100 * (15 - (y + (j + 0.5) / 16))) / 40]);
    return sum / 256;
  };
  // Uniform cone and area sampling leave the cosines at the lit point to chance: the mean is held
  // to 4 standard errors (from the pixel's own sums of luminance squared), each below 1.5%.
  const EMITTER_SAMPLES = 1024;
  const expectWithinNoise = (frame: ReturnType<typeof tracePathFrame>, x: number, y: number, expected: number) => {
    const at = (y * frame.width + x) * PATH_SUM_FIELDS;
    const mean = meanRadiance(frame, x, y, EMITTER_SAMPLES)[0];
    // A grey scene: the luminance is the red channel.
    const spread = Math.sqrt(Math.max(0, frame.sums[at + PathSumField.LuminanceSquared] / EMITTER_SAMPLES - mean * mean));
    const error = spread / Math.sqrt(EMITTER_SAMPLES) / mean;
    expect(error, `pixel ${x},${y}: standard error`).toBeLessThan(0.015);
    expect(Math.abs(mean / expected - 1), `pixel ${x},${y}`).toBeLessThan(4 * error);
  };
  const PLANE_PIXELS = [[20, 15], [2, 2], [37, 27], [5, 25], [33, 4], [12, 18], [28, 20]];

  it('lights a diffuse plane from an emitting sphere as albedo·L·sin²α·cosθ, light and bounce sampling weighed together', () => {
    const centre = [80, 30, 6], radius = 6, radiance = 50, albedo = 0.6;
    const text = LIT_PLANE + `item {\n type sphere\n coords ${centre.join(' ')}\n radius ${radius}\n}\n`;
    const frame = tracePathFrame(pathScene(text, { bounces: 1, items: [{ albedo: [albedo, albedo, albedo] }, { emission: [radiance, radiance, radiance] }] }), 0, EMITTER_SAMPLES);
    for (const [x, y] of PLANE_PIXELS) {
      expect(frame.ids[y * 40 + x]).toBe(0);
      const expected = overPixel(x, y, (p) => {
        const w = centre.map((c, k) => c - p[k]);
        const d2 = w[0] ** 2 + w[1] ** 2 + w[2] ** 2;
        return albedo * radiance * ((radius * radius) / d2) * (-w[0] / Math.sqrt(d2));
      });
      expectWithinNoise(frame, x, y, expected);
    }
  });

  // The emitter: a rectangle, or the same square as a mesh of two triangles wound towards +z.
  const EMITTING_SQUARES = {
    rectangle: (half: number) => pathScene(LIT_PLANE + `item {\n type plane\n coords 80 -30 5\n rot 0 90 0\n limits ${-half} ${half} ${-half} ${half} 0 0\n}\n`, {}),
    'triangle mesh': (half: number) => asPathScene(packScene(meshScene(LIT_PLANE + 'item {\n type sphere\n coords 80 -30 5\n rot 0 90 0\n}\n', [triangleMesh([-half, -half, 0, half, -half, 0, half, half, 0, -half, half, 0], [0, 1, 2, 0, 2, 3])], [{ mesh: 0 }])), {}),
  };
  it.each(Object.keys(EMITTING_SQUARES))("lights a diffuse plane from an emitting %s as albedo/π times Lambert's polygon irradiance", (emitter) => {
    const radiance = 20, albedo = 0.6, half = 8;
    const corner = (u: number, v: number) => [80, -30 + u, 5 + v];
    const packed = asPathScene(EMITTING_SQUARES[emitter as keyof typeof EMITTING_SQUARES](half), { bounces: 1, items: [{ albedo: [albedo, albedo, albedo] }, { emission: [radiance, radiance, radiance] }] });
    const frame = tracePathFrame(packed, 0, EMITTER_SAMPLES);
    // Sampled as a light: a shadow ray from (nearly) every sample that lands on the plane.
    expect(frame.rays.shadow).toBeGreaterThan((frame.width * frame.height * EMITTER_SAMPLES) / 2);
    let checked = 0;
    for (const [x, y] of PLANE_PIXELS) {
      if (frame.ids[y * 40 + x] !== 0) continue;
      checked++;
      const expected = overPixel(x, y, (p) => {
        const vertices = [corner(-half, -half), corner(half, -half), corner(half, half), corner(-half, half)].map((v) => {
          const w = v.map((c, k) => c - p[k]);
          const length = Math.hypot(...w);
          return w.map((c) => c / length);
        });
        // E = L/2 · |Σ angle(u_i, u_i+1) · n·normalise(u_i × u_i+1)|, n the plane's normal (−x).
        let sum = 0;
        for (let i = 0; i < 4; i++) {
          const a = vertices[i], b = vertices[(i + 1) % 4];
          const cross = [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
          sum += Math.acos(a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) * (-cross[0] / Math.hypot(...cross));
        }
        return (albedo / Math.PI) * (radiance / 2) * Math.abs(sum);
      });
      expectWithinNoise(frame, x, y, expected);
    }
    expect(checked).toBeGreaterThan(4);
  });

  it('keeps a plane at the focus distance sharp through a wide lens, and blurs it elsewhere', () => {
    const text = 'global {\n width 40\n height 30\n distscreen 40\n}\neye {\n coords 0 0 0\n}\nlight {\n coords 40 10 5\n}\nitem {\n type plane\n coords 100 0 0\n rot 0 90 0\n limits 0 0 -100 0 0 0\n}\n';
    const settings = { items: [{ albedo: [0.5, 0.5, 0.5] as const }], lights: [[3000, 3000, 3000] as const] };
    const pinhole = tracePathFrame(pathScene(text, settings), 0, 16);
    const focused = tracePathFrame(pathScene(text, { ...settings, lensRadius: 10, focusDistance: 100 }), 0, 16);
    const blurred = tracePathFrame(pathScene(text, { ...settings, lensRadius: 10, focusDistance: 50 }), 0, 16);
    // The plane is cut at y = 0, the image's middle column. Pixels unlike the pinhole's:
    const differing = (frame: typeof pinhole) => {
      let count = 0;
      for (let y = 0; y < 30; y++) for (let x = 0; x < 40; x++) {
        const seen = meanRadiance(frame, x, y, 16)[1], sharp = meanRadiance(pinhole, x, y, 16)[1];
        if (Math.abs(seen - sharp) > 0.05 * sharp + 1e-6) count++;
      }
      return count;
    };
    // Lambertian and at the focus, each lens sample sees the pinhole's point: the same radiance.
    expect(differing(focused)).toBeLessThanOrEqual(2);
    // Out of focus the edge spreads over a band (a circle of confusion 4 pixels across on the plane).
    expect(differing(blurred)).toBeGreaterThan(60);
  });

  it("decodes a texture's sRGB texels to linear albedo, times the intensity share", () => {
    // One colour in every texel: the sphere under the sky is that albedo times the sky, as in the furnace.
    const texel = [200, 100, 30];
    const texture = { width: 2, height: 2, rgba: new Uint8Array(16).map((_, i) => (i % 4 === 3 ? 255 : texel[i % 4])) };
    const sky = [1, 1, 1] as const;
    const text = FURNACE.replace('radius 20\n', 'radius 20\n tex t.png\n tex_rep 1\n intensity 80\n');
    const frame = tracePathFrame(pathScene(text, { sky, items: [{ albedo: [0, 0, 0] }] }, new Map([['t.png', texture]])), 0, 4);
    const covered = coveredPixels(frame, 0);
    expect(covered.length).toBeGreaterThan(200);
    const expected = texel.map((byte) => Math.min(1, srgbToLinear(byte / 255) * 0.8));
    for (const [x, y] of covered) meanRadiance(frame, x, y, 4).forEach((c, k) => expect(Math.abs(c - expected[k])).toBeLessThan(1e-4));
  });

  it('renders the furnace written with the language\'s keys as their packed fields say', () => {
    const text = 'global {\n width 40\n height 30\n distscreen 100\n integrator path\n sky 808080\n sky_power 2\n}\neye {\n coords -100 0 0\n}\nitem {\n type sphere\n radius 20\n color 808080\n intensity 50\n}\n';
    const frame = tracePathFrame(buildClean(text).packed, 0, 4);
    const grey = srgbToLinear(128 / 255);
    const covered = coveredPixels(frame, 0);
    expect(covered.length).toBeGreaterThan(200);
    for (const [x, y] of covered) expect(Math.abs(meanRadiance(frame, x, y, 4)[1] - grey * 0.5 * grey * 2)).toBeLessThan(1e-4);
    expect(Math.abs(meanRadiance(frame, 0, 0, 4)[1] - grey * 2)).toBeLessThan(1e-4);
  });
});
