/**
 * The scene editor: CodeMirror 6 with the `.rt` language (highlighting, completion, hover docs,
 * lint from the real compiler) and one editor state per scene, so switching scenes keeps each
 * one's undo history. Ctrl/Cmd-Enter asks for a render.
 */

import { basicSetup } from 'codemirror';
import { setDiagnostics, lintGutter } from '@codemirror/lint';
import { syntaxHighlighting } from '@codemirror/language';
import { EditorState, Prec, type Extension } from '@codemirror/state';
import { EditorView, keymap } from '@codemirror/view';
import type { Diagnostic } from '../scene-lang/index.ts';
import { editorTheme } from './editor-theme.ts';
import { rtCompletion } from './rt-completion.ts';
import { rtHover } from './rt-hover.ts';
import { rtHighlightStyle, rtLanguage } from './rt-language.ts';
import { rtLinter, toLintDiagnostics } from './rt-lint.ts';

export interface SceneEditorOptions {
  /** Project path of the scene being edited (texture paths resolve against its folder). */
  scenePath(): string;
  /** The text changed (each keystroke). */
  onChange(text: string): void;
  /** Ctrl/Cmd-Enter. */
  onRun(): void;
}

export class SceneEditor {
  readonly view: EditorView;
  private readonly extensions: Extension[];
  private readonly states = new Map<string, EditorState>();
  private current = '';

  constructor(parent: HTMLElement, options: SceneEditorOptions) {
    this.extensions = [
      basicSetup,
      rtLanguage,
      rtLanguage.data.of({ autocomplete: rtCompletion }),
      syntaxHighlighting(rtHighlightStyle),
      rtHover,
      rtLinter(options.scenePath),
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
        if (update.docChanged) options.onChange(update.state.doc.toString());
      }),
    ];
    this.view = new EditorView({ parent, state: EditorState.create({ doc: '', extensions: this.extensions }) });
  }

  /** Shows scene `name`: its kept state if it was open before, else a fresh one holding `text`. */
  open(name: string, text: string): void {
    if (this.current) this.states.set(this.current, this.view.state);
    this.current = name;
    this.view.setState(this.states.get(name) ?? EditorState.create({ doc: text, extensions: this.extensions }));
  }

  get text(): string {
    return this.view.state.doc.toString();
  }

  /** Replaces the whole text as one undoable change (Revert uses it, so Ctrl-Z brings the edits back). */
  replaceText(text: string): void {
    this.view.dispatch({ changes: { from: 0, to: this.view.state.doc.length, insert: text } });
  }

  /** Shows diagnostics now, without waiting for the linter's pause. */
  showDiagnostics(diagnostics: readonly Diagnostic[]): void {
    this.view.dispatch(setDiagnostics(this.view.state, toLintDiagnostics(diagnostics, this.view.state.doc)));
  }

  /** Puts the cursor on a diagnostic's range and scrolls to it. */
  reveal(diagnostic: Diagnostic): void {
    const doc = this.view.state.doc;
    const from = Math.min(diagnostic.from, doc.length);
    this.view.dispatch({ selection: { anchor: from, head: Math.min(diagnostic.to, doc.length) }, scrollIntoView: true });
    this.view.focus();
  }
}
