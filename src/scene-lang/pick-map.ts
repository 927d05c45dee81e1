/**
 * Where in the text each drawn item comes from, for pointing from the image into the text and
 * back: typed arrays only, so the language worker can hand them to the page without a copy.
 */

import type { SceneAst } from './ast.ts';
import type { Scene } from './scene-graph.ts';

export interface PickMap {
  /** Per drawn item (the scene's item order): the index of its item block (a group copy: its template's). */
  readonly itemBlock: Int32Array;
  /** Per drawn item: the index of the group block that drew it, or −1 for an ungrouped item. */
  readonly groupBlock: Int32Array;
  /** Per drawn item: its shape, as an index into `SHAPE_TYPES`. */
  readonly shape: Uint8Array;
  /** Per block of the text: the offset of its name and the offset past its end (its `span`). */
  readonly blockFrom: Int32Array;
  readonly blockTo: Int32Array;
}

/** The pick map of `scene`, compiled from `ast`; read it while the parse's offsets are those of its text. */
export function pickMapOf(scene: Scene, ast: SceneAst): PickMap {
  const blocks = ast.blocks;
  const blockFrom = new Int32Array(blocks.length);
  const blockTo = new Int32Array(blocks.length);
  for (let i = 0; i < blocks.length; i++) {
    blockFrom[i] = blocks[i].span.from;
    blockTo[i] = blocks[i].span.to;
  }
  // Copies: the scene keeps its columns (in buffers it may share with the next revision's scene).
  const items = scene.items;
  return { itemBlock: items.sourceBlock.slice(), groupBlock: items.groupBlock.slice(), shape: items.shape.slice(), blockFrom, blockTo };
}

/** The per-item columns of a pick map: what an edit of a value within an item block leaves as they were. */
type ItemColumns = Pick<PickMap, 'itemBlock' | 'groupBlock' | 'shape'>;

/**
 * A pick map as the language worker sends it: the per-item columns null when they equal those it
 * sent last (`PickMapSender`), which the page then keeps (`PickMapReceiver`). Typing within an
 * item block changes none of them: at 100 000 items they are 0.9 MB a revision that the page's
 * collector would count for nothing.
 */
export type PickMapUpdate = Omit<PickMap, keyof ItemColumns> & { readonly [K in keyof ItemColumns]: PickMap[K] | null };

/** Whether two arrays hold the same numbers (also the page's, for the item outline's redraw). */
export function sameNumbers(a: ArrayLike<number>, b: ArrayLike<number>): boolean {
  if (a.length !== b.length) return false;
  for (let i = 0; i < a.length; i++) if (a[i] !== b[i]) return false;
  return true;
}

/** The language worker's side: a copy of the columns it sent last, to leave out the same again. */
export class PickMapSender {
  private sent: ItemColumns | null = null;

  /** `map` as an update of the last one sent, and the buffers to transfer with it. */
  update(map: PickMap): { readonly update: PickMapUpdate; readonly transfer: ArrayBuffer[] } {
    const last = this.sent;
    const same = last !== null && sameNumbers(last.itemBlock, map.itemBlock) && sameNumbers(last.groupBlock, map.groupBlock) && sameNumbers(last.shape, map.shape);
    const blocks = [map.blockFrom.buffer, map.blockTo.buffer] as ArrayBuffer[];
    if (same) return { update: { ...map, itemBlock: null, groupBlock: null, shape: null }, transfer: blocks };
    // The map's own arrays are handed over with the message; this keeps copies to compare with.
    this.sent = { itemBlock: map.itemBlock.slice(), groupBlock: map.groupBlock.slice(), shape: map.shape.slice() };
    return { update: map, transfer: [map.itemBlock.buffer, map.groupBlock.buffer, map.shape.buffer, ...blocks] as ArrayBuffer[] };
  }
}

/**
 * The page's side: the columns received last, which an update without them keeps. Every update
 * the worker sent must come through here, in order, also those of a render no longer waited for.
 */
export class PickMapReceiver {
  private received: ItemColumns | null = null;

  receive(update: PickMapUpdate): PickMap {
    const { itemBlock, groupBlock, shape } = update;
    if (itemBlock !== null && groupBlock !== null && shape !== null) this.received = { itemBlock, groupBlock, shape };
    else if (this.received === null) throw new Error('a pick map that keeps the columns of one never received');
    return { ...update, ...this.received };
  }
}
