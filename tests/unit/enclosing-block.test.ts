/** Which block a position is inside, as completion and hover ask it of the editor's document. */

import { Text } from '@codemirror/state';
import { describe, expect, it, vi } from 'vitest';
import { enclosingBlock } from '../../src/app/enclosing-block.ts';

/** The document of `text` with `|` marking the position asked about. */
function at(text: string): [Text, number] {
  const pos = text.indexOf('|');
  return [Text.of(text.replace('|', '').split('\n')), pos];
}

describe('enclosingBlock', () => {
  it('names the block whose brace is the nearest before the position, its name on the same or an earlier line', () => {
    expect(enclosingBlock(...at('item {\n type sphere\n |\n}\n'))).toBe('item');
    expect(enclosingBlock(...at('light\n{\n  |'))).toBe('light');
  });

  it('is null after a closing brace, and outside every block', () => {
    expect(enclosingBlock(...at('item {\n type sphere\n}\n|'))).toBeNull();
    expect(enclosingBlock(...at('item { radius 1 } |'))).toBeNull();
    expect(enclosingBlock(...at('# only a comment {\n|'))).toBeNull();
  });

  it('reads a block that lost its brace as ended where the next one starts, as the parser does', () => {
    expect(enclosingBlock(...at('item {\n type sphere\nlight {\n coords 0 0 0\n}\n|'))).toBeNull();
    expect(enclosingBlock(...at('item {\n type sphere\nlight {\n |'))).toBe('light');
  });

  it('says unknown inside a block the language does not have', () => {
    expect(enclosingBlock(...at('wobble {\n |'))).toBe('unknown');
  });

  it('reads only the lines back to the nearest brace, however long the document', () => {
    const long = Text.of([...Array.from({ length: 200_000 }, () => 'item {\n radius 1\n}').join('\n').split('\n'), 'eye {', ' ']);
    const lineAt = vi.spyOn(long, 'line');
    expect(enclosingBlock(long, long.length)).toBe('eye');
    expect(lineAt.mock.calls.length).toBeLessThan(3);
  });
});
