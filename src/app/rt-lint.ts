/**
 * Lint for `.rt` text: the diagnostics of the same parse + compile that a render uses (texture
 * failures included), computed by the language worker and pushed into the editor as CodeMirror
 * diagnostics with gutter marks and underlines.
 */

import type { Diagnostic as LintDiagnostic } from '@codemirror/lint';
import type { Text } from '@codemirror/state';
import type { Diagnostic } from '../scene-lang/index.ts';

/** Scene diagnostics as CodeMirror's, clamped to the document. */
export function toLintDiagnostics(diagnostics: readonly Diagnostic[], doc: Text): LintDiagnostic[] {
  return diagnostics.map((d) => {
    const from = Math.min(d.from, doc.length);
    return { from, to: Math.min(Math.max(d.to, from), doc.length), severity: d.severity, message: d.message, source: 'rt' };
  });
}
