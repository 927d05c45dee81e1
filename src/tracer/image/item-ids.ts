/**
 * The item each pixel of the shown image shows, assembled from the item ids the tile tracers
 * write beside the colours: a pixel takes the id of its picked sample (`pickedSample`: for u×u
 * samples per pixel, the top-left one; for a sample spread over 1/u pixels, that sample), the
 * very ray `probeItem` traces for it. Every sample is traced once over the passes, so after the
 * last tile every pixel holds the id of the final image, whatever order tiles came in.
 */

import { forEachSample, type Tile } from '../passes.ts';
import { pickedCoordinate } from '../kernel/pick.ts';

/** An id before any tile painted the pixel's sample. */
export const NO_ID_YET = -2;

export class PixelItemIds {
  /** Per pixel, row by row: the drawn item's index, −1 for the background, `NO_ID_YET` before its sample came. */
  readonly ids: Int32Array;

  /**
   * `firstPixel` of every buffer column and row (one past the last too), made once: a render
   * paints every sample through them on the page's thread, which the workers share two cores with.
   */
  private readonly firstPixelX: Int32Array;
  private readonly firstPixelY: Int32Array;

  constructor(
    readonly width: number,
    readonly height: number,
    /** `highdef u`: samples per pixel along each axis, or (u < 1) pixels per sample inverted. */
    readonly supersample: number,
    /** Where the ids live (memory shared with trace workers: `SharedFrame`), as they are; by default fresh, all `NO_ID_YET`. */
    ids?: Int32Array,
  ) {
    if (ids && ids.length !== width * height) throw new Error(`item ids of ${width}×${height} pixels were given storage of ${ids.length}`);
    this.ids = ids ?? new Int32Array(width * height).fill(NO_ID_YET);
    this.firstPixelX = this.firstPixels(width);
    this.firstPixelY = this.firstPixels(height);
  }

  /** `firstPixel(s)` for every buffer coordinate s of an axis of `pixels` pixels, and one past. */
  private firstPixels(pixels: number): Int32Array {
    const samples = Math.ceil(pixels * this.supersample) + 1;
    const table = new Int32Array(samples + 1);
    for (let s = 0; s <= samples; s++) table[s] = Math.min(pixels, this.firstPixel(s));
    return table;
  }

  /** Forgets every id, for another render of the same size. */
  clear(): void {
    this.ids.fill(NO_ID_YET);
  }

  /** Takes the ids of a tile's samples (in `forEachSample` order) for the pixels they are picked for. */
  paintTile(tile: Tile, sampleIds: Int32Array): void {
    const { width, ids, firstPixelX, firstPixelY } = this;
    let i = 0;
    forEachSample(tile, (sx, sy) => {
      const id = sampleIds[i++];
      const x0 = firstPixelX[sx], x1 = firstPixelX[sx + 1];
      const y1 = firstPixelY[sy + 1];
      for (let py = firstPixelY[sy]; py < y1; py++) {
        for (let px = x0; px < x1; px++) ids[py * width + px] = id;
      }
    });
  }

  /**
   * The first pixel coordinate whose picked sample is at or past buffer coordinate `s`: pixels
   * [firstPixel(s), firstPixel(s + 1)) pick sample s. Found from s/u and corrected with
   * `pickedCoordinate` itself, so rounding cannot make the two disagree.
   */
  private firstPixel(s: number): number {
    const u = this.supersample;
    let p = Math.max(0, Math.ceil(s / u));
    while (p > 0 && pickedCoordinate(u, p - 1) >= s) p--;
    while (pickedCoordinate(u, p) < s) p++;
    return p;
  }
}
