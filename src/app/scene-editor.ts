/**
 * The scene editor: CodeMirror 6 with the `.rt` language (highlighting, completion, hover docs,
 * and the real compiler's diagnostics, pushed in as they come) and one editor state per scene, so
 * switching scenes keeps each one's undo history. Ctrl/Cmd-Enter asks for a render. Each edit is
 * handed on as its changes: nothing per keystroke reads the whole text.
 */

import { basicSetup } from 'codemirror';
import { diagnosticCount, setDiagnostics, lintGutter } from '@codemirror/lint';
import { syntaxHighlighting } from '@codemirror/language';
import { EditorSelection, EditorState, Prec, StateEffect, type ChangeDesc, type ChangeSet, type Extension, type Text } from '@codemirror/state';
import { EditorView, keymap } from '@codemirror/view';
import type { Diagnostic, TextChange } from '../scene-lang/index.ts';
import { closeBraceStepsOver } from './close-brace.ts';
import { editorTheme } from './editor-theme.ts';
import { rtCompletion } from './rt-completion.ts';
import { rtHover } from './rt-hover.ts';
import { rtHighlightStyle, rtLanguage } from './rt-language.ts';
import { toLintDiagnostics } from './rt-lint.ts';

export interface SceneEditorOptions {
  /**
   * The text changed (each keystroke): what changed (as `TextChange`s, and as CodeMirror's
   * description, for mapping positions), and the new document.
   */
  onChange(changes: readonly TextChange[], doc: Text, mapping: ChangeDesc): void;
  /** The main cursor moved, or the text changed under it: its position. */
  onCursor?(head: number): void;
  /** Ctrl/Cmd-Enter. */
  onRun(): void;
}

export class SceneEditor {
  readonly view: EditorView;
  private readonly extensions: Extension[];
  private readonly states = new Map<string, EditorState>();
  /** Where each scene's text was scrolled to when another was shown. */
  private readonly scrolls = new Map<string, StateEffect<unknown>>();
  private current = '';

  constructor(parent: HTMLElement, options: SceneEditorOptions) {
    this.extensions = [
      basicSetup,
      rtLanguage,
      rtLanguage.data.of({ autocomplete: rtCompletion }),
      syntaxHighlighting(rtHighlightStyle),
      rtHover,
      closeBraceStepsOver,
      lintGutter(),
      editorTheme,
      EditorView.lineWrapping,
      // The text area's accessible name (CodeMirror's content element is the focusable textbox).
      EditorView.contentAttributes.of({ 'aria-label': 'Scene text (.rt)' }),
      Prec.highest(
        keymap.of([
          {
            key: 'Mod-Enter',
            run: () => {
              options.onRun();
              return true;
            },
          },
        ]),
      ),
      EditorView.updateListener.of((update) => {
        if (update.docChanged) options.onChange(textChanges(update.changes), update.state.doc, update.changes.desc);
        if (update.docChanged || update.selectionSet) options.onCursor?.(update.state.selection.main.head);
      }),
    ];
    this.view = new EditorView({ parent, state: EditorState.create({ doc: '', extensions: this.extensions }) });
  }

  /** Adds an extension to this editor and to every scene's state from now on (kept states keep their config). */
  addExtension(extension: Extension): void {
    this.extensions.push(extension);
    this.view.dispatch({ effects: StateEffect.appendConfig.of(extension) });
  }

  /** Whether scene `name` has been open before (its state is kept). */
  has(name: string): boolean {
    return this.states.has(name) || (this.current === name && name !== '');
  }

  /**
   * Shows scene `name`: its kept state if it was open before, else a fresh one holding `text`
   * (a string, or its document built already: `documentInSlices`).
   * Returns whether it made a fresh one (a kept state keeps its own text).
   */
  open(name: string, text: string | Text): boolean {
    this.keepShown();
    this.current = name;
    const kept = this.states.get(name);
    this.view.setState(kept ?? EditorState.create({ doc: text, extensions: this.extensions }));
    // The scroller is the view's, not the state's: a scene shown again scrolls back to where it
    // was left, and a new one opens at its top (not at the line the last scene was scrolled to).
    const scroll = this.scrolls.get(name);
    if (kept && scroll) this.view.dispatch({ effects: scroll });
    else this.view.scrollDOM.scrollTop = 0;
    return kept === undefined;
  }

