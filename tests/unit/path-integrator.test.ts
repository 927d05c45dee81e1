/**
 * The kernel's path integrator (`tracePathTile`) against what is known exactly: a white furnace,
 * the direct light of a point light on a diffuse plane, emitters alone at `bounces 0`; and its
 * bookkeeping: any split of a pixel's samples adds up to the same sums, nothing non-finite.
 * Scenes are switched to the path integrator field by field (`tests/support/path-scenes.ts`).
 */

import { describe, expect, it } from 'vitest';
import { PATH_SUM_FIELDS, PATH_SUM_QUANTUM, PathSumField } from '../../src/tracer/layout.ts';
import { CORNELL_BOX, CORNELL_ITEMS, CORNELL_PANEL, meanRadiance, pathScene, tracePathFrame } from '../support/path-scenes.ts';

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
});
