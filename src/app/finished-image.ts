/**
 * The last finished image of the scene being edited, kept aside, so that a render that cannot
 * finish (refused for errors, failed) never leaves on the canvas a tear of the renders that Live
 * interrupted before it: their partial passes, one over the other. It is put back instead, with
 * the scene and item ids it was rendered from, so picking and outlining go on matching it.
 */

import type { PixelItemIds } from '../tracer/index.ts';
import type { PickableScene } from './canvas-picker.ts';

/** A finished render: its scene and what each of its pixels shows. */
export interface FinishedRender {
  readonly scene: PickableScene;
  readonly itemIds: PixelItemIds;
}

export class FinishedImage {
  private readonly copy = document.createElement('canvas');
  private kept: (FinishedRender & { readonly sceneKey: string }) | null = null;
  /** Whether a render has painted the canvas since the image was kept. */
  private paintedOver = false;

  /** The item ids of the kept render (its buffer must not be reused while it is kept). */
  get itemIds(): PixelItemIds | null {
    return this.kept?.itemIds ?? null;
  }

  /** `canvas` shows the finished render `render` of the document `sceneKey`: kept aside. */
  keep(canvas: HTMLCanvasElement, sceneKey: string, render: FinishedRender): void {
    if (this.copy.width !== canvas.width || this.copy.height !== canvas.height) {
      this.copy.width = canvas.width;
      this.copy.height = canvas.height;
    }
    this.copy.getContext('2d')!.drawImage(canvas, 0, 0);
    this.kept = { ...render, sceneKey };
    this.paintedOver = false;
  }

  /**
   * A render of document `sceneKey` starts painting the canvas; the kept image is of another
   * document (another scene was opened), it is forgotten: nothing of it may come back.
   */
  renderStarts(sceneKey: string): void {
    if (this.kept && this.kept.sceneKey !== sceneKey) this.kept = null;
    this.paintedOver = true;
  }

  /** What the canvas shows now is what the user chose to keep (a Stop): it is not replaced. */
  accept(): void {
    this.paintedOver = false;
  }

  /**
   * Puts the kept image back on `canvas` when a render has painted over it since; returns the
   * render it is of, or null when the canvas is left as it is.
   */
  restore(canvas: HTMLCanvasElement, context: CanvasRenderingContext2D): FinishedRender | null {
    if (!this.kept || !this.paintedOver) return null;
    if (canvas.width !== this.copy.width || canvas.height !== this.copy.height) {
      canvas.width = this.copy.width;
      canvas.height = this.copy.height;
    }
    context.drawImage(this.copy, 0, 0);
    this.paintedOver = false;
    return this.kept;
  }
}
