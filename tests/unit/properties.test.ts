/**
 * Properties that hold for every input, checked with fast-check on generated texts and sizes
 * (fixed seed, so a failure reproduces; fast-check prints the shrunk counterexample).
 */

import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { KEYS, bufferSize, compile, parse, printScene, type KeySpec, type SceneAst } from '../../src/scene-lang/index.ts';
import { forEachSample, planTiles, sampleCount } from '../../src/tracer/index.ts';
import { checkCase, diagnosticRangeFault } from '../fuzz/pipeline.ts';

const SEED = 20261214;
const runs = (numRuns: number) => ({ seed: SEED, numRuns });

/** Any string at all: every UTF-16 code unit, lone surrogates included. */
const anyString = fc.string({ unit: 'binary', maxLength: 400 });

const BLOCK_OF_KEYS = new Map<string, KeySpec[]>();
for (const spec of KEYS) BLOCK_OF_KEYS.set(spec.block, [...(BLOCK_OF_KEYS.get(spec.block) ?? []), spec]);

/** A value the key table accepts for `spec`, edges of its bounds included. */
function validValue(spec: KeySpec): fc.Arbitrary<string> {
  const one = (): fc.Arbitrary<string> => {
    switch (spec.kind) {
      case 'choice':
        return fc.constantFrom(...spec.choices!);
      case 'colour':
        return fc.integer({ min: 0, max: 0xffffff }).map((n) => n.toString(16).padStart(6, '0'));
      case 'path':
        return fc.constantFrom('a.png', 'tex/b c.jpg', 'missing.png');
      case 'flag':
        return fc.constantFrom('0', '1');
      case 'integer': {
        const min = spec.min ?? -50;
        const max = spec.max ?? 50;
        return fc.integer({ min: Math.ceil(min), max: Math.min(max, Math.ceil(min) + 200) }).map(String);
      }
      default: {
        const min = spec.min ?? -1e4;
        const max = spec.max ?? 1e4;
        return fc.oneof(
          fc.double({ min, max, noNaN: true, noDefaultInfinity: true }).map((n) => (Object.is(n, -0) ? '-0' : String(n))),
          fc.constantFrom(String(min), String(max), '0', '90', '45', '180'),
        ).filter((text) => Number(text) >= min && Number(text) <= max);
      }
    }
  };
  return fc.array(one(), { minLength: spec.minValues, maxLength: spec.maxValues }).map((values) => values.join(' '));
}

/** Global sizes are kept small so the tracing property stays quick; bounds are tested in compile.test.ts. */
const SMALL: Record<string, fc.Arbitrary<string>> = {
  'global.width': fc.integer({ min: 1, max: 20 }).map(String),
  'global.height': fc.integer({ min: 1, max: 20 }).map(String),
  'global.highdef': fc.constantFrom('1', '2', '0.5', '1 2', '0.25 1', '3 0'),
  'global.max_reflect': fc.integer({ min: 0, max: 6 }).map(String),
  'item.pnoise_octave': fc.integer({ min: 0, max: 4 }).map(String),
};

const entryOf = (spec: KeySpec): fc.Arbitrary<string> =>
  (SMALL[`${spec.block}.${spec.key}`] ?? validValue(spec)).map((value) => `${spec.key} ${value}`);

/** A well-formed block of the language with valid entries, in any order, keys possibly repeated. */
const validBlock = fc.constantFrom(...BLOCK_OF_KEYS.keys()).chain((block) =>
  fc
    .array(fc.constantFrom(...BLOCK_OF_KEYS.get(block)!).chain(entryOf), { maxLength: 8 })
    .map((entries) => `${block} {\n${entries.map((e) => `  ${e}\n`).join('')}}\n`),
);

/** Noise between and inside lines: comments, CRLF, tabs, bad values, unknown keys, stray braces. */
const noise = fc.constantFrom('', '# a comment\n', '\r\n', '\t', '  bogus 1 2\n', '  radius 1O\n', '}\n', '{\n', 'item\n', '  color 12345G\n');

const sceneLike = fc
  .array(fc.tuple(validBlock, noise), { maxLength: 8 })
  .map((parts) => parts.map(([block, extra]) => block + extra).join(''));

