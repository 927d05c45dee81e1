/**
 * The sRGB transfer functions of `colour-space.ts` against IEC 61966-2-1, as TypeScript compiles
 * them for the packer and the hosts and as AssemblyScript compiles them into the kernel (through
 * `KernelChecks`): known values, the straight segment below the knee, continuity at the knee,
 * monotony, and round trips.
 */

import { describe, expect, it } from 'vitest';
import { linearToSrgb, srgbToLinear } from '../../src/tracer/colour-space.ts';
import { KernelChecks } from '../../src/tracer/kernel/checks.ts';
import { KernelInstance, SCENE_AT } from '../../src/tracer/kernel/kernel.ts';
import { TRACE_ENGINES } from '../../src/tracer/kernel/engine.ts';
import { buildClean } from '../support/scenes.ts';

const kernel = new KernelChecks(buildClean('item {\n type sphere\n}\n').packed);

const builds: [string, { srgbToLinear(encoded: number): number; linearToSrgb(linear: number): number }][] = [
  ['TypeScript', { srgbToLinear, linearToSrgb }],
  ['the kernel', kernel],
];

describe.each(builds)('sRGB transfer functions, %s', (_, space) => {
  it('decodes known values: 0.5 → 0.2140411…, 128/255 → 0.2158605…, 0 → 0, 1 → 1', () => {
    expect(space.srgbToLinear(0.5)).toBeCloseTo(0.21404114048223255, 14);
    expect(space.srgbToLinear(128 / 255)).toBeCloseTo(0.21586050011389926, 14);
    expect(space.srgbToLinear(0)).toBe(0);
    expect(space.srgbToLinear(1)).toBeCloseTo(1, 15);
  });

  it('encodes known values: 0.18 (middle grey) → 0.4613561…, 0.5 → 0.7353569…, 0 → 0, 1 → 1', () => {
    expect(space.linearToSrgb(0.18)).toBeCloseTo(0.46135612950044164, 14);
    expect(space.linearToSrgb(0.5)).toBeCloseTo(0.7353569830524495, 14);
    expect(space.linearToSrgb(0)).toBe(0);
    expect(space.linearToSrgb(1)).toBeCloseTo(1, 15);
  });

  it('is the straight segment c/12.92 below the knee 0.04045, and continuous at it as far as the rounded constants allow', () => {
    expect(space.srgbToLinear(0.02)).toBe(0.02 / 12.92);
    expect(space.linearToSrgb(0.001)).toBe(0.001 * 12.92);
    // The standard's constants are rounded: its two pieces meet within 2.4e-9 (decoding) and 2.9e-8 (encoding).
    const decodeStep = space.srgbToLinear(0.04045 + 1e-12) - space.srgbToLinear(0.04045);
    expect(decodeStep).toBeGreaterThan(0);
    expect(decodeStep).toBeLessThan(2.4e-9);
    const encodeStep = space.linearToSrgb(0.0031308 + 1e-12) - space.linearToSrgb(0.0031308);
    expect(Math.abs(encodeStep)).toBeLessThan(2.9e-8);
  });

  it('rises strictly over every 8-bit level, and every level survives a round trip', () => {
    let previous = -1;
    for (let level = 0; level <= 255; level++) {
      const linear = space.srgbToLinear(level / 255);
      expect(linear).toBeGreaterThan(previous);
      previous = linear;
      expect(Math.round(255 * space.linearToSrgb(linear))).toBe(level);
      expect(space.linearToSrgb(linear)).toBeCloseTo(level / 255, 12);
    }
    for (const linear of [0, 0.001, 0.0031308, 0.01, 0.18, 0.5, 0.9, 1]) {
      expect(space.srgbToLinear(space.linearToSrgb(linear))).toBeCloseTo(linear, 12);
    }
  });
});

describe('the kernel and TypeScript', () => {
  it('agree to a few ulps over [0, 1]', () => {
    for (let i = 0; i <= 1000; i++) {
      const x = i / 1000;
      expect(Math.abs(kernel.srgbToLinear(x) - srgbToLinear(x))).toBeLessThanOrEqual(4 * Number.EPSILON);
      expect(Math.abs(kernel.linearToSrgb(x) - linearToSrgb(x))).toBeLessThanOrEqual(4 * Number.EPSILON);
    }
  });
});

describe('the kernel\'s static data', () => {
  it.each(TRACE_ENGINES)('(the tables of its Math.pow) ends below where scenes start, SCENE_AT, in the %s build', (engine) => {
    const instance = new KernelInstance(buildClean('item {\n type sphere\n}\n').packed, 0, engine);
    const end = instance.kernel.staticDataEnd();
    expect(end).toBeGreaterThan(1024);
    expect(end).toBeLessThanOrEqual(SCENE_AT);
  });
});
