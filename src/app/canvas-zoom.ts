/**
 * The zoom buttons beside **1:1**: **2×** and **4×** show each image pixel as 2×2 or 4×4 device
 * pixels (pressed again, back to fit). A zoomed image larger than its pane scrolls, and a drag
 * with the right button pans it (the left button and the wheel are the camera's). Each button
 * carries `aria-pressed`; **1:1** keeps its own wiring in main.ts and is unpressed by these.
 */

import type { CanvasFit, CanvasScale } from './canvas-fit.ts';
import './canvas-zoom.css';

/** Wires the zoom buttons (`button[data-zoom]`, whose value is a `CanvasScale`) to the fit. */
export function attachCanvasZoom(fit: CanvasFit, frame: HTMLElement, buttons: readonly HTMLButtonElement[], actualSize: HTMLButtonElement): void {
  const show = () => {
    for (const button of buttons) button.setAttribute('aria-pressed', String(fit.mode === button.dataset.zoom));
    actualSize.setAttribute('aria-pressed', String(fit.mode === 'actual'));
  };
  for (const button of buttons) {
    button.addEventListener('click', () => {
      const scale = button.dataset.zoom as CanvasScale;
      const centre = { x: (frame.scrollLeft + frame.clientWidth / 2) / Math.max(frame.scrollWidth, 1), y: (frame.scrollTop + frame.clientHeight / 2) / Math.max(frame.scrollHeight, 1) };
      fit.mode = fit.mode === scale ? 'fit' : scale;
      // Keep the middle of the view in the middle.
      frame.scrollLeft = centre.x * frame.scrollWidth - frame.clientWidth / 2;
      frame.scrollTop = centre.y * frame.scrollHeight - frame.clientHeight / 2;
      show();
    });
  }
  actualSize.addEventListener('click', show);
  // The right button pans a zoomed image (the pane's scroll position).
  let panning: { x: number; y: number; left: number; top: number } | null = null;
  frame.addEventListener('pointerdown', (event) => {
    if (event.button !== 2 || fit.mode === 'fit') return;
    panning = { x: event.clientX, y: event.clientY, left: frame.scrollLeft, top: frame.scrollTop };
    frame.setPointerCapture?.(event.pointerId);
    frame.dataset.panning = '';
  });
  frame.addEventListener('pointermove', (event) => {
    if (!panning) return;
    frame.scrollLeft = panning.left - (event.clientX - panning.x);
    frame.scrollTop = panning.top - (event.clientY - panning.y);
  });
  const stop = () => {
    panning = null;
    delete frame.dataset.panning;
  };
  frame.addEventListener('pointerup', stop);
  frame.addEventListener('pointercancel', stop);
  frame.addEventListener('contextmenu', (event) => fit.mode !== 'fit' && event.preventDefault());
}