/** A scene of valid blocks only: it compiles unless its meaning is wrong (an unpaired portal…). */
const validScene = fc.array(validBlock, { maxLength: 7 }).map((blocks) => blocks.join(''));

/** The blocks and valid entries of a syntax tree, without source positions. */
const meaning = (ast: SceneAst) =>
  ast.blocks.map((block) => ({
    name: block.name,
    entries: block.entries.filter((e) => e.valid && e.spec).map((e) => ({ key: e.key, numbers: e.numbers, text: e.text })),
  }));

describe('properties of the scene language', () => {
  it('the parser and compiler return on any string without throwing', () => {
    fc.assert(
      fc.property(fc.oneof(anyString, sceneLike), (text) => {
        const parsed = parse(text);
        compile(parsed.ast, text);
      }),
      runs(3000),
    );
  });

  it('every diagnostic lies within the text, 0 ≤ from ≤ to ≤ length, with the line and column of from', () => {
    let diagnostics = 0;
    fc.assert(
      fc.property(fc.oneof(anyString, sceneLike, sceneLike.map((t) => t.replace(/\n/g, '\r'))), (text) => {
        const parsed = parse(text);
        const all = [...parsed.diagnostics, ...compile(parsed.ast, text).diagnostics];
        diagnostics += all.length;
        for (const diagnostic of all) expect(diagnosticRangeFault(text, diagnostic)).toBeNull();
      }),
      runs(3000),
    );
    // The property is only worth something if the inputs produce diagnostics.
    expect(diagnostics).toBeGreaterThan(3000);
  });

  it('printing a parsed scene and parsing it again gives the same blocks, values and scene', () => {
    fc.assert(
      fc.property(sceneLike, (text) => {
        const first = parse(text);
        const printed = printScene(first.ast);
        const second = parse(printed);
        expect(meaning(second.ast)).toEqual(meaning(first.ast));
        expect(printScene(second.ast)).toBe(printed);
        const before = compile(first.ast, text).scene;
        const after = compile(second.ast, printed).scene;
        expect(after).toEqual(before);
      }),
      runs(2000),
    );
  });

  it('keeps -0, tiny and huge numbers through printing', () => {
    const text = `eye {\n  coords -0 1e-320 1.7976931348623157e308\n}\n`;
    expect(meaning(parse(printScene(parse(text).ast)).ast)[0].entries[0].numbers.map((n) => Object.is(n, -0) ? '-0' : String(n)))
      .toEqual(['-0', '1e-320', String(Number.MAX_VALUE)]);
  });
});

describe('properties of the tracer', () => {
  it('returns finite colours for every camera ray of any scene that compiles within the limits', () => {
    let traced = 0;
    fc.assert(
      fc.property(validScene, (text) => {
        const parsed = parse(text);
        if (compile(parsed.ast, text).scene) traced++;
        // checkCase traces the scene (at most 24×24 samples) and watches every camera ray's colour.
        expect(checkCase(text)).toBeNull();
      }),
      runs(800),
    );
    expect(traced).toBeGreaterThan(200);
  });

  it('the pass plan covers every sample exactly once for any width, height and highdef', () => {
    fc.assert(
      fc.property(
        fc.integer({ min: 1, max: 200 }),
        fc.integer({ min: 1, max: 200 }),
        fc.constantFrom(0.125, 0.25, 0.5, 1, 2, 3),
        (width, height, supersample) => {
          const buffer = bufferSize({ width, height, supersample, sampling: 'corner' });
          const seen = new Uint8Array(buffer.width * buffer.height);
          let outsideTile = 0;
          let miscounted = 0;
          for (const tile of planTiles(buffer.width, buffer.height)) {
            let visits = 0;
            forEachSample(tile, (x, y) => {
              visits++;
              if (x < tile.x0 || x >= tile.x1 || y < tile.y0 || y >= tile.y1) outsideTile++;
              seen[y * buffer.width + x]++;
            });
            if (visits !== sampleCount(tile)) miscounted++;
          }
          expect(outsideTile).toBe(0);
          expect(miscounted).toBe(0);
          expect(seen.every((count) => count === 1)).toBe(true);
        },
      ),
      runs(200),
    );
  });
});
