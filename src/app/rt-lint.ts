/**
 * Lint for `.rt` text: the diagnostics of the same parse + compile that a render uses (texture
 * failures included), as CodeMirror diagnostics with gutter marks and underlines.
 */

import { linter, type Diagnostic as LintDiagnostic } from '@codemirror/lint';
import type { Text } from '@codemirror/state';
import type { Diagnostic } from '../scene-lang/index.ts';
import { compileSceneText } from './scene-compiler.ts';

/** Lint pause after the last keystroke, in ms. */
const LINT_DELAY_MS = 300;

/** Scene diagnostics as CodeMirror's, clamped to the document. */
export function toLintDiagnostics(diagnostics: readonly Diagnostic[], doc: Text): LintDiagnostic[] {
  return diagnostics.map((d) => {
    const from = Math.min(d.from, doc.length);
    return { from, to: Math.min(Math.max(d.to, from), doc.length), severity: d.severity, message: d.message, source: 'rt' };
  });
}

/** The linter extension; `scenePath()` says which scene file the text is (for texture paths). */
export function rtLinter(scenePath: () => string) {
  return linter(
    async (view) => {
      const doc = view.state.doc;
      const compiled = await compileSceneText(doc.toString(), scenePath());
      return toLintDiagnostics(compiled.diagnostics, doc);
    },
    { delay: LINT_DELAY_MS },
  );
}
