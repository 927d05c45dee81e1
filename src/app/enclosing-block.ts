/**
 * Which block a position of `.rt` text is inside, found the way a reader would: scanning back
 * for the last `name {` that has not been closed. Comments (from `#` to the end of a line) are
 * skipped. Used by completion and hover docs, which need an answer for half-typed text too.
 */

import { blockSpec, type BlockName } from '../scene-lang/index.ts';

/** The block at `pos`: a known block's name, `'unknown'` inside an unknown block, or null outside any. */
export type EnclosingBlock = BlockName | 'unknown' | null;

export function enclosingBlock(text: string, pos: number): EnclosingBlock {
  let depth = 0;
  let lineEnd = pos;
  // Whether a `{` has been met and its block name is still to be read (it may sit on an earlier line).
  let braceOpen = false;
  while (lineEnd >= 0) {
    const lineStart = text.lastIndexOf('\n', lineEnd - 1) + 1;
    let line = text.slice(lineStart, lineEnd);
    const hash = line.indexOf('#');
    if (hash >= 0) line = line.slice(0, hash);
    for (let i = line.length - 1; i >= 0; i--) {
      const ch = line[i];
      if (braceOpen) {
        if (ch === ' ' || ch === '\t' || ch === '\r') continue;
        // The word just before the brace names the block.
        let start = i;
        while (start > 0 && !/[\s{}]/.test(line[start - 1])) start--;
        const word = line.slice(start, i + 1);
        return blockSpec(word) ? (word as BlockName) : 'unknown';
      }
      if (ch === '}') depth++;
      else if (ch === '{') {
        if (depth === 0) braceOpen = true;
        else depth--;
      }
    }
    if (lineStart === 0) break;
    lineEnd = lineStart - 1;
  }
  return braceOpen ? 'unknown' : null;
}
