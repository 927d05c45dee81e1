/**
 * Which item a pixel of the image shows: the item the camera ray of the pixel's picked sample hits
 * first. The same camera and nearest-hit search as the traced image, one ray, no shading.
 */

import { supersampling, type PackedScene } from './packed-scene.ts';
import { TileRenderer } from './render-tile.ts';

/**
 * The buffer sample that stands for pixel (x, y) when picking: with u×u samples per pixel
 * (`highdef u`, u > 1), the pixel's top-left one; with one sample spread over 1/u pixels, the one
 * sample that covers it. Its first ray (`TileRenderer.aimFirstRay`: the corner ray, or the
 * first the sampling strategy places) is what both picking and the item-id buffer read.
 */
export function pickedSample(u: number, x: number, y: number): { x: number; y: number } {
  return { x: pickedCoordinate(u, x), y: pickedCoordinate(u, y) };
}

/** `pickedSample` along one axis: the buffer coordinate of the sample picked for pixel coordinate `p`. */
export function pickedCoordinate(u: number, p: number): number {
  return Math.floor(p * u);
}

/**
 * The index of the drawn item (ungrouped items, then group copies, as `drawnItemCount` counts
 * them) that pixel (x, y) of the shown image shows, or −1 for the background.
 */
export function probeItem(packed: PackedScene, x: number, y: number): number {
  const sample = pickedSample(supersampling(packed), x, y);
  const renderer = new TileRenderer(packed);
  renderer.aimFirstRay(sample.x, sample.y);
  const ray = renderer.tracer.cameraRay;
  return renderer.tracer.probe(ray[0], ray[1], ray[2], ray[3], ray[4], ray[5])?.item ?? -1;
}
