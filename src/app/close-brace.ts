/**
 * A typed `}` steps over the block's closing brace when only white space lies between them, as
 * CodeMirror's `closeBrackets` does for a brace right after the cursor. Its own step-over stops
 * working once Enter has put the auto-inserted `}` on a line of its own (it forgets brackets when
 * the cursor leaves their line), and then typing `item`, `{`, Enter, the keys and `}` left two
 * braces. Blocks of `.rt` do not nest, so inside a block a `}` that already closes it is the one
 * the user means: the cursor moves past it, and a line left holding only white space goes.
 */

import { EditorSelection, Prec, type Extension } from '@codemirror/state';
import { EditorView } from '@codemirror/view';
import { enclosingBlock } from './enclosing-block.ts';

/** How far after the cursor the closing brace is looked for: a few blank lines, never the whole text. */
const LOOK_AHEAD = 1000;

/** The offset of the `}` that only white space separates from `pos`, or −1. */
function closingBraceAfter(text: string, pos: number): number {
  for (let i = 0; i < text.length; i++) {
    const ch = text[i];
    if (ch === '}') return pos + i;
    if (ch !== ' ' && ch !== '\t' && ch !== '\n' && ch !== '\r') return -1;
  }
  return -1;
}

/** The extension: a typed `}` steps over the closing brace of the block the cursor is in. */
export const closeBraceStepsOver: Extension = Prec.high(
  EditorView.inputHandler.of((view, from, to, text) => {
    const state = view.state;
    if (text !== '}' || from !== to || state.selection.ranges.length !== 1 || state.readOnly) return false;
    const doc = state.doc;
    const close = closingBraceAfter(doc.sliceString(from, Math.min(doc.length, from + LOOK_AHEAD)), from);
    if (close < 0 || enclosingBlock(doc, from) === null) return false;
    const line = doc.lineAt(from);
    // The cursor alone on a blank line (the one Enter opened): that line goes with the step.
    const blank = line.number > 1 && line.to < close && line.text.trim() === '';
    const changes = blank ? { from: line.from - 1, to: line.to } : [];
    const removed = blank ? line.to - line.from + 1 : 0;
    view.dispatch({
      changes,
      selection: EditorSelection.cursor(close + 1 - removed),
      scrollIntoView: true,
      userEvent: 'input.type',
    });
    return true;
  }),
);
