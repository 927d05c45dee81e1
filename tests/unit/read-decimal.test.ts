/**
 * The parser's number reader takes a fast path for most numbers; it must read every decimal
 * exactly as `Number()` does, bit for bit (−0 included), and reject what is not a decimal.
 */

import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { readDecimal } from '../../src/scene-lang/read-number.ts';

const SEED = 20261214;

const read = (text: string) => readDecimal(`  ${text} `, 2, 2 + text.length);

const digits = (maxLength: number) => fc.string({ unit: fc.constantFrom(...'0123456789'), maxLength });

/** Decimals in the grammar `[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?`, short and long, near the fast path's edges. */
const decimal = fc
  .tuple(
    fc.constantFrom('', '+', '-'),
    digits(25),
    fc.boolean(),
    digits(25),
    fc.option(fc.tuple(fc.constantFrom('e', 'E'), fc.constantFrom('', '+', '-'), fc.oneof(digits(3), fc.integer({ min: 0, max: 400 }).map(String)))),
  )
  .filter(([, whole, point, fraction]) => whole.length + (point ? fraction.length : 0) > 0)
  .map(([sign, whole, point, fraction, exponent]) => `${sign}${whole}${point ? `.${fraction}` : ''}${exponent ? exponent.join('') : ''}`)
  .filter((text) => !/[eE][+-]?$/.test(text));

describe('readDecimal', () => {
  it('reads edge cases exactly as Number() does', () => {
    const cases = [
      '0', '-0', '+0', '-0.0', '-0e5', '0e400', '+5', '.5', '5.', '-.5e-3', '1e22', '1e23', '1e-22', '1e-23', '0.1', '0.2',
      '0.30000000000000004', '9007199254740991', '9007199254740992', '9007199254740993', '900719925474099.3',
      '123456789012345678901234567890', '4.9e-324', '5e-324', '2e-324', '1e-400', '1.7976931348623157e308',
      '1.7976931348623159e308', '1e309', '-1e309', '2.2250738585072014e-308', '00000001', '0000.00001000', '1E5',
      '1e+5', '12.5e-1', '3.141592653589793238462643383279', '255', '-420', '17.143', '1e0000000000000000000005',
      '0.000000000000000000000000000001e30', '100000000000000000000000', '8.5e-23',
    ];
    for (const text of cases) expect([text, read(text)]).toEqual([text, Number(text)]);
    for (const text of cases) expect(Object.is(read(text), Number(text))).toBe(true);
  });

  it('rejects what is not a decimal number', () => {
    for (const text of ['+', '-', '.', '+.', 'e5', '.e5', '1e', '1e+', '1E-', '1..2', '--1', '1-', '0x10', 'Infinity', '1_0', '1e5.5', '١']) {
      expect([text, read(text)]).toEqual([text, NaN]);
    }
  });

  it('reads any decimal bit for bit as Number() does', () => {
    fc.assert(
      fc.property(decimal, (text) => Object.is(read(text), Number(text))),
      { seed: SEED, numRuns: 20000 },
    );
  });

  it('reads doubles printed by String() back to themselves', () => {
    fc.assert(
      fc.property(fc.double({ noNaN: true, noDefaultInfinity: true }), (value) => {
        const text = Object.is(value, -0) ? '-0' : String(value);
        return Object.is(read(text), Number(text));
      }),
      { seed: SEED, numRuns: 20000 },
    );
  });
});
