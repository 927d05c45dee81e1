/** The gestures' parse of the editor's text: kept per document, brought up to date incrementally, equal to a fresh parse. */

import { EditorState } from '@codemirror/state';
import { describe, expect, it } from 'vitest';
import { DocumentParses } from '../../src/app/document-parse.ts';
import { parse } from '../../src/scene-lang/index.ts';

const SCENE = 'eye {\n coords -100 0 0\n rot 0 0 0\n}\nitem {\n type sphere\n radius 20\n}\nitem {\n type sphere\n coords 0 50 0\n radius 10\n}\n';

/** The blocks of a parse as plain data (name, span, entries' keys and numbers). */
const shape = (ast: ReturnType<typeof parse>['ast']) =>
  ast.blocks.map((block) => ({ name: block.name, from: block.nameSpan.from, entries: block.entries.map((entry) => [entry.key, entry.numbers.join(' ')]) }));

describe('DocumentParses', () => {
  it('parses a document once, and after edits reads again only what changed, to the same result as a fresh parse', () => {
    const parses = new DocumentParses();
    let state = EditorState.create({ doc: SCENE });
    const first = parses.of(state.doc);
    expect(parses.of(state.doc)).toBe(first);
    const untouched = first.ast.blocks[2];
    // Two edits in the eye block, as a gesture's commit writes them.
    for (const [from, to, insert] of [[14, 18, '-80'], [27, 28, '12.5']] as const) {
      const transaction = state.update({ changes: { from, to, insert } });
      parses.follow(transaction);
      state = transaction.state;
    }
    const edited = parses.of(state.doc);
    expect(shape(edited.ast)).toEqual(shape(parse(state.doc.toString()).ast));
    expect(edited.ast.blocks[0].entries[0].numbers).toEqual([-80, 0, 0]);
    expect(edited.ast.blocks[0].entries[1].numbers).toEqual([12.5, 0, 0]);
    // The block the edits did not touch is the same object (the incremental reparse kept it).
    expect(edited.ast.blocks[2]).toBe(untouched);
  });

  it('parses a document it did not follow afresh', () => {
    const parses = new DocumentParses();
    parses.of(EditorState.create({ doc: SCENE }).doc);
    const other = EditorState.create({ doc: 'item {\n type sphere\n}\n' }).doc;
    expect(shape(parses.of(other).ast)).toEqual(shape(parse(other.toString()).ast));
  });
});
