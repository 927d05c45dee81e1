/**
 * The reverse of picking: the items of the block at the editor's cursor, outlined on a canvas laid
 * over the render (`canvas#pick-overlay`), from the per-pixel item ids the trace workers sent
 * with the render's tiles. The render's own pixels are never touched, so Save PNG saves the
 * render only.
 */

import type { PixelItemIds } from '../tracer/index.ts';

/** The outline's colour, and the tint over the inside of the items outlined (RGBA bytes). */
const EDGE = [255, 216, 74, 255] as const;
const INSIDE = [255, 216, 74, 64] as const;

/** A colour as the 32-bit word of an `ImageData` pixel on this machine's byte order. */
function pixelWord(rgba: readonly number[]): number {
  return new Uint32Array(new Uint8Array(rgba).buffer)[0];
}

export class ItemOutline {
  private readonly context: CanvasRenderingContext2D;

  constructor(private readonly overlay: HTMLCanvasElement) {
    const context = overlay.getContext('2d');
    if (!context) throw new Error('the browser gave no 2D context for the outline overlay');
    this.context = context;
  }

  /** Outlines the pixels whose item `outlined` marks (1 per drawn item index). */
  show(pixels: PixelItemIds, outlined: Uint8Array): void {
    const { width, height, ids } = pixels;
    if (this.overlay.width !== width || this.overlay.height !== height) {
      this.overlay.width = width;
      this.overlay.height = height;
    }
    const image = this.context.createImageData(width, height);
    const words = new Uint32Array(image.data.buffer);
    const edge = pixelWord(EDGE);
    const inside = pixelWord(INSIDE);
    const marked = (at: number) => {
      const id = ids[at];
      return id >= 0 && outlined[id] === 1;
    };
    for (let y = 0; y < height; y++) {
      for (let x = 0; x < width; x++) {
        const at = y * width + x;
        if (!marked(at)) continue;
        // On the edge when a 4-neighbour shows something else (or the image ends).
        const onEdge = x === 0 || y === 0 || x === width - 1 || y === height - 1 || !marked(at - 1) || !marked(at + 1) || !marked(at - width) || !marked(at + width);
        words[at] = onEdge ? edge : inside;
      }
    }
    this.context.putImageData(image, 0, 0);
    this.overlay.hidden = false;
  }

  hide(): void {
    this.overlay.hidden = true;
  }
}
