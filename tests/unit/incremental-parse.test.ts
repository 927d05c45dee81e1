/**
 * The parse a `SceneDocument` derives from the previous one after an edit equals a full parse of
 * the new text, and keeps the blocks the edit did not touch as the same objects. Checked with
 * fast-check (fixed seed) on generated scenes, well-formed and not, and generated change sets.
 */

import { readdirSync, readFileSync } from 'node:fs';
import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { MAX_SCENE_LENGTH, SceneDocument, parse, type Block, type TextChange } from '../../src/scene-lang/index.ts';
import { LINES, sceneText, snapshot } from '../support/parse-snapshot.ts';

const SEED = 20261214;
const runs = (numRuns: number) => ({ seed: SEED, numRuns });

/** Well-formed blocks only: every block closed on a line of its own. */
const wellFormedScene = fc
  .array(
    fc.tuple(
      fc.constantFrom('item', 'light', 'group', 'eye', 'global'),
      fc.array(fc.constantFrom('  type sphere', '  radius 3', '  coords 1 2 3', '  color FF00aa', '  id 2', '  width 64', '  rot 1 2 3'), {
        maxLength: 5,
      }),
    ),
    { minLength: 1, maxLength: 12 },
  )
  .map((blocks) => blocks.map(([name, lines]) => `${name} {\n${lines.map((line) => `${line}\n`).join('')}}\n`).join(''));

const INSERTS = ['', 'x', '1', ' ', '\n', '\r\n', '{', '}', '#', 'item {\n', 'radius 5\n', ' 2 3', '}\nlight {\n', '\n}\n', 'type plane', 'e5', '-'];

