/**
 * A change the user is still making by hand (a camera drag, a colour being picked, a number
 * being scrubbed): each step is rendered (sent to the language worker with Live's render) but not
 * put in the editor, whose text and undo history change once, when the gesture ends, by one
 * transaction. Steps put in the editor outside the history would not do: CodeMirror maps the
 * history's earlier events through them, and since they replace the very values an earlier
 * gesture wrote, that event's undo would come out garbled.
 */

import { ChangeSet, type Text } from '@codemirror/state';
import type { EditorView } from '@codemirror/view';
import type { TextEdit } from './scene-text-edit.ts';

export class TextPreview {
  private base: Text | null = null;
  private applied: ChangeSet | null = null;
  private previewed: Text | null = null;

  /**
   * `render(changes, shown)` hands on the text shown changed by `changes`, without the editor (the
   * language worker's copy and the picker follow), and returns the new revision. `shown` says
   * whether it is to be rendered whatever Live says: a step, or the way back of a cancelled
   * preview, is; the way back before a commit is not, since the committed edit follows at once
   * and is rendered as Live decides (with Live off the image keeps the last step).
   */
  constructor(
    private readonly view: EditorView,
    private readonly render: (changes: ChangeSet, shown: boolean) => number,
  ) {}

  /** The text being rendered while a preview runs (the editor still holds the text it started from), or null. */
  get text(): Text | null {
    return this.previewed;
  }

  /** Whether a preview runs. */
  get active(): boolean {
    return this.base !== null;
  }

  /** Starts a preview of the editor's text (ending one that runs, unwritten); returns that text. */
  begin(): Text {
    if (this.base) this.cancel();
    this.base = this.view.state.doc;
    this.applied = null;
    return this.base;
  }

  /** Renders the started text with `edits` (offsets of that text); returns the revision, or −1 when nothing changed. */
  step(edits: readonly TextEdit[]): number {
    const base = this.base;
    if (!base) return -1;
    const changes = ChangeSet.of(edits, base.length);
    const step = this.applied ? this.applied.invert(base).compose(changes) : changes;
    this.applied = changes;
    if (step.empty) return -1;
    this.previewed = changes.apply(base);
    return this.render(step, true);
  }

  /**
   * Ends the preview: the renderer goes back to the editor's text, and `edits` (of the started
   * text; the last step's when omitted) go into the editor as one undoable change, unless the
   * editor's text changed meanwhile (another scene opened).
   */
  commit(userEvent: string, edits?: readonly TextEdit[]): void {
    const base = this.base;
    if (!base) return;
    const changes = edits ? ChangeSet.of(edits, base.length) : this.applied;
    this.restore(false);
    if (changes && !changes.empty && this.view.state.doc === base) this.view.dispatch({ changes, userEvent });
  }

  /** Ends the preview with nothing written: the renderer goes back to the editor's text. */
  cancel(): void {
    this.restore(true);
  }

  /** Takes the renderer back to the editor's text; `shown`: see the constructor. */
  private restore(shown: boolean): void {
    const base = this.base;
    if (!base) return;
    const back = this.applied?.invert(base);
    this.base = null;
    this.applied = null;
    this.previewed = null;
    if (back && !back.empty) this.render(back, shown);
  }
}
