/**
 * Problems in a scene's text are data, never exceptions: each carries the offsets CodeMirror needs
 * (`from`, `to`) and the 1-based line and column a terminal needs.
 */

export type Severity = 'error' | 'warning';

export interface Diagnostic {
  /** Offset of the first character the problem covers. */
  readonly from: number;
  /** Offset just past the last character (equal to `from` for a point). */
  readonly to: number;
  /** 1-based line of `from`. */
  readonly line: number;
  /** 1-based column of `from`. */
  readonly column: number;
  /** 1-based column just past the range on `line` (ranges never span lines). */
  readonly endColumn: number;
  readonly severity: Severity;
  readonly message: string;
}

/** Maps offsets of one text to lines and columns. Built once per text. */
export class LineIndex {
  private readonly lineStarts: number[] = [0];

  constructor(text: string) {
    for (let i = 0; i < text.length; i++) {
      if (text.charCodeAt(i) === 10) this.lineStarts.push(i + 1);
    }
  }

  /** 1-based line and column of an offset. */
  locate(offset: number): { line: number; column: number } {
    let low = 0;
    let high = this.lineStarts.length - 1;
    while (low < high) {
      const mid = (low + high + 1) >> 1;
      if (this.lineStarts[mid] <= offset) low = mid;
      else high = mid - 1;
    }
    return { line: low + 1, column: offset - this.lineStarts[low] + 1 };
  }
}

/** Collects diagnostics for one text, locating each as it is added. */
export class DiagnosticSink {
  readonly diagnostics: Diagnostic[] = [];
  private index: LineIndex | null = null;

  /** `lines` is the text's line index, or the text itself, indexed at the first diagnostic (a clean text never is). */
  constructor(private readonly lines: LineIndex | string) {}

  add(severity: Severity, from: number, to: number, message: string): void {
    const start = this.lineIndex().locate(from);
    const end = this.lineIndex().locate(Math.max(from, to));
    const endColumn = end.line === start.line ? end.column : start.column + 1;
    this.diagnostics.push({ from, to: Math.max(from, to), line: start.line, column: start.column, endColumn, severity, message });
  }

  /** The 1-based line of an offset of the text. */
  lineOf(offset: number): number {
    return this.lineIndex().locate(offset).line;
  }

  private lineIndex(): LineIndex {
    this.index ??= typeof this.lines === 'string' ? new LineIndex(this.lines) : this.lines;
    return this.index;
  }

  error(from: number, to: number, message: string): void {
    this.add('error', from, to, message);
  }

  warning(from: number, to: number, message: string): void {
    this.add('warning', from, to, message);
  }
}

/** True when any diagnostic is an error (warnings do not stop a render). */
export function hasErrors(diagnostics: readonly Diagnostic[]): boolean {
  return diagnostics.some((d) => d.severity === 'error');
}

/** `FILE:LINE:COL: severity: message`, the form compilers and editors understand. */
export function formatDiagnostic(file: string, diagnostic: Diagnostic): string {
  return `${file}:${diagnostic.line}:${diagnostic.column}: ${diagnostic.severity}: ${diagnostic.message}`;
}
