/**
 * The compiler's item templates, one per item block with a type, and the cache that keeps them
 * for the next compile of the same document, so that an edit of one block reads only that block.
 */

import { lastEntry, type Block, type SceneAst } from './ast.ts';
import type { DiagnosticSink } from './diagnostics.ts';
import { copySceneItemRows, newSceneItems, resizeSceneItems, sceneItemsOf, type ItemColumn, type SceneItems } from './scene-graph.ts';
import { ItemBlockScan, Mentions, SHAPE_INDEX, copyItemKeys } from './item-keys.ts';
import { copyMatrix, invertInto } from './placement.ts';

/**
 * The most items a scene may draw, group copies included (each costs about 500 bytes in every
 * worker): groups multiply, so a few lines could otherwise ask for billions.
 */
export const MAX_DRAWN_ITEMS = 2_000_000;

/**
 * The item blocks of one compile that have a type, in text order. What each block's keys give is
 * in a row: of the drawn items for an ungrouped item (its one copy), else of the grouped
 * templates, whose `worldFromObject` holds the item's local transform. The arrays hold room for
 * every block; `count` of them are used.
 */
export interface ItemTemplates {
  readonly count: number;
  readonly blocks: readonly Block[];
  /** Index of the block in `ast.blocks`. */
  readonly blockIndex: Int32Array;
  /** `group_id`, or 0 without one (0 draws the item on its own). */
  readonly groupId: Float64Array;
  readonly portalId: Float64Array;
  readonly mentions: Uint8Array;
  /** Every template's `mentions` together: a check whose key no template gives passes over them all at once. */
  readonly mentioned: number;
  readonly row: Int32Array;
}

/** A compile's templates with the rows they point into. */
export interface CompiledItems {
  readonly templates: ItemTemplates;
  readonly items: SceneItems;
  readonly grouped: SceneItems;
}

/**
 * What a compile keeps for the next compile of the same document: each item block's template
 * (shape, transforms and every value read from its keys), found again by the `Block` object, which
 * the parser keeps for a block an edit did not touch. So after an edit of one block only that
 * block is read again. It holds the latest compile's work only: its items (which its scene holds
 * too) and its tree's item blocks. A block object must not change once parsed.
 */
export class CompileCache {
  private last: CompiledItems | null = null;
  /**
   * The last compile's templates by block, built the first time a block is not where it was and
   * kept from compile to compile while the templates are as many (see `remember`).
   */
  private byBlock: Map<Block, number> | null = null;
  private reusedByLast = 0;

  /** How many item blocks the latest compile took from the cache rather than read. */
  get reused(): number {
    return this.reusedByLast;
  }

  /** The last compile's templates and rows (for `compile`). */
  get previous(): CompiledItems | null {
    return this.last;
  }

  /** The index of `block` among the last compile's templates, or -1; `hint` is where it is likely. */
  find(block: Block, hint: number): number {
    const last = this.last;
    if (!last) return -1;
    const { blocks, count } = last.templates;
    if (hint < count && blocks[hint] === block) return hint;
    if (!this.byBlock) {
      this.byBlock = new Map();
      for (let t = 0; t < count; t++) this.byBlock.set(blocks[t], t);
    }
    return this.byBlock.get(block) ?? -1;
  }

  /** Keeps `compiled`, of which `reused` templates came from here, in place of the last compile's work (for `compile`). */
  remember(compiled: CompiledItems, reused: number): void {
    const earlier = this.last?.templates;
    const map = this.byBlock;
    const now = compiled.templates;
    this.last = compiled;
    this.reusedByLast = reused;
    // The map goes on with the templates' blocks: as many templates, most of them the same block
    // at the same index (an edit of a few blocks), so only the indices whose block changed are
    // mended, all removed before any is added (two blocks may have swapped places). Else it is
    // built again when first needed.
    if (!map || !earlier || earlier.count !== now.count) {
      this.byBlock = null;
      return;
    }
    for (let t = 0; t < now.count; t++) if (earlier.blocks[t] !== now.blocks[t]) map.delete(earlier.blocks[t]);
    for (let t = 0; t < now.count; t++) if (earlier.blocks[t] !== now.blocks[t]) map.set(now.blocks[t], t);
  }
}

/** Scratch matrix of an item's transform, written and copied out for every item read. */
const localFromObject = new Float64Array(16);

