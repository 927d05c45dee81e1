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

/** The buffers of a pick map, to transfer with it. */
export function pickMapBuffers(map: PickMap): ArrayBuffer[] {
  return [map.itemBlock.buffer, map.groupBlock.buffer, map.shape.buffer, map.blockFrom.buffer, map.blockTo.buffer] as ArrayBuffer[];
}
