/**
 * The parse of the editor's text on the page's thread, for the gestures (which read the `eye`
 * and item blocks at a gesture's start). Parsing a large scene whole is a long task (the
 * 100 000-sphere scene: hundreds of ms), so the parse is kept per document (CodeMirror's `Text`
 * identity) and, as the editor changes, brought up to date with the incremental `reparse`, which
 * reads again only the blocks the edits touched. It is made only when first asked for.
 */

import type { ChangeSet, EditorState, Text } from '@codemirror/state';
import { EditorView } from '@codemirror/view';
import { parse, type ParseResult } from '../scene-lang/index.ts';
import { reparse, type ChangedRange } from '../scene-lang/reparse.ts';

export class DocumentParses {
  /** The document `parsed` is of. */
  private doc: Text | null = null;
  private parsed: ParseResult | null = null;
  /** The editor's changes since `doc`, and the document they lead to. */
  private pending: ChangeSet | null = null;
  private latest: Text | null = null;

  /** The extension that follows the editor's edits (add it to the editor). */
  readonly extension = EditorView.updateListener.of((update) => this.follow(update));

  /** Follows one change of the editor's document (a view update or a transaction). */
  follow(update: { readonly docChanged: boolean; readonly startState: EditorState; readonly state: EditorState; readonly changes: ChangeSet }): void {
    if (!update.docChanged || this.parsed === null || update.startState.doc !== (this.latest ?? this.doc)) return;
    this.pending = this.pending ? this.pending.compose(update.changes) : update.changes;
    this.latest = update.state.doc;
  }

  /** The parse of `doc`; its result is current until the next call for another document. */
  of(doc: Text): ParseResult {
    if (doc === this.doc && this.parsed) return this.parsed;
    const text = doc.toString();
    const changed = this.parsed && this.pending && doc === this.latest ? changedRange(this.pending) : null;
    this.parsed = changed ? reparse(this.parsed!, text, changed) : parse(text);
    this.doc = doc;
    this.pending = null;
    this.latest = null;
    return this.parsed;
  }
}

/** The one range a change set differs in: from its first change's start to its last's end. */
function changedRange(changes: ChangeSet): ChangedRange | null {
  let from = -1;
  let to = 0;
  let oldTo = 0;
  changes.iterChangedRanges((fromA, toA, _fromB, toB) => {
    if (from < 0) from = fromA;
    oldTo = toA;
    to = toB;
  });
  return from < 0 ? null : { from, to, oldTo };
}
