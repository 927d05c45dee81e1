/**
 * The reverse of picking: the items of the block at the editor's cursor, outlined (a contour and
 * a halo around them, nothing over them) on a canvas laid over the render (`canvas#pick-overlay`),
 * from the per-pixel item ids the trace workers sent with the render's tiles. The render's own
 * pixels are never touched, so Save PNG saves the render only.
 */

import { sameNumbers } from '../scene-lang/index.ts';
import type { PixelItemIds } from '../tracer/index.ts';

/**
 * The contour, in pixels of the image: a ring this wide around the items, outside them, so that
 * every pixel of an item keeps the render's own colour (the user edits colours with the cursor in
 * the item's block, and must see them true), then a halo ring of a contrasting colour outside it,
 * so the contour stands out on light and dark backgrounds alike. Two pixels of contour survive a
 * canvas fitted smaller than the image, where a one-pixel line could be dropped by the scaling.
 */
const CONTOUR_WIDTH = 2;
const HALO_WIDTH = 1;
/** How far from the items the outline reaches, in rings. */
export const OUTLINE_RINGS = CONTOUR_WIDTH + HALO_WIDTH;
/** The contour's colour and the halo's (RGBA bytes). */
const CONTOUR = [255, 216, 74, 255] as const;
const HALO = [12, 14, 20, 220] as const;

/** A colour as the 32-bit word of an `ImageData` pixel on this machine's byte order. */
function pixelWord(rgba: readonly number[]): number {
  return new Uint32Array(new Uint8Array(rgba).buffer)[0];
}

/** Not within `OUTLINE_RINGS` pixels of an outlined item. */
export const FAR = 255;

export class ItemOutline {
  private readonly context: CanvasRenderingContext2D;
  /**
   * The ids and marks the overlay holds the outline of. A render that ends on the same ids (the
   * same geometry: Ray Trace again, a colour edited with the cursor in its block) shows the same
   * outline, and comparing them costs a fraction of working it out again (1024×768: about a
   * millisecond against tens, on the page's thread right after each render).
   */
  private drawnIds = new Int32Array(0);
  private drawnOutlined = new Uint8Array(0);
  private drawnWidth = 0;

  constructor(private readonly overlay: HTMLCanvasElement) {
    const context = overlay.getContext('2d');
    if (!context) throw new Error('the browser gave no 2D context for the outline overlay');
    this.context = context;
  }

  /**
   * Outlines the pixels whose item `outlined` marks (1 per drawn item index): a contour and a
   * halo drawn around them, never over them.
   */
  show(pixels: PixelItemIds, outlined: Uint8Array): void {
    const { width, height, ids } = pixels;
    if (this.overlay.width === width && this.overlay.height === height && this.drawnWidth === width && sameNumbers(this.drawnIds, ids) && sameNumbers(this.drawnOutlined, outlined)) {
      this.overlay.hidden = false;
      return;
    }
    if (this.overlay.width !== width || this.overlay.height !== height) {
      this.overlay.width = width;
      this.overlay.height = height;
    }
    const rings = outlineRings(ids, width, height, outlined);
    const image = this.context.createImageData(width, height);
    const words = new Uint32Array(image.data.buffer);
    const contour = pixelWord(CONTOUR);
    const halo = pixelWord(HALO);
    for (let at = 0; at < rings.length; at++) {
      const ring = rings[at];
      if (ring === 0 || ring === FAR) continue;
      words[at] = ring <= CONTOUR_WIDTH ? contour : halo;
    }
    this.context.putImageData(image, 0, 0);
    this.overlay.hidden = false;
    if (this.drawnIds.length !== ids.length) this.drawnIds = new Int32Array(ids.length);
    this.drawnIds.set(ids);
    this.drawnOutlined = outlined.slice();
    this.drawnWidth = width;
  }

  hide(): void {
    this.overlay.hidden = true;
  }
}

/**
 * Each pixel's distance in rings (8-neighbour steps, which is the Chebyshev distance) from the
 * pixels whose item `outlined` marks: 0 on them, up to `OUTLINE_RINGS`, `FAR` beyond. Worked out
 * along each row and then across rows (the distance is the least, over the rows within reach, of
 * the larger of the row step and the distance along that row), in tight loops over rows that
 * skip those with nothing outlined: it runs after every render whose cursor is in an item's
 * block, on the page's thread.
 */
export function outlineRings(ids: Int32Array, width: number, height: number, outlined: Uint8Array): Uint8Array {
  // Along each row: the distance to the nearest outlined pixel of that row, or FAR past OUTLINE_RINGS.
  const along = new Uint8Array(width * height).fill(FAR);
  /** Rows with an outlined pixel (the others are FAR all along). */
  const near = new Uint8Array(height);
  for (let y = 0; y < height; y++) {
    const row = y * width;
    let last = -FAR;
    for (let x = 0; x < width; x++) {
      const id = ids[row + x];
      if (id >= 0 && outlined[id] === 1) last = x;
      if (x - last <= OUTLINE_RINGS) along[row + x] = x - last;
    }
    if (last < 0) continue;
    near[y] = 1;
    last = FAR + width;
    for (let x = width - 1; x >= 0; x--) {
      if (along[row + x] === 0) last = x;
      else if (last - x <= OUTLINE_RINGS && last - x < along[row + x]) along[row + x] = last - x;
    }
  }
  // Then across rows: each row of rings is the least, over the rows within reach (those with an
  // outlined pixel near), of the larger of the row step and that row's distances.
  const rings = new Uint8Array(width * height).fill(FAR);
  for (let other = 0; other < height; other++) {
    if (!near[other]) continue;
    const source = other * width;
    for (let y = Math.max(0, other - OUTLINE_RINGS); y <= Math.min(height - 1, other + OUTLINE_RINGS); y++) {
      const step = Math.abs(other - y);
      const target = y * width;
      for (let x = 0; x < width; x++) {
        let ring = along[source + x];
        if (ring < step) ring = step;
        if (ring < rings[target + x]) rings[target + x] = ring;
      }
    }
  }
  return rings;
}