  /**
   * Shows an empty editor that takes no input while a big scene's document is built
   * (`documentInSlices`), until `open` shows it: the scene left keeps its state, and nothing
   * done to this one reaches `onChange`, whose edits would be taken for the new scene's.
   */
  showOpening(): void {
    this.keepShown();
    this.current = '';
    this.view.setState(EditorState.create({ doc: '', extensions: [editorTheme, EditorState.readOnly.of(true), EditorView.editable.of(false)] }));
  }

  /** Keeps the shown scene's state and scroll position for when it is shown again. */
  private keepShown(): void {
    if (!this.current) return;
    this.states.set(this.current, this.view.state);
    this.scrolls.set(this.current, this.view.scrollSnapshot());
  }

  /** The document shown (CodeMirror's; `toString()` copies it whole). */
  get doc(): Text {
    return this.view.state.doc;
  }

  /** The whole text, copied: for rare uses (a click), never per keystroke. */
  get text(): string {
    return this.view.state.doc.toString();
  }

  /** Replaces the whole text as one undoable change (Revert uses it, so Ctrl-Z brings the edits back). */
  replaceText(text: string): void {
    this.view.dispatch({ changes: { from: 0, to: this.view.state.doc.length, insert: text } });
  }

  /**
   * Inserts `lines` at the cursor as one undoable edit of its own (the reference's Insert): on a
   * line of its own, so a line break is added before when text precedes the cursor and after when
   * text follows; leading spaces are dropped where the cursor's line is already indented up to it.
   * The cursor ends after the inserted text, which is scrolled into view.
   */
  insertAtCursor(lines: string): void {
    const state = this.view.state;
    const head = state.selection.main.head;
    const line = state.doc.lineAt(head);
    const before = line.text.slice(0, head - line.from);
    const after = line.text.slice(head - line.from);
    let insert = before.trim() === '' && before.length > 0 ? lines.replace(/^[ \t]+/, '') : lines;
    if (before.trim() !== '') insert = `\n${insert}`;
    if (after.trim() !== '') insert = `${insert}\n`;
    this.view.dispatch({
      changes: { from: head, insert },
      selection: { anchor: head + insert.length },
      scrollIntoView: true,
      // Not a typing event, so the history keeps it as an undo step of its own.
      userEvent: 'input.paste',
    });
    this.view.focus();
  }

  /** Shows diagnostics now, without waiting for the linter's pause. */
  showDiagnostics(diagnostics: readonly Diagnostic[]): void {
    // Most edits of a clean scene leave it clean: a transaction that sets no diagnostics over none
    // would cost an editor update and a frame's style, layout and paint, each keystroke.
    if (diagnostics.length === 0 && diagnosticCount(this.view.state) === 0) return;
    this.view.dispatch(setDiagnostics(this.view.state, toLintDiagnostics(diagnostics, this.view.state.doc)));
  }

  /** The main cursor's position. */
  get cursor(): number {
    return this.view.state.selection.main.head;
  }

  /**
   * Selects `from`–`to` with the cursor at `from` (a block picked on the canvas: the cursor on its
   * first line), scrolled so that line is in view.
   */
  selectFromStart(from: number, to: number): void {
    const doc = this.view.state.doc;
    const head = Math.min(from, doc.length);
    this.view.dispatch({
      selection: EditorSelection.single(Math.min(to, doc.length), head),
      effects: EditorView.scrollIntoView(head, { y: 'start', yMargin: 40 }),
    });
    this.view.focus();
  }

  /** Puts the cursor on a diagnostic's range and scrolls to it. */
  reveal(diagnostic: Diagnostic): void {
    const doc = this.view.state.doc;
    const from = Math.min(diagnostic.from, doc.length);
    this.view.dispatch({ selection: { anchor: from, head: Math.min(diagnostic.to, doc.length) }, scrollIntoView: true });
    this.view.focus();
  }
}

/** A CodeMirror change set as `TextChange`s in application order (offsets after the changes before each). */
export function textChanges(changes: ChangeSet): TextChange[] {
  const out: TextChange[] = [];
  changes.iterChanges((fromA, toA, fromB, _toB, inserted) => {
    out.push({ from: fromB, to: fromB + (toA - fromA), insert: inserted.toString() });
  });
  return out;
}