/** What `gatherTemplates` read (or took from the cache) of a scene's item blocks. */
export interface GatheredTemplates {
  readonly templates: ItemTemplates;
  /** The ungrouped items' rows, in text order (room for as many as the scene may draw). */
  readonly ungrouped: SceneItems;
  /** The grouped templates' rows (`worldFromObject` holding the local transform). */
  readonly grouped: SceneItems;
  /** Templates by group id, ids in the order they first appear. */
  readonly templatesByGroup: Map<number, number[]>;
  readonly ungroupedCount: number;
  /** How many templates were copied from the cache. */
  readonly reused: number;
}

/**
 * Reads every item block into its template and row, or copies both from the cache where the
 * block is unchanged. Warns of `group_id 0`.
 */
export function gatherTemplates(ast: SceneAst, cache: CompileCache | undefined, sink: DiagnosticSink): GatheredTemplates {
  let capacity = 0;
  for (const block of ast.blocks) if (block.name === 'item') capacity++;
  const blocks: Block[] = [];
  const blockIndex = new Int32Array(capacity);
  const groupId = new Float64Array(capacity);
  const portalId = new Float64Array(capacity);
  const mentions = new Uint8Array(capacity);
  const row = new Int32Array(capacity);
  const previous = cache?.previous;
  // Past the limit the scene fails, so no room is made for more. With a last compile to copy
  // from, the rows read again are written aside, and the rows put together once all are known
  // (see `assembleRows`); without one, every row is read straight into its place.
  const room = Math.min(capacity, MAX_DRAWN_ITEMS);
  const ungrouped = previous ? null : newSceneItems(room);
  let aside = newSceneItems(previous ? 16 : 0);
  /** Per row written aside, the ungrouped row it stands for. */
  const asideRows: number[] = [];
  let grouped = newSceneItems(0);
  const templatesByGroup = new Map<number, number[]>();
  let ungroupedCount = 0;
  let groupedCount = 0;
  let hint = 0;
  let reused = 0;
  /** Runs of rows of the last compile's items to be copied: from, to, count, each run's three in turn. */
  const runs: number[] = [];
  /** The run being extended: rows [from, from + count) of the last compile's items to rows [to, to + count). */
  let run = { from: 0, to: 0, count: 0 };
  // One scan, pointed at each block read in turn.
  const scan = new ItemBlockScan();
  for (let index = 0; index < ast.blocks.length; index++) {
    const block = ast.blocks[index];
    if (block.name !== 'item') continue;
    const t = blocks.length;
    const found = cache ? cache.find(block, hint) : -1;
    // An edited block most often stands where the one it replaced stood: the next is likely after that one.
    if (found < 0) hint++;
    if (found >= 0) {
      hint = found + 1;
      reused++;
      groupId[t] = previous!.templates.groupId[found];
      portalId[t] = previous!.templates.portalId[found];
      mentions[t] = previous!.templates.mentions[found];
    } else {
      scan.read(block);
      if (scan.shapeName === null) continue; // reported by the parser
      groupId[t] = scan.groupId();
      portalId[t] = scan.portalId();
      mentions[t] = scan.mentions();
    }
    blocks.push(block);
    blockIndex[t] = index;
    const id = groupId[t];
    if (id === 0 && mentions[t] & Mentions.GroupId) {
      const entry = lastEntry(block, 'group_id')!;
      sink.warning(entry.span.from, entry.span.to, 'group_id 0 means no group: the item is drawn on its own');
    }
    let target: SceneItems;
    if (id !== 0) {
      row[t] = groupedCount++;
      if (groupedCount > grouped.count) grouped = resizeSceneItems(grouped, Math.max(16, grouped.count * 2));
      target = grouped;
      const members = templatesByGroup.get(id);
      if (members) members.push(t);
      else templatesByGroup.set(id, [t]);
    } else {
      row[t] = ungroupedCount++;
      if (row[t] >= room) continue;
      target = ungrouped ?? aside;
    }
    const ownCopy = id === 0;
    if (found >= 0 && ownCopy) {
      // Unchanged ungrouped items come in runs of rows, copied column by column at once.
      const sourceRow = previous!.templates.row[found];
      if (run.count > 0 && sourceRow === run.from + run.count && row[t] === run.to + run.count) {
        run.count++;
      } else {
        if (run.count > 0) runs.push(run.from, run.to, run.count);
        run = { from: sourceRow, to: row[t], count: 1 };
      }
    } else if (found >= 0) {
      const source = previous!.grouped;
      const sourceRow = previous!.templates.row[found];
      copyItemKeys(source, sourceRow, target, row[t]);
      copyMatrix(source.worldFromObject, sourceRow, target.worldFromObject, row[t]);
    } else {
      let at = row[t];
      if (target === aside) {
        at = asideRows.push(row[t]) - 1;
        if (at === aside.count) target = aside = resizeSceneItems(aside, aside.count * 2);
      }
      // The parser accepts only the table's choices for `type`.
      scan.writeRow(SHAPE_INDEX.get(scan.shapeName!)!, target, at);
      scan.writePlacement(localFromObject);
      copyMatrix(localFromObject, 0, target.worldFromObject, at);
      if (ownCopy) invertInto(target.objectFromWorld, at, localFromObject);
    }
  }
  if (run.count > 0) runs.push(run.from, run.to, run.count);
  let mentioned = 0;
  for (let t = 0; t < blocks.length; t++) mentioned |= mentions[t];
  const templates: ItemTemplates = { count: blocks.length, blocks, blockIndex, groupId, portalId, mentions, mentioned, row };
  const count = Math.min(ungroupedCount, MAX_DRAWN_ITEMS);
  const ungroupedRows = ungrouped
    ? ungroupedCount === ungrouped.count ? ungrouped : resizeSceneItems(ungrouped, count)
    : assembleRows(previous!.items, runs, aside, asideRows, count);
  return { templates, ungrouped: ungroupedRows, grouped, templatesByGroup, ungroupedCount, reused };
}

