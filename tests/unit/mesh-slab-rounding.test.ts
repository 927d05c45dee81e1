/**
 * The mesh walk's roundings of a ray's origin (and of its reach) to f32, `f32Below` and
 * `f32Above` of the kernel's meshes.ts, through `KernelChecks` in every build: the f32 slab test
 * only culls safely when each is a bound on its side of x, and it culls well only when the bound
 * is close (a few units in the last place).
 */

import { describe, expect, it } from 'vitest';
import { KernelChecks } from '../../src/tracer/kernel/checks.ts';
import { TRACE_ENGINES } from '../../src/tracer/kernel/engine.ts';
import { buildClean } from '../support/scenes.ts';

const F32_LARGEST = 3.4028234663852886e38;
const F32_LEAST = 2 ** -149;

/** Finite numbers across f32's range and past it: zeros, subnormals, the normal range's ends, f32 values and their neighbours, and pseudo-random ones of every exponent. */
function samples(): number[] {
  const values = [0, -0, F32_LEAST, -F32_LEAST, 2 ** -150, 1e-40, -1e-40, 2 ** -126, F32_LARGEST, -F32_LARGEST, 3.4028235e38, 3.5e38, -3.5e38, 1e300, -1e300, 1, -1, 0.1, -0.1, 330, -330.25];
  let seed = 12345;
  const next = () => (seed = (Math.imul(seed, 1103515245) + 12345) >>> 0) / 2 ** 32;
  for (let k = 0; k < 3000; k++) {
    const x = (next() * 2 - 1) * 2 ** Math.floor(next() * 290 - 150);
    const f = Math.fround(x);
    values.push(x);
    if (Number.isFinite(f)) values.push(f, f * (1 + 2 ** -40), f * (1 - 2 ** -40));
  }
  return values;
}

describe.each(TRACE_ENGINES)('the mesh walk\'s f32 bounds of a ray\'s origin, %s build', (engine) => {
  const kernel = new KernelChecks(buildClean('item {\n type sphere\n}\n').packed, engine);
  const values = samples();

  it('gives f32 values at most and at least x, a few units from it', () => {
    const misses: string[] = [];
    for (const x of values) {
      const below = kernel.slabBoundBelow(x);
      const above = kernel.slabBoundAbove(x);
      if (Math.fround(below) !== below || Math.fround(above) !== above) misses.push(`${x}: not f32 (${below}, ${above})`);
      if (!(below <= x) || !(above >= x)) misses.push(`${x}: not a bound (${below}, ${above})`);
      // Within four units of 2⁻²³·|x| and a subnormal step, where x is in f32's range.
      const slack = Math.abs(x) * 2 ** -21 + 2 * F32_LEAST;
      if (Math.abs(x) < 3e38 && (x - below > slack || above - x > slack)) misses.push(`${x}: loose (${below}, ${above})`);
    }
    expect(misses.slice(0, 5)).toEqual([]);
  });

  it('keeps an unbounded reach unbounded', () => {
    expect(kernel.slabBoundAbove(Infinity)).toBe(Infinity);
  });
});
