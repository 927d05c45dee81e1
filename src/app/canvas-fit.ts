/**
 * How the render is shown in its pane: scaled to fit (the default; enlarged pixels stay square
 * and sharp, `image-rendering: pixelated`), or pixel for pixel (`1:1`, one image pixel per device
 * pixel, the pane scrolling when the image is larger), or zoomed (`2×`, `4×`: each image pixel
 * 2×2 or 4×4 device pixels, the pane scrolling and the zoomed image panned by dragging with the
 * right button, see canvas-zoom.ts). Either way the whole image is reachable and its aspect ratio kept. The canvas's own size (its `width`/`height`, set by each render) is
 * watched, as is the pane's, so nothing else needs to tell this module when either changes.
 */

/** How the image is shown: fitted, pixel for pixel, or 2 or 4 device pixels per image pixel. */
export type CanvasScale = 'fit' | 'actual' | 'zoom2' | 'zoom4';

/** Device pixels per image pixel of each scale that is not `fit`. */
const DEVICE_PIXELS: Record<Exclude<CanvasScale, 'fit'>, number> = { actual: 1, zoom2: 2, zoom4: 4 };

export class CanvasFit {
  private scale: CanvasScale = 'fit';

  constructor(
    private readonly canvas: HTMLCanvasElement,
    private readonly frame: HTMLElement,
  ) {
    new ResizeObserver(() => this.layout()).observe(frame);
    new MutationObserver(() => this.layout()).observe(canvas, { attributes: true, attributeFilter: ['width', 'height'] });
    this.layout();
  }

  get mode(): CanvasScale {
    return this.scale;
  }

  set mode(scale: CanvasScale) {
    this.scale = scale;
    this.frame.dataset.scale = scale;
    this.layout();
  }

  private layout(): void {
    const { width, height } = this.canvas;
    if (width === 0 || height === 0) return;
    let shownWidth: number;
    let shownHeight: number;
    if (this.scale !== 'fit') {
      const ratio = (globalThis.devicePixelRatio || 1) / DEVICE_PIXELS[this.scale];
      shownWidth = width / ratio;
      shownHeight = height / ratio;
    } else {
      const style = getComputedStyle(this.frame);
      const room = {
        width: this.frame.clientWidth - parseFloat(style.paddingLeft) - parseFloat(style.paddingRight),
        height: this.frame.clientHeight - parseFloat(style.paddingTop) - parseFloat(style.paddingBottom),
      };
      const scale = Math.min(room.width / width, room.height / height);
      if (!(scale > 0)) return;
      // Whole CSS pixels, rounded down, so the scaled image never spills out of its pane.
      shownWidth = Math.max(1, Math.floor(width * scale));
      shownHeight = Math.max(1, Math.floor(height * scale));
    }
    this.canvas.style.width = `${shownWidth}px`;
    this.canvas.style.height = `${shownHeight}px`;
  }
}
