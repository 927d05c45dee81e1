/**
 * A scene's text as it is being edited, and what the language knows of it: the host (the language
 * worker, or the page when there is none) applies each edit as it happens and asks for the parse
 * and the built scene of the latest revision only when it needs them.
 *
 * Incremental work lives here: a revision's parse is derived from the previous one where an edit
 * allows it (see `parse.ts`), so an edit in one block of a large scene costs that block.
 */

import { buildParsedScene, type BuiltScene, type AssetLoaders } from './build-scene.ts';
import { CompileCache } from './item-templates.ts';
import { parse } from './parse.ts';
import { reparse, type ChangedRange } from './reparse.ts';
import { SceneParse, type ParseResult } from './scene-parse.ts';

/**
 * One replacement in a change set, in application order: `from`/`to` are offsets in the text as
 * it is after the changes before this one (CodeMirror's `fromB`, and `fromB + (toA − fromA)`).
 */
export interface TextChange {
  readonly from: number;
  readonly to: number;
  readonly insert: string;
}

/**
 * The text of a scene being edited and its parse. `parse()` after `edit()` reads again only the
 * part of the text the edits touched: blocks the edits did not touch are the same objects as in
 * the previous parse (moved to their new offsets), so a consumer may cache work per block in a
 * `WeakMap` keyed on the block. A parse result is current until the next `parse()` after an edit,
 * which moves the blocks it shares with the new one: read a result before asking for the next.
 */
export class SceneDocument {
  private source: string;
  private parsed: ParseResult | null = null;
  /** The last parse, of the text before `changed`, while edits wait to be parsed. */
  private previous: ParseResult | null = null;
  /** What the edits since `previous` changed, or null when nothing did. */
  private changed: ChangedRange | null = null;
  /** The last build's work per item block, for the next build (blocks an edit left are the same objects). */
  private readonly compiled = new CompileCache();
  /** How long an adopted parse took (`adoptParse`), counted as the next build's parse. */
  private adoptedMs = 0;

  constructor(
    text: string,
    /** The scene's path (texture paths resolve against its folder). */
    readonly path: string,
  ) {
    this.source = text;
  }

  get text(): string {
    return this.source;
  }

  /** Applies one edit (a change set, in order). */
  edit(changes: readonly TextChange[]): void {
    let text = this.source;
    let changed = this.changed;
    for (const { from, to, insert } of changes) {
      if (!(from >= 0 && from <= to && to <= text.length)) throw new RangeError(`an edit of ${from}–${to} is outside the text (${text.length} characters)`);
      text = text.slice(0, from) + insert + text.slice(to);
      changed = widen(changed, from, to, insert.length);
    }
    this.source = text;
    if (this.parsed) this.previous = this.parsed;
    this.parsed = null;
    this.changed = changed;
  }

  /** The parse of the current text: derived from the previous parse when there is one. */
  parse(): ParseResult {
    if (this.parsed) return this.parsed;
    const previous = this.previous;
    const changed = this.changed;
    this.parsed = previous && changed ? reparse(previous, this.source, changed) : previous && !changed ? previous : parse(this.source);
    this.previous = null;
    this.changed = null;
    return this.parsed;
  }

  /**
   * Takes `result`, a parse of the current text made another way (in two parts on two threads:
   * `parse-parts.ts`) in `ms`, as this text's parse, which the next build uses.
   */
  adoptParse(result: ParseResult, ms = 0): void {
    if (!(result instanceof SceneParse) || result.text !== this.source) throw new Error('a parse of another text was adopted');
    this.parsed = result;
    this.previous = null;
    this.changed = null;
    this.adoptedMs = ms;
  }

  /** The scene of the current text, its textures and meshes loaded with `loaders`. */
  build(loaders?: AssetLoaders): Promise<BuiltScene> {
    const started = performance.now() - this.adoptedMs;
    this.adoptedMs = 0;
    const parsed = this.parse();
    // Located now, while the parse's offsets are those of this text (see the class comment).
    void parsed.diagnostics;
    return buildParsedScene(this.source, parsed, this.path, loaders, performance.now() - started, this.compiled);
  }

  /** How many item blocks the last build took from the previous one rather than compiled again. */
  get reusedItemBlocks(): number {
    return this.compiled.reused;
  }
}

/**
 * The range that differs from the text of the last parse once one more replacement (of `from`–`to`
 * of the current text by `inserted` characters) is applied. Text before `from` and after the
 * replaced part is unchanged by it, so the range grows to cover the replacement and moves by its
 * change of length.
 */
function widen(changed: ChangedRange | null, from: number, to: number, inserted: number): ChangedRange {
  const lengthChange = inserted - (to - from);
  if (!changed) return { from, to: from + inserted, oldTo: to };
  // Past the current range, the current text is the old text moved by (changed.to − changed.oldTo).
  const currentToOld = changed.oldTo - changed.to;
  const end = Math.max(changed.to, to);
  return { from: Math.min(changed.from, from), to: end + lengthChange, oldTo: end + currentToOld };
}
