/**
 * Which block a position of `.rt` text is inside, found the way a reader would: scanning back
 * for the nearest brace. Blocks do not nest, and a block that lost its `}` ends where the next
 * block starts (as the parser reads it), so the nearest brace decides: a `{` names the block, a
 * `}` means none. The scan reads lines of the editor's document, never the whole text, so it
 * costs the lines of one block however long the scene. Comments (from `#` to the end of a line)
 * are skipped. Used by completion and hover docs, which need an answer for half-typed text too.
 */

import type { Text } from '@codemirror/state';
import { blockSpec, type BlockName } from '../scene-lang/index.ts';

/** The block at `pos`: a known block's name, `'unknown'` inside an unknown block, or null outside any. */
export type EnclosingBlock = BlockName | 'unknown' | null;

export function enclosingBlock(doc: Text, pos: number): EnclosingBlock {
  let line = doc.lineAt(pos);
  let end = pos - line.from;
  // Whether a `{` has been met and its block name is still to be read (it may sit on an earlier line).
  let braceOpen = false;
  for (;;) {
    let text = line.text.slice(0, end);
    const hash = text.indexOf('#');
    if (hash >= 0) text = text.slice(0, hash);
    for (let i = text.length - 1; i >= 0; i--) {
      const ch = text[i];
      if (braceOpen) {
        if (ch === ' ' || ch === '\t' || ch === '\r') continue;
        // The word just before the brace names the block.
        let start = i;
        while (start > 0 && !/[\s{}]/.test(text[start - 1])) start--;
        const word = text.slice(start, i + 1);
        return blockSpec(word) ? (word as BlockName) : 'unknown';
      }
      if (ch === '}') return null;
      if (ch === '{') braceOpen = true;
    }
    if (line.number === 1) break;
    line = doc.line(line.number - 1);
    end = line.length;
  }
  return braceOpen ? 'unknown' : null;
}
