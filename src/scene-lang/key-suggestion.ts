/**
 * "Did you mean …?" for an unknown key: the key of the same block nearest to what was written, by
 * edit distance (insertions, deletions, substitutions and swaps of two neighbours each count one),
 * when it is near enough to be a slip of the keyboard rather than another word. Only the block's
 * own keys are candidates: `radis` in an item suggests `radius`, never a key of another block.
 */

import { keysOf, type BlockName } from './keys.ts';

/**
 * The edit distance of `a` and `b` (optimal string alignment: the Levenshtein distance with a swap
 * of two neighbouring characters as one edit), or `limit + 1` once it is known to exceed `limit`.
 */
export function editDistance(a: string, b: string, limit = Infinity): number {
  if (Math.abs(a.length - b.length) > limit) return limit + 1;
  // Three rows of the dynamic-programming table: the one two back is needed for swaps.
  let before = new Array<number>(b.length + 1).fill(0);
  let previous = Array.from({ length: b.length + 1 }, (_, j) => j);
  let row = new Array<number>(b.length + 1).fill(0);
  for (let i = 1; i <= a.length; i++) {
    row[0] = i;
    let rowBest = i;
    for (let j = 1; j <= b.length; j++) {
      const substitution = a[i - 1] === b[j - 1] ? 0 : 1;
      let cost = Math.min(previous[j] + 1, row[j - 1] + 1, previous[j - 1] + substitution);
      if (i > 1 && j > 1 && a[i - 1] === b[j - 2] && a[i - 2] === b[j - 1]) cost = Math.min(cost, before[j - 2] + 1);
      row[j] = cost;
      rowBest = Math.min(rowBest, cost);
    }
    if (rowBest > limit) return limit + 1;
    [before, previous, row] = [previous, row, before];
  }
  return previous[b.length];
}

/** The most edits a word of `length` characters may be from a key and still be taken for a slip. */
const slipLimit = (length: number) => (length <= 4 ? 1 : 2);

/**
 * The key of `block` that `word` is most likely a misspelling of, or null when none is near
 * enough or two are equally near (a guess between two would mislead as often as help).
 */
export function nearestKey(block: BlockName, word: string): string | null {
  const limit = slipLimit(word.length);
  let best: string | null = null;
  let bestDistance = limit + 1;
  let tied = false;
  for (const spec of keysOf(block)) {
    const distance = editDistance(word, spec.key, limit);
    // A key no longer than the slip itself (`id` for `xy`) is not a guess worth making.
    if (distance > limit || distance >= spec.key.length) continue;
    if (distance < bestDistance) {
      best = spec.key;
      bestDistance = distance;
      tied = false;
    } else if (distance === bestDistance) {
      tied = true;
    }
  }
  return tied ? null : best;
}
