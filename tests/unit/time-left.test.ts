import { describe, expect, it } from 'vitest';
import { TimeLeft, passName } from '../../src/app/time-left.ts';

describe('the time a render has left', () => {
  it('says nothing until the rate is measured over enough samples and time', () => {
    const left = new TimeLeft();
    expect(left.estimate(0, 1_000_000, 100)).toBeNull();
    // The first painted samples start the measurement; the 0.1 s of preparing before them does not count.
    expect(left.estimate(1_000, 1_000_000, 110)).toBeNull();
    expect(left.estimate(30_000, 1_000_000, 200)).toBeNull(); // 3% done but only 90 ms measured
    expect(left.estimate(5_000, 1_000_000, 600)).toBeNull(); // 0.5 s measured but 0.4% done
  });

  it('extrapolates the measured rate over the samples still to trace', () => {
    const left = new TimeLeft();
    left.estimate(1_000, 1_000_000, 1000);
    // 99,000 samples in 400 ms: 901,000 left take 400 · 901,000 / 99,000 ms.
    expect(left.estimate(100_000, 1_000_000, 1400)).toBeCloseTo((400 * 900_000) / 99_000, 6);
  });

  it('is not thrown off by a slow start: a render of 0.8 s, 0.1 s of it preparing', () => {
    // The case the old estimate got wrong: elapsed time since the click, including preparation,
    // over the share done, said 5 s left at 0.1 s. Samples arrive at a steady rate from 0.1 s.
    const left = new TimeLeft();
    const total = 1_000_000;
    const rate = total / 700; // samples per ms, from 100 ms to 800 ms
    const estimates: (number | null)[] = [];
    for (let now = 110; now <= 790; now += 20) estimates.push(left.estimate(Math.round((now - 100) * rate), total, now));
    const shown = estimates.map((ms, i) => [ms, 800 - (110 + i * 20)] as const).filter(([ms]) => ms !== null);
    expect(shown.length).toBeGreaterThan(10);
    for (const [ms, actual] of shown) expect(Math.abs(ms! - actual)).toBeLessThan(25);
  });
});

describe('pass names', () => {
  it('names a pass by its squares, and the last by its pixels', () => {
    expect(passName(32)).toBe('32×32 squares');
    expect(passName(2)).toBe('2×2 squares');
    expect(passName(1)).toBe('single pixels');
  });

  it('names the adaptive refine pass by what it does', () => {
    expect(passName('refine')).toBe('refining edges');
  });
});