/**
 * The columns `compile` writes for every drawn row, whatever the rows it was given hold: a
 * compile that shares the last one's columns gives itself new ones of these.
 */
const WRITTEN_BY_COMPILE = new Set<keyof SceneItems>(['texture', 'portalPartner', 'mesh', 'sourceBlock', 'groupBlock']);

/**
 * The `count` ungrouped rows of a compile from the last compile's `items`: rows copied as `runs`
 * say, and row `asideRows[a]` from row a of `aside`. When every copied row stays where it was and
 * few were read again (an edit), the last compile's columns are shared as they are, and only a
 * column that a row read again changes is copied (the last scene's columns are never written):
 * an edit of one colour copies the colour columns, not the whole scene.
 */
function assembleRows(items: SceneItems, runs: readonly number[], aside: SceneItems, asideRows: readonly number[], count: number): SceneItems {
  let inPlace = count <= items.count && asideRows.length <= count / 8;
  for (let r = 0; inPlace && r < runs.length; r += 3) inPlace = runs[r] === runs[r + 1];
  if (!inPlace) {
    const rows = newSceneItems(count);
    for (let r = 0; r < runs.length; r += 3) copySceneItemRows(items, runs[r], rows, runs[r + 1], runs[r + 2]);
    // Rows read again lie mostly in runs (a pasted stretch of blocks), each copied at once.
    for (let from = 0, n = 1; from < asideRows.length; from += n, n = 1) {
      while (from + n < asideRows.length && asideRows[from + n] === asideRows[from] + n) n++;
      copySceneItemRows(aside, from, rows, asideRows[from], n);
    }
    return rows;
  }
  const take = <Column extends ItemColumn>(name: keyof SceneItems): Column => {
    const column = items[name] as Column;
    const width = column.length / items.count;
    if (WRITTEN_BY_COMPILE.has(name)) return new (column.constructor as new (length: number) => Column)(count * width);
    const asideColumn = aside[name] as Column;
    const [asideBytes, lastBytes] = [bytesOf(asideColumn), bytesOf(column)];
    const rowBytes = width * column.BYTES_PER_ELEMENT;
    let own: Column | null = null;
    for (let from = 0; from < asideRows.length; from++) {
      const to = asideRows[from];
      if (!own && sameBytes(asideBytes, from * rowBytes, lastBytes, to * rowBytes, rowBytes)) continue;
      own ??= column.slice(0, count * width) as Column;
      own.set(asideColumn.subarray(from * width, from * width + width) as never, to * width);
    }
    return own ?? (count === items.count ? column : (column.subarray(0, count * width) as Column));
  };
  return sceneItemsOf(count, { f64: take<Float64Array>, i32: take<Int32Array>, u8: take<Uint8Array> });
}

/** The bytes of a column, to compare rows bit for bit (−0 and NaN as they are). */
const bytesOf = (column: ItemColumn) => new Uint8Array(column.buffer, column.byteOffset, column.byteLength);

/** Whether bytes [a, a + n) of `first` and [b, b + n) of `second` are the same. */
function sameBytes(first: Uint8Array, a: number, second: Uint8Array, b: number, n: number): boolean {
  for (let i = 0; i < n; i++) if (first[a + i] !== second[b + i]) return false;
  return true;
}
