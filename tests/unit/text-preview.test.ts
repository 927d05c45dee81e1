/** TextPreview: the renderer's copy follows each step and comes back; the editor changes once, at the end. */

import { ChangeSet, EditorState, type Text, type TransactionSpec } from '@codemirror/state';
import type { EditorView } from '@codemirror/view';
import { describe, expect, it } from 'vitest';
import { TextPreview } from '../../src/app/text-preview.ts';

/** An editor with just what TextPreview uses: its state, and dispatch counting transactions. */
function fakeEditor(text: string) {
  const editor = {
    state: EditorState.create({ doc: text }),
    transactions: 0,
    dispatch(spec: TransactionSpec) {
      editor.transactions++;
      editor.state = editor.state.update(spec).state;
    },
  };
  return editor;
}

describe('TextPreview', () => {
  it('sends each step as changes of the renderer’s copy, goes back on commit, and writes one transaction', () => {
    const editor = fakeEditor('eye { coords 1 2 3 }');
    let rendered: Text = editor.state.doc;
    let revision = 0;
    const shown: boolean[] = [];
    const preview = new TextPreview(editor as unknown as EditorView, (changes: ChangeSet, show: boolean) => {
      rendered = changes.apply(rendered);
      shown.push(show);
      return ++revision;
    });
    preview.begin();
    expect(preview.step([{ from: 13, to: 14, insert: '10' }])).toBe(1);
    expect(rendered.toString()).toBe('eye { coords 10 2 3 }');
    expect(preview.text!.toString()).toBe('eye { coords 10 2 3 }');
    preview.step([{ from: 13, to: 14, insert: '7' }, { from: 17, to: 18, insert: '-4.5' }]);
    expect(rendered.toString()).toBe('eye { coords 7 2 -4.5 }');
    expect(editor.state.doc.toString()).toBe('eye { coords 1 2 3 }');
    expect(editor.transactions).toBe(0);
    preview.commit('move.orbit');
    // The renderer went back to the editor's text, which then took the last step as one change.
    expect(editor.transactions).toBe(1);
    expect(editor.state.doc.toString()).toBe('eye { coords 7 2 -4.5 }');
    expect(rendered.toString()).toBe('eye { coords 1 2 3 }');
    expect(preview.text).toBe(null);
    // Each step is to be rendered whatever Live says; the way back before the commit is not (the
    // committed edit follows, rendered as Live decides).
    expect(shown).toEqual([true, true, false]);
  });

  it('cancel leaves the editor alone and brings the renderer back', () => {
    const editor = fakeEditor('item { radius 40 }');
    let rendered: Text = editor.state.doc;
    const shown: boolean[] = [];
    const preview = new TextPreview(editor as unknown as EditorView, (changes: ChangeSet, show: boolean) => {
      rendered = changes.apply(rendered);
      shown.push(show);
      return 1;
    });
    preview.begin();
    preview.step([{ from: 14, to: 16, insert: '45' }]);
    preview.cancel();
    expect(rendered.toString()).toBe('item { radius 40 }');
    // A cancelled preview's way back is shown: the image returns to the editor's text.
    expect(shown).toEqual([true, true]);
    expect(editor.transactions).toBe(0);
    expect(preview.active).toBe(false);
  });
});
