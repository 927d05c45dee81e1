/**
 * What a parse returns and keeps: its blocks, and its segments with the problems of each, which
 * `reparse` takes over and changes in place. Diagnostics are located when first asked for.
 */

import type { ParsedBlock, SceneAst } from './ast.ts';
import { DiagnosticSink, type Diagnostic, type Severity } from './diagnostics.ts';

/** What `parse` and `reparse` return: the tree and its diagnostics. */
export interface ParseResult {
  readonly ast: SceneAst;
  /** Located when first read, from the offsets of the text the parse is of. */
  readonly diagnostics: Diagnostic[];
}

/**
 * A problem found while reading a segment, its offsets relative to the segment's start. A message
 * that names a line (`… on line N`) holds the offset whose line it names, so the number is that of
 * the text the diagnostics are read for, however lines were added above since.
 */
export interface HeldDiagnostic {
  readonly severity: Severity;
  readonly from: number;
  readonly to: number;
  readonly message: string;
  /** Relative offset whose 1-based line goes between `message` and `messageEnd`, or −1. */
  readonly lineOf: number;
  readonly messageEnd: string;
}

/** The problems of one segment: those found reading it, in order, then its blocks' missing and repeated keys. */
export interface SegmentProblems {
  found: HeldDiagnostic[] | null;
  missingKeys: HeldDiagnostic[] | null;
  repeatedKeys: HeldDiagnostic[] | null;
}

/**
 * The segments of a parse, in text order, one row each: where each starts and how long it is,
 * whether it ends at a clean line start (rather than at the end of the text), how many blocks it
 * read, and its problems (by row, for the few that have any).
 */
export class SegmentTable {
  count = 0;
  starts: Int32Array;
  lengths: Int32Array;
  blockCounts: Int32Array;
  endsAtLineStart: Uint8Array;
  problems = new Map<number, SegmentProblems>();

  constructor(capacity: number) {
    const rows = Math.max(16, capacity | 0);
    this.starts = new Int32Array(rows);
    this.lengths = new Int32Array(rows);
    this.blockCounts = new Int32Array(rows);
    this.endsAtLineStart = new Uint8Array(rows);
  }

  push(start: number, length: number, blockCount: number, endsAtLineStart: boolean, problems: SegmentProblems | undefined): void {
    if (this.count === this.starts.length) this.reserve(this.count * 2);
    const row = this.count++;
    this.starts[row] = start;
    this.lengths[row] = length;
    this.blockCounts[row] = blockCount;
    this.endsAtLineStart[row] = endsAtLineStart ? 1 : 0;
    if (problems) this.problems.set(row, problems);
  }

  /** Replaces rows [from, to) by the rows of `replacement`, in place, moving the rows after them by `shift`. */
  replaceRows(from: number, to: number, replacement: SegmentTable, shift: number): void {
    const added = replacement.count - (to - from);
    const count = this.count + added;
    if (count > this.starts.length) this.reserve(Math.max(count, this.starts.length * 2));
    if (added !== 0) {
      this.starts.copyWithin(to + added, to, this.count);
      this.lengths.copyWithin(to + added, to, this.count);
      this.blockCounts.copyWithin(to + added, to, this.count);
      this.endsAtLineStart.copyWithin(to + added, to, this.count);
    }
    const rows = replacement.count;
    this.starts.set(replacement.starts.subarray(0, rows), from);
    this.lengths.set(replacement.lengths.subarray(0, rows), from);
    this.blockCounts.set(replacement.blockCounts.subarray(0, rows), from);
    this.endsAtLineStart.set(replacement.endsAtLineStart.subarray(0, rows), from);
    if (shift !== 0) for (let row = from + rows; row < count; row++) this.starts[row] += shift;
    const problems = new Map<number, SegmentProblems>();
    for (const [row, held] of this.problems) {
      if (row < from) problems.set(row, held);
      else if (row >= to) problems.set(row + added, held);
    }
    for (const [row, held] of replacement.problems) problems.set(from + row, held);
    this.problems = problems;
    this.count = count;
  }

  private reserve(rows: number): void {
    this.starts = growTo(this.starts, new Int32Array(rows));
    this.lengths = growTo(this.lengths, new Int32Array(rows));
    this.blockCounts = growTo(this.blockCounts, new Int32Array(rows));
    this.endsAtLineStart = growTo(this.endsAtLineStart, new Uint8Array(rows));
  }
}

function growTo<T extends Int32Array | Uint8Array>(from: T, to: T): T {
  to.set(from);
  return to;
}

/** A scene's parse: its blocks, and what a text revision needs to be parsed again from it. */
export class SceneParse implements ParseResult {
  readonly ast: SceneAst;
  private located: Diagnostic[] | null = null;

  /** Set once `reparse` has derived a newer parse from this one, which took over its block list and segments. */
  spent = false;

  constructor(
    readonly text: string,
    readonly segments: SegmentTable,
    readonly blocks: ParsedBlock[],
    /** A problem of the whole text (too long to read), or null. */
    readonly textProblem: string | null,
  ) {
    this.ast = { blocks };
  }

  get diagnostics(): Diagnostic[] {
    if (this.located) return this.located;
    if (this.spent) throw new Error('the diagnostics of a parse were first asked for after a newer parse was derived from it; read them before');
    const sink = new DiagnosticSink(this.text);
    if (this.textProblem) sink.error(0, 0, this.textProblem);
    const { problems, starts } = this.segments;
    const rows = [...problems.keys()].sort((a, b) => a - b);
    // Problems found while reading come first, then missing keys, then repeated ones, as one pass over the text would find them.
    for (const row of rows) locate(sink, starts[row], problems.get(row)!.found);
    for (const row of rows) locate(sink, starts[row], problems.get(row)!.missingKeys);
    for (const row of rows) locate(sink, starts[row], problems.get(row)!.repeatedKeys);
    return (this.located = sink.diagnostics);
  }
}

function locate(sink: DiagnosticSink, base: number, held: readonly HeldDiagnostic[] | null): void {
  for (const problem of held ?? []) {
    const message = problem.lineOf < 0 ? problem.message : `${problem.message}${sink.lineOf(base + problem.lineOf)}${problem.messageEnd}`;
    sink.add(problem.severity, base + problem.from, base + problem.to, message);
  }
}
