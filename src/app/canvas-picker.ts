/**
 * The image points into the text, and back: a click on the canvas selects the block of the item
 * under the pointer (through the tracer's own camera ray, `probeItem`, on the packed scene the
 * canvas shows), hovering names that item in the status line, and while the editor's cursor is in
 * an item block (or a group block) the items it drew are outlined over the image, from the
 * finished render's item ids. The scene's pick map says which blocks drew each item, at the
 * offsets of the revision rendered; edits made since are mapped through.
 */

import type { ChangeDesc, Text } from '@codemirror/state';
import { SHAPE_TYPES, type PickMap } from '../scene-lang/index.ts';
import { imageSize, probeItem, type PackedScene, type PixelItemIds } from '../tracer/index.ts';
import type { ItemOutline } from './item-outline.ts';
import type { RenderStatus } from './render-status.ts';
import { afterNextFrame } from './after-frame.ts';

/** A rendered scene as picking needs it: its packed scene, its pick map, and the revision of the text it is of. */
export interface PickableScene {
  readonly revision: number;
  readonly packed: PackedScene;
  readonly pickMap: PickMap;
}

/** What the picker moves in the editor. */
export interface PickEditor {
  readonly doc: Text;
  /** The main cursor's position. */
  readonly cursor: number;
  /** Selects `from`–`to` with the cursor at `from`, scrolled into view. */
  selectFromStart(from: number, to: number): void;
}

/** Milliseconds between two hover probes: the pointer moves far more often than anyone reads. */
const HOVER_INTERVAL_MS = 80;

/** The item a pick found, its blocks' offsets in the current text. */
export interface PickedItem {
  readonly shape: string;
  readonly from: number;
  readonly to: number;
  /** The offset of the group block that drew it, or −1. */
  readonly groupFrom: number;
}

export class CanvasPicker {
  private scene: PickableScene | null = null;
  /** The edits after revisions, oldest first: those after the shown scene's map its offsets into the text. */
  private edits: { readonly revision: number; readonly changes: ChangeDesc }[] = [];
  private hoverTimer: ReturnType<typeof setTimeout> | null = null;
  private pointer: { readonly clientX: number; readonly clientY: number } | null = null;
  /** The finished render's item per pixel, null while the canvas shows a render still running. */
  private pixels: PixelItemIds | null = null;
  /** The block (of the shown scene's text) whose items are outlined, or −1. */
  private outlinedBlock = -1;
  private outlineWaits = false;
  /** The revision of the last finished render of this text (Infinity: none). */
  private finishedRevision = Infinity;

  constructor(
    private readonly canvas: HTMLCanvasElement,
    private readonly editor: PickEditor,
    private readonly status: RenderStatus,
    private readonly outline: ItemOutline,
  ) {
    canvas.addEventListener('click', (event) => this.pick(event));
    canvas.addEventListener('pointermove', (event) => {
      this.pointer = { clientX: event.clientX, clientY: event.clientY };
      this.hoverTimer ??= setTimeout(() => {
        this.hoverTimer = null;
        const pixel = this.pointer && this.pixelAt(this.pointer);
        this.status.hovered(pixel ? this.describe(this.itemAt(pixel.x, pixel.y)) : null);
      }, HOVER_INTERVAL_MS);
    });
    canvas.addEventListener('pointerleave', () => {
      this.pointer = null;
      this.status.hovered(null);
    });
  }

  /** The scene now on the canvas (a render of it started). */
  show(scene: PickableScene): void {
    this.scene = scene;
    // The edits since the last finished render stay too: its image may be put back (`restored`).
    const oldest = Math.min(scene.revision, this.finishedRevision);
    this.edits = this.edits.filter((edit) => edit.revision > oldest);
    this.setPixels(null);
  }

  /** The render of the scene shown is done: what each pixel shows, for outlining. */
  rendered(pixels: PixelItemIds): void {
    if (this.scene) this.finishedRevision = this.scene.revision;
    this.setPixels(pixels);
  }

  /** The canvas shows the last finished render again (`scene`, its item ids `pixels`). */
  restored(scene: PickableScene, pixels: PixelItemIds): void {
    this.scene = scene;
    this.setPixels(pixels);
  }

  /** Another document is shown: nothing on the canvas is of its text until it renders. */
  clear(): void {
    this.scene = null;
    this.edits = [];
    this.finishedRevision = Infinity;
    this.setPixels(null);
    // What was picked is of the text left: its "Picked:" line goes with it.
    this.status.picked(undefined, '');
  }

  /**
   * The editor's cursor moved: outline what its block drew, once per frame at most, after the
   * frame that shows the move (a keystroke's frame need not wait for the outline: after-frame.ts).
   */
  cursorMoved(): void {
    if (this.outlineWaits) return;
    this.outlineWaits = true;
    afterNextFrame(() => {
      this.outlineWaits = false;
      this.outlineAtCursor();
    });
  }

  private setPixels(pixels: PixelItemIds | null): void {
    this.pixels = pixels;
    // The outline drawn was of the image replaced: hidden now, drawn again for the new one.
    this.outlinedBlock = -1;
    this.outline.hide();
    this.outlineAtCursor();
  }

