/**
 * The reverse of picking: the items of the block at the editor's cursor, outlined (a contour and
 * a halo around them, nothing over them) on a canvas laid over the render (`canvas#pick-overlay`),
 * from the per-pixel item ids the trace workers sent with the render's tiles. The render's own
 * pixels are never touched, so Save PNG saves the render only.
 */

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
/** The contour's colour and the halo's (RGBA bytes). */
const CONTOUR = [255, 216, 74, 255] as const;
const HALO = [12, 14, 20, 220] as const;

/** A colour as the 32-bit word of an `ImageData` pixel on this machine's byte order. */
function pixelWord(rgba: readonly number[]): number {
  return new Uint32Array(new Uint8Array(rgba).buffer)[0];
}

/** Not within `CONTOUR_WIDTH + HALO_WIDTH` pixels of an outlined item. */
const FAR = 255;

export class ItemOutline {
  private readonly context: CanvasRenderingContext2D;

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
    if (this.overlay.width !== width || this.overlay.height !== height) {
      this.overlay.width = width;
      this.overlay.height = height;
    }
    // Each pixel's distance in rings (8-neighbour steps) from the outlined items: 0 on them.
    const rings = new Uint8Array(width * height).fill(FAR);
    for (let at = 0; at < rings.length; at++) {
      const id = ids[at];
      if (id >= 0 && outlined[id] === 1) rings[at] = 0;
    }
    for (let ring = 1; ring <= CONTOUR_WIDTH + HALO_WIDTH; ring++) {
      for (let y = 0; y < height; y++) {
        for (let x = 0; x < width; x++) {
          const at = y * width + x;
          if (rings[at] !== FAR || !touchesRing(rings, width, height, x, y, ring - 1)) continue;
          rings[at] = ring;
        }
      }
    }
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
  }

  hide(): void {
    this.overlay.hidden = true;
  }
}

/** Whether a pixel among the 8 around (x, y) is in ring `ring`. */
function touchesRing(rings: Uint8Array, width: number, height: number, x: number, y: number, ring: number): boolean {
  for (let dy = -1; dy <= 1; dy++) {
    const row = y + dy;
    if (row < 0 || row >= height) continue;
    for (let dx = -1; dx <= 1; dx++) {
      const column = x + dx;
      if (column < 0 || column >= width || (dx === 0 && dy === 0)) continue;
      if (rings[row * width + column] === ring) return true;
    }
  }
  return false;
}
