/** The editor's dark theme, matching the page (colours of tokens are in rt-language.ts). */

import { EditorView } from '@codemirror/view';

export const editorTheme = EditorView.theme(
  {
    '&': { color: '#d6deeb', backgroundColor: '#161a22', height: '100%', fontSize: '13px' },
    '.cm-scroller': { fontFamily: 'ui-monospace, SFMono-Regular, Menlo, Consolas, monospace', lineHeight: '1.55' },
    '.cm-content': { caretColor: '#ffcc66', padding: '8px 0' },
    '.cm-cursor, .cm-dropCursor': { borderLeftColor: '#ffcc66' },
    '&.cm-focused > .cm-scroller > .cm-selectionLayer .cm-selectionBackground, .cm-selectionBackground, ::selection': {
      backgroundColor: '#2d3a52',
    },
    '.cm-activeLine': { backgroundColor: '#1c2230' },
    '.cm-gutters': { backgroundColor: '#12151c', color: '#4b5366', border: 'none', borderRight: '1px solid #232936' },
    '.cm-activeLineGutter': { backgroundColor: '#1c2230', color: '#8a93a6' },
    '.cm-foldPlaceholder': { backgroundColor: 'transparent', border: 'none', color: '#8a93a6' },
    '.cm-tooltip': { backgroundColor: '#1f2533', color: '#d6deeb', border: '1px solid #323a4d', borderRadius: '6px' },
    '.cm-tooltip-autocomplete > ul > li[aria-selected]': { backgroundColor: '#2d3a52', color: '#fff' },
    '.cm-completionDetail': { color: '#8a93a6', fontStyle: 'normal', marginLeft: '1em' },
    '.cm-completionInfo': { maxWidth: '320px', padding: '6px 9px' },
    '.cm-tooltip-lint': { padding: '2px 0' },
    '.cm-diagnostic': { padding: '4px 9px' },
    '.cm-diagnostic-error': { borderLeft: '4px solid #ff5370' },
    '.cm-diagnostic-warning': { borderLeft: '4px solid #ffcb6b' },
    '.cm-lintRange-error': { backgroundImage: 'none', textDecoration: 'underline wavy #ff5370', textUnderlineOffset: '3px' },
    '.cm-lintRange-warning': { backgroundImage: 'none', textDecoration: 'underline wavy #ffcb6b', textUnderlineOffset: '3px' },
    '.cm-panels': { backgroundColor: '#12151c', color: '#d6deeb' },
    '.cm-searchMatch': { backgroundColor: '#3b4a2b' },
    '.rt-doc': { padding: '6px 10px', maxWidth: '380px', lineHeight: '1.45' },
    '.rt-doc-head': { display: 'flex', gap: '10px', alignItems: 'baseline', marginBottom: '3px' },
    '.rt-doc-head code': { color: '#82aaff', fontWeight: '600' },
    '.rt-doc-head span': { color: '#8a93a6', fontSize: '12px' },
  },
  { dark: true },
);
