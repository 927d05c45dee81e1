/**
 * The incremental parse: after an edit, only the segments the edit touched are read again (see
 * `parse.ts` for segments); the others are kept, the same objects.
 */

import { MAX_SCENE_LENGTH } from './keys.ts';
import { SegmentReader, parse } from './parse.ts';
import { SceneParse, type ParseResult } from './scene-parse.ts';

/**
 * Where one text differs from an earlier one: text[from, to) replaced old text[from, oldTo); what
 * comes before `from` and after is the same in both.
 */
export interface ChangedRange {
  readonly from: number;
  readonly to: number;
  readonly oldTo: number;
}

/** Blocks passed to `splice` as arguments at most (more would overflow the stack). */
const MAX_SPLICED_BLOCKS = 4096;

/**
 * The parse of `text`, derived from `previous`, the parse of the text before `changed`: segments
 * wholly before the change and those after it from the first clean line start where the new text
 * runs on as the old did are kept (the same objects, those after moved), the rest is read again.
 * The result equals `parse(text)` in every block, entry and diagnostic. `previous` must be a
 * result of `parse` or `reparse` of the old text; the blocks it shares with the new parse move
 * with the new text, so `previous` is spent.
 */
export function reparse(previous: ParseResult, text: string, changed: ChangedRange): ParseResult {
  if (!(previous instanceof SceneParse) || previous.spent || previous.textProblem !== null || text.length > MAX_SCENE_LENGTH) return parse(text);
  const segments = previous.segments;
  const { starts, lengths, blockCounts, endsAtLineStart } = segments;
  const shift = text.length - previous.text.length;
  // Kept before: segments ending at a clean line start no later than the change.
  let before = 0;
  let blocksBefore = 0;
  while (before < segments.count && endsAtLineStart[before] === 1 && starts[before] + lengths[before] <= changed.from) {
    blocksBefore += blockCounts[before];
    before++;
  }
  const restart = before < segments.count ? starts[before] : before > 0 ? starts[before - 1] + lengths[before - 1] : 0;
  // Kept after: the old segments from the first one that starts, moved, at a clean line start at or after the change.
  let after = before;
  const stopAt = (offset: number) => {
    if (offset < changed.to) return false;
    const oldOffset = offset - shift;
    while (after < segments.count && starts[after] < oldOffset) after++;
    return after < segments.count && starts[after] === oldOffset;
  };
  const reader = new SegmentReader(text, restart, 64);
  const keptAfter = reader.read(stopAt) ? after : segments.count;
  let blocksThrough = blocksBefore;
  for (let i = before; i < keptAfter; i++) blocksThrough += blockCounts[i];

  // The previous parse's block list and segment table become the new parse's, changed in place:
  // copying them would cost more than the reading for a large scene.
  previous.spent = true;
  segments.replaceRows(before, keptAfter, reader.segments, shift);
  const blocks = previous.blocks;
  for (let i = blocksThrough; i < blocks.length; i++) blocks[i].from += shift;
  if (reader.blocks.length <= MAX_SPLICED_BLOCKS) {
    blocks.splice(blocksBefore, blocksThrough - blocksBefore, ...reader.blocks);
  } else {
    const tail = blocks.splice(blocksThrough);
    blocks.length = blocksBefore;
    for (const block of reader.blocks) blocks.push(block);
    for (const block of tail) blocks.push(block);
  }
  const table = segments;
  return new SceneParse(text, table, blocks, null);
}