describe('SceneDocument parses incrementally', () => {
  it('gives the blocks, entries and diagnostics of a full parse after any edits of any scene', () => {
    fc.assert(
      fc.property(
        fc.oneof(sceneText, wellFormedScene),
        fc.array(fc.tuple(fc.boolean(), fc.integer({ min: 0, max: 2 ** 30 })), { minLength: 1, maxLength: 4 }),
        fc.integer({ min: 0, max: 2 ** 30 }),
        (text, rounds, seed) => {
          const document = new SceneDocument(text, 'scene.rt');
          document.parse();
          // Change sets are drawn against the text as it is when they apply.
          let random = seed;
          const next = (n: number) => ((random = (Math.imul(random, 1103515245) + 12345) >>> 0) >>> 8) % n;
          for (const [twoEdits] of rounds) {
            const sets: TextChange[][] = [];
            let length = document.text.length;
            for (let k = 0; k < (twoEdits ? 2 : 1); k++) {
              const set: TextChange[] = [];
              for (let c = 0, count = 1 + next(3); c < count; c++) {
                const from = next(length + 1);
                const to = Math.min(length, from + next(13));
                const insert = INSERTS[next(INSERTS.length)] + (next(3) === 0 ? LINES[next(LINES.length)] : '');
                set.push({ from, to, insert });
                length += insert.length - (to - from);
              }
              sets.push(set);
              document.edit(set);
            }
            const incremental = document.parse();
            expect(snapshot(incremental)).toEqual(snapshot(parse(document.text)));
          }
        },
      ),
      runs(1500),
    );
  });

  it('keeps every block but the edited one as the same object when one entry line changes', () => {
    fc.assert(
      fc.property(wellFormedScene, fc.nat(), fc.constantFrom('7', '0.5', 'abc', 'ff', '-1', 'type'), (text, pick, insert) => {
        const document = new SceneDocument(text, 'scene.rt');
        const before = [...document.parse().ast.blocks];
        // The value of some entry line: just after its last space.
        const valueLines = [...text.matchAll(/^ {2}\S+ (\S+)$/gm)];
        fc.pre(valueLines.length > 0);
        const line = valueLines[pick % valueLines.length];
        const from = line.index! + line[0].lastIndexOf(' ') + 1;
        const edited = before.findIndex((block) => block.span.from <= from && from < block.span.to);
        document.edit([{ from, to: from + line[1].length, insert }]);
        const after = document.parse().ast.blocks;
        expect(snapshot(document.parse())).toEqual(snapshot(parse(document.text)));
        expect(after.length).toBe(before.length);
        after.forEach((block, i) => (i === edited ? expect(block).not.toBe(before[i]) : expect(block).toBe(before[i])));
      }),
      runs(300),
    );
  });

  it('gives a full parse after edits of the project scenes, which keep the blocks before the edit', () => {
    const folder = new URL('../../scenes/', import.meta.url);
    const scenes = readdirSync(folder).filter((name) => name.endsWith('.rt')).map((name) => readFileSync(new URL(name, folder), 'utf8'));
    fc.assert(
      fc.property(fc.constantFrom(...scenes), fc.nat(), fc.nat({ max: 20 }), fc.constantFrom(...INSERTS), (text, at, removed, insert) => {
        const document = new SceneDocument(text, 'scene.rt');
        const before = [...document.parse().ast.blocks];
        const from = at % (text.length + 1);
        const to = Math.min(text.length, from + removed);
        document.edit([{ from, to, insert }]);
        const after = document.parse();
        expect(snapshot(after)).toEqual(snapshot(parse(document.text)));
        // A block that ends on a line before the edit, with only closed blocks and blank or comment lines after it, is kept.
        const lineStart = text.lastIndexOf('\n', from - 1) + 1;
        const kept = (block: Block) => block.span.to < lineStart && /^[^{}]*$/.test(text.slice(block.span.to, lineStart).replace(/#.*$/gm, ''));
        const lastBlockBefore = before.filter(kept).pop();
        if (lastBlockBefore && !/\S/.test(text.slice(lastBlockBefore.span.to, lineStart).replace(/#.*$/gm, ''))) {
          for (const block of before.filter(kept)) expect(after.ast.blocks).toContain(block);
        }
      }),
      runs(300),
    );
  });

  it('moves the line numbers of its messages with lines added or removed above them', () => {
    const text = 'item {\n  type sphere\n  radius 1\n}\nitem {\n  type sphere\n  radius 2\n  radius 3\n}\neye {\n  coords 1 2 3\nlight {\n}\n';
    const document = new SceneDocument(text, 'scene.rt');
    expect(document.parse().diagnostics.map((d) => d.message)).toEqual([
      'block "eye" is not closed before the next block at line 12; add "}"',
      'radius is given again on line 8; the last one counts',
    ]);
    document.edit([{ from: 0, to: 0, insert: '\n\n# two more lines\n' }]);
    expect(document.parse().diagnostics.map((d) => d.message)).toEqual([
      'block "eye" is not closed before the next block at line 15; add "}"',
      'radius is given again on line 11; the last one counts',
    ]);
    expect(snapshot(document.parse())).toEqual(snapshot(parse(document.text)));
  });

  it('reads nothing of a text over the size limit, and everything again once it is back under it', () => {
    const text = 'item {\n  type sphere\n}\n';
    const document = new SceneDocument(text, 'scene.rt');
    document.parse();
    const padding = ' '.repeat(MAX_SCENE_LENGTH);
    document.edit([{ from: text.length, to: text.length, insert: padding }]);
    expect(snapshot(document.parse())).toEqual(snapshot(parse(document.text)));
    expect(document.parse().ast.blocks).toEqual([]);
    document.edit([{ from: text.length, to: document.text.length, insert: 'light {\n}\n' }]);
    expect(snapshot(document.parse())).toEqual(snapshot(parse(document.text)));
    expect(document.parse().ast.blocks.map((b) => b.name)).toEqual(['item', 'light']);
  });

  it('derives a parse from the last one read however many edits came between, and from none before the first', () => {
    const document = new SceneDocument('item {\n  type sphere\n}\n', 'scene.rt');
    document.edit([{ from: 0, to: 0, insert: 'light {\n}\n' }]);
    expect(snapshot(document.parse())).toEqual(snapshot(parse(document.text)));
    const [light, item] = document.parse().ast.blocks;
    document.edit([{ from: document.text.length, to: document.text.length, insert: 'eye {\n' }]);
    document.edit([{ from: document.text.length, to: document.text.length, insert: '  rot 1 2 3\n}\n' }]);
    const blocks = document.parse().ast.blocks;
    expect(snapshot(document.parse())).toEqual(snapshot(parse(document.text)));
    expect(blocks[0]).toBe(light);
    expect(blocks[1]).toBe(item);
    expect(blocks[2].name).toBe('eye');
  });

  it('says so when the diagnostics of a parse are first asked for after a newer parse took its blocks', () => {
    const document = new SceneDocument('item {\n  type cube\n}\nlight {\n}\n', 'scene.rt');
    const first = document.parse();
    document.edit([{ from: 0, to: 0, insert: '\n' }]);
    document.parse();
    expect(() => first.diagnostics).toThrow(/newer parse/);
  });
});
