/**
 * A scene's text as it is being edited, and what the language knows of it: the host (the language
 * worker, or the page when there is none) applies each edit as it happens and asks for the parse
 * and the built scene of the latest revision only when it needs them.
 *
 * Incremental work lives here: a revision's parse is derived from the previous one where an edit
 * allows it (see `parse.ts`), so an edit in one block of a large scene costs that block.
 */

import { buildParsedScene, type BuiltScene, type TextureLoader } from './build-scene.ts';
import { parse, type ParseResult } from './parse.ts';

/**
 * One replacement in a change set, in application order: `from`/`to` are offsets in the text as
 * it is after the changes before this one (CodeMirror's `fromB`, and `fromB + (toA − fromA)`).
 */
export interface TextChange {
  readonly from: number;
  readonly to: number;
  readonly insert: string;
}

export class SceneDocument {
  private source: string;
  private parsed: ParseResult | null = null;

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
    for (const { from, to, insert } of changes) {
      if (!(from >= 0 && from <= to && to <= text.length)) throw new RangeError(`an edit of ${from}–${to} is outside the text (${text.length} characters)`);
      text = text.slice(0, from) + insert + text.slice(to);
    }
    this.source = text;
    this.parsed = null;
  }

  /** The parse of the current text. */
  parse(): ParseResult {
    return (this.parsed ??= parse(this.source));
  }

  /** The scene of the current text, its textures loaded with `loadTextures`. */
  build(loadTextures?: TextureLoader): Promise<BuiltScene> {
    const started = performance.now();
    const parsed = this.parse();
    return buildParsedScene(this.source, parsed, this.path, loadTextures, performance.now() - started);
  }
}