  /** Outlines the items drawn by the block at the cursor, or hides the outline when there are none. */
  private outlineAtCursor(): void {
    const scene = this.scene;
    const pixels = this.pixels;
    const block = scene && pixels ? this.blockAt(this.toShownText(this.editor.cursor)) : -1;
    if (block === this.outlinedBlock) return;
    this.outlinedBlock = block;
    if (block < 0) {
      this.outline.hide();
      return;
    }
    const map = scene!.pickMap;
    // An item block draws its own item and, as a template, every group copy of it; a group block its copies.
    const outlined = new Uint8Array(map.itemBlock.length);
    let any = false;
    for (let i = 0; i < outlined.length; i++) {
      if (map.itemBlock[i] !== block && map.groupBlock[i] !== block) continue;
      outlined[i] = 1;
      any = true;
    }
    if (any) this.outline.show(pixels!, outlined);
    else this.outline.hide();
  }

  /** The index of the block of the shown scene's text that holds `offset` (its ends included), or −1. */
  private blockAt(offset: number): number {
    const { blockFrom, blockTo } = this.scene!.pickMap;
    // The last block starting at or before the offset (blocks are in text order and do not nest).
    let low = 0, high = blockFrom.length - 1, found = -1;
    while (low <= high) {
      const middle = (low + high) >> 1;
      if (blockFrom[middle] <= offset) {
        found = middle;
        low = middle + 1;
      } else {
        high = middle - 1;
      }
    }
    return found >= 0 && offset <= blockTo[found] ? found : -1;
  }

  /** Maps an offset of the current text back to the shown scene's text. */
  private toShownText(offset: number): number {
    const mapping = this.mappingToCurrent();
    return mapping ? mapping.invertedDesc.mapPos(offset, -1) : offset;
  }

  /** The text became `revision` by `changes`. */
  edited(revision: number, changes: ChangeDesc): void {
    this.edits.push({ revision, changes });
  }

  /** Maps offsets of the shown scene's text to the current text. */
  private mappingToCurrent(): ChangeDesc | null {
    let mapping: ChangeDesc | null = null;
    for (const edit of this.edits) mapping = mapping ? mapping.composeDesc(edit.changes) : edit.changes;
    return mapping;
  }

  /** The pixel of the shown scene's image under a pointer position, or null when it is not over one. */
  private pixelAt(pointer: { readonly clientX: number; readonly clientY: number }): { x: number; y: number } | null {
    const scene = this.scene;
    if (!scene) return null;
    const { width, height } = imageSize(scene.packed);
    const canvas = this.canvas;
    // The canvas still shows an image of another size until the new render's first pass.
    if (canvas.width !== width || canvas.height !== height) return null;
    // The canvas is scaled to fit its pane: CSS pixels on screen → pixels of the image.
    const shown = canvas.getBoundingClientRect();
    if (shown.width === 0 || shown.height === 0) return null;
    const x = Math.floor(((pointer.clientX - shown.left) * width) / shown.width);
    const y = Math.floor(((pointer.clientY - shown.top) * height) / shown.height);
    return x < 0 || y < 0 || x >= width || y >= height ? null : { x, y };
  }

  /** The item pixel (x, y) of the shown scene shows, or null for the background. */
  private itemAt(x: number, y: number): PickedItem | null {
    const item = probeItem(this.scene!.packed, x, y);
    return item < 0 ? null : this.blocksOf(item);
  }

  /** The scene now on the canvas, or null (the camera and item gestures probe it). */
  get shownScene(): PickableScene | null {
    return this.scene;
  }

  /** The blocks that drew item `item` of the shown scene, at their offsets in the current text. */
  blocksOf(item: number): PickedItem {
    const scene = this.scene!;
    const map = scene.pickMap;
    const block = map.itemBlock[item];
    const group = map.groupBlock[item];
    const mapping = this.mappingToCurrent();
    const current = (offset: number, assoc: -1 | 1) => (mapping ? mapping.mapPos(offset, assoc) : offset);
    return {
      shape: SHAPE_TYPES[map.shape[item]],
      from: current(map.blockFrom[block], 1),
      to: current(map.blockTo[block], -1),
      groupFrom: group < 0 ? -1 : current(map.blockFrom[group], 1),
    };
  }

  private lineOf(offset: number): number {
    return this.editor.doc.lineAt(Math.min(offset, this.editor.doc.length)).number;
  }

  private describe(picked: PickedItem | null): string {
    if (!picked) return 'Background: no item here';
    const group = picked.groupFrom < 0 ? '' : `, drawn by the group at line ${this.lineOf(picked.groupFrom)}`;
    return `${picked.shape} · item at line ${this.lineOf(picked.from)}${group}`;
  }

  private pick(event: MouseEvent): void {
    const pixel = this.pixelAt(event);
    if (!pixel) return;
    const picked = this.itemAt(pixel.x, pixel.y);
    if (!picked) {
      this.status.picked(null, 'Background: no item here');
      return;
    }
    this.editor.selectFromStart(picked.from, picked.to);
    this.status.picked(this.lineOf(picked.from), `Picked: ${this.describe(picked)}`);
  }
}
