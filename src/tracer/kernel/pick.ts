/**
 * Which item a pixel of the image shows: the item the camera ray of the pixel's picked sample hits
 * first. The kernel's own camera and nearest-hit search (`KernelProbe`), one ray, no shading.
 */

import { KernelProbe, type Probe } from './probe.ts';
import { supersampling, type PackedScene } from '../pack/packed-scene.ts';

/**
 * The buffer sample that stands for pixel (x, y) when picking: with u×u samples per pixel
 * (`highdef u`, u > 1), the pixel's top-left one; with one sample spread over 1/u pixels, the one
 * sample that covers it. Its first ray (`KernelProbe.firstRay`: the corner ray, or the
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
 * The kernel probe of each packed scene picked in, made on its first pick: hovering picks at
 * every pointer move, and a probe costs a kernel instance (and, for a scene not in shared memory,
 * a copy of it). It goes with the packed scene.
 */
const probes = new WeakMap<PackedScene, KernelProbe>();

/**
 * The index of the drawn item (ungrouped items, then group copies, as `drawnItemCount` counts
 * them) that pixel (x, y) of the shown image shows, or −1 for the background.
 */
export function probeItem(packed: PackedScene, x: number, y: number): number {
  return probePixel(packed, x, y)?.item ?? -1;
}

/** The nearest hit of the ray `probeItem` traces for pixel (x, y) (its item, world point, distance), or null for the background. */
export function probePixel(packed: PackedScene, x: number, y: number): Probe | null {
  const sample = pickedSample(supersampling(packed), x, y);
  let probe = probes.get(packed);
  if (!probe) {
    probe = new KernelProbe(packed);
    probes.set(packed, probe);
  }
  const ray = probe.firstRay(sample.x, sample.y);
  return probe.probe(...ray);
}
