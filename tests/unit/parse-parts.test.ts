/**
 * A big scene's first parse in two parts (`parse-parts.ts`): this thread reads up to a cut while
 * another reads from it, and the joined parse equals `parse(text)` in every block, entry and
 * diagnostic, wherever the cut falls (at any line start, in a block or between blocks), and when
 * the other thread's part never comes. Checked with fast-check (fixed seed) on generated scenes,
 * well-formed and not, and on the sphere series.
 */

import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { SceneDocument, parse } from '../../src/scene-lang/index.ts';
import { PARSE_IN_PARTS_FROM, joinParts, partBuffers, partCut, readHead, readPart, type ParsedPart } from '../../src/scene-lang/parse-parts.ts';
import { sphereSeriesScene } from '../../bench/sphere-series.ts';
import { sceneText, snapshot } from '../support/parse-snapshot.ts';

/** The part as the other thread's message delivers it: a structured clone, its buffers moved. */
const posted = (part: ParsedPart): ParsedPart => structuredClone(part, { transfer: partBuffers(part) });

/** Every line start of `text` after its first character, and its end. */
function lineStarts(text: string): number[] {
  const starts = [];
  for (let at = text.indexOf('\n'); at >= 0; at = text.indexOf('\n', at + 1)) starts.push(at + 1);
  return starts;
}

const joined = (text: string, cut: number, part: ParsedPart | null = posted(readPart(text, cut))) => joinParts(text, readHead(text, cut), part);

describe('parse in two parts', () => {
  it('equals the whole parse for a cut at every line start of generated scenes', () => {
    fc.assert(
      fc.property(sceneText, (text) => {
        const whole = snapshot(parse(text));
        for (const cut of lineStarts(text)) expect(snapshot(joined(text, cut))).toEqual(whole);
      }),
      { seed: 20261221, numRuns: 300 },
    );
  });

  it('equals the whole parse when the other part never comes (this thread reads on)', () => {
    fc.assert(
      fc.property(sceneText, (text) => {
        const whole = snapshot(parse(text));
        for (const cut of lineStarts(text)) expect(snapshot(joined(text, cut, null))).toEqual(whole);
      }),
      { seed: 20261222, numRuns: 100 },
    );
  });

  it('agrees again after a cut inside a block, and keeps none of the part when a block never closes', () => {
    const text = 'item {\n  type sphere\n  radius 2\n}\nitem {\n  type plane\n}\n';
    const inBlock = text.indexOf('  radius');
    expect(snapshot(joined(text, inBlock))).toEqual(snapshot(parse(text)));
    const unclosed = 'item {\n  type sphere\n  radius 2\nitem {\n  type plane\n}\n';
    expect(snapshot(joined(unclosed, unclosed.indexOf('item {', 1)))).toEqual(snapshot(parse(unclosed)));
  });

  it('cuts big texts after a block in their second half, and the sphere series joins to its whole parse', () => {
    expect(partCut(sphereSeriesScene(1000))).toBe(-1);
    expect(partCut(sphereSeriesScene(20_000))).toBeGreaterThan(PARSE_IN_PARTS_FROM / 2);
    // (A smaller scene, cut as a big one would be, keeps the comparison quick.)
    const text = sphereSeriesScene(2000);
    const cut = partCut(text, 0);
    expect(cut).toBeGreaterThan(text.length / 2);
    expect(text.slice(cut - 2, cut)).toBe('}\n');
    const result = joined(text, cut);
    expect(result.ast.blocks.length).toBe(2004);
    expect(snapshot(result)).toEqual(snapshot(parse(text)));
  });

  it('is the parse a SceneDocument edits on from, as it would a whole parse', () => {
    const text = sphereSeriesScene(2000);
    const document = new SceneDocument(text, 'series.rt');
    document.adoptParse(joined(text, partCut(text, 0)));
    expect(() => document.adoptParse(parse(`${text} `))).toThrow(/another text/);
    const at = text.indexOf('radius') + 'radius '.length;
    document.edit([{ from: at, to: at, insert: '1' }]);
    expect(snapshot(document.parse())).toEqual(snapshot(parse(document.text)));
  });
});
