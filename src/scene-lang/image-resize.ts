/**
 * Rendering a scene at another size with the same framing: the one rule the page's Export… and
 * the CLI's `--scale`/`--width` share. Of the scene's keys, three are measured in pixels (see
 * `../shared/docs/scene-format.md`, §2 and §3): `width`, `height` and `distscreen`. A camera ray
 * goes through `(distscreen, (W/2 − x)/u, (H/2 − y)/u)`, so scaling all three by one factor
 * sends the ray of each point of the image in the same direction: the same picture, more pixels.
 * Everything else is in scene units (sizes, checker squares, light discs), in rays per pixel
 * (`highdef`, `samples`) or in colour steps (`sampling_threshold`) and stays as written.
 */

import { MAX_IMAGE_SIDE, MAX_SAMPLING_GRID } from './keys.ts';
import { MAX_TRACED_SAMPLES, TRACED_SAMPLES_LIMIT_TEXT } from './compile-checks.ts';
import { bufferScale, bufferSize, type BufferSizing, type Scene } from './scene-graph.ts';

/** The size asked for: `scale` times the scene's own, or a width (the height follows the aspect). */
export type ImageSize = { readonly scale: number } | { readonly width: number };

/** How to render a scene for an export: its size, and optionally another `highdef u`. */
export interface ImageResize {
  readonly size: ImageSize;
  /**
   * `highdef u` to trace with instead of the scene's own (u×u rays per pixel: a grid of samples
   * for the `corner` strategy, k×k rays per pixel for the others); absent keeps the scene's.
   */
  readonly supersample?: number;
}

/** What the resize reads of a scene. */
export type SizedScene = Pick<Scene, 'width' | 'height' | 'distscreen' | 'supersample' | 'sampling'> & Pick<BufferSizing, 'integrator'>;

/** What a resize changes: the image's size, `distscreen` with it, and `highdef u`. */
export interface ResizedSettings {
  readonly width: number;
  readonly height: number;
  readonly distscreen: number;
  readonly supersample: number;
}

/** The largest `highdef u` an export may ask for, as the scene language allows the other strategies. */
export const MAX_EXPORT_SUPERSAMPLE = MAX_SAMPLING_GRID;

const describeSize = (size: ImageSize) => ('scale' in size ? `${size.scale}×` : `width ${size.width}`);

/**
 * The settings of `scene` rendered as `resize` asks, or why they pass the scene language's limits
 * (width and height from 1 to `MAX_IMAGE_SIDE`, at most `MAX_TRACED_SAMPLES` traced samples, a
 * whole `highdef u` of at most `MAX_EXPORT_SUPERSAMPLE`). The width is rounded to a whole pixel
 * and `distscreen` follows it exactly; the height is rounded from the aspect.
 */
export function resizedSettings(scene: SizedScene, resize: ImageResize): ResizedSettings | { readonly error: string } {
  const { size } = resize;
  const asked = 'scale' in size ? size.scale : size.width;
  if (!(Number.isFinite(asked) && asked > 0)) {
    return { error: 'scale' in size ? `the scale must be a number above 0, got ${size.scale}` : `the width must be a whole number of pixels from 1 to ${MAX_IMAGE_SIDE}, got ${size.width}` };
  }
  if ('width' in size && !Number.isInteger(size.width)) {
    return { error: `the width must be a whole number of pixels from 1 to ${MAX_IMAGE_SIDE}, got ${size.width}` };
  }
  const width = 'scale' in size ? Math.round(scene.width * size.scale) : size.width;
  const factor = width / scene.width;
  const height = Math.round(scene.height * factor);
  const supersample = resize.supersample ?? scene.supersample;
  if (resize.supersample !== undefined && !(Number.isInteger(supersample) && supersample >= 1 && supersample <= MAX_EXPORT_SUPERSAMPLE)) {
    return { error: `highdef u for an export must be a whole number from 1 to ${MAX_EXPORT_SUPERSAMPLE}, got ${supersample}` };
  }
  const from = `${scene.width}×${scene.height}`;
  if (width < 1 || height < 1 || width > MAX_IMAGE_SIDE || height > MAX_IMAGE_SIDE) {
    return {
      error:
        `${describeSize(size)} of the ${from} image is ${width}×${height} pixels; width and height must be from 1 to ${MAX_IMAGE_SIDE}` +
        ` (here: a width of at most ${largestWidth(scene, supersample)})`,
    };
  }
  const buffer = bufferSize({ width, height, supersample, sampling: scene.sampling, integrator: scene.integrator });
  if (buffer.width * buffer.height > MAX_TRACED_SAMPLES) {
    return {
      error:
        `${describeSize(size)} of the ${from} image with highdef ${supersample} traces ${buffer.width}×${buffer.height} samples, ` +
        `more than the limit of ${TRACED_SAMPLES_LIMIT_TEXT} (here: a width of at most ${largestWidth(scene, supersample)}, or a lower highdef)`,
    };
  }
  return { width, height, distscreen: (scene.distscreen * width) / scene.width, supersample };
}

/** `scene` rendered as `resize` asks (see `resizedSettings`), or why it cannot be. */
export function resizeScene<S extends SizedScene>(scene: S, resize: ImageResize): S | { readonly error: string } {
  const settings = resizedSettings(scene, resize);
  return 'error' in settings ? settings : { ...scene, ...settings };
}

/**
 * The widest image `scene` may be exported at with `highdef supersample` (0 when even one pixel
 * passes a limit): the side limit on width and on the height that follows it, and the limit on
 * traced samples.
 */
export function largestWidth(scene: SizedScene, supersample = scene.supersample): number {
  const fits = (width: number) => {
    const height = Math.round((scene.height * width) / scene.width);
    if (height < 1 || height > MAX_IMAGE_SIDE) return false;
    const buffer = bufferSize({ width, height, supersample, sampling: scene.sampling, integrator: scene.integrator });
    return buffer.width * buffer.height <= MAX_TRACED_SAMPLES;
  };
  // Start from the bounds of the side and of the samples (w·s × (w/aspect)·s ≤ the limit, for s
  // samples per pixel along each axis) and step down past what rounding lets through.
  const aspect = scene.width / scene.height;
  const s = bufferScale(supersample, scene.sampling, scene.integrator);
  let width = Math.floor(Math.min(MAX_IMAGE_SIDE, (MAX_IMAGE_SIDE + 0.5) * aspect, Math.sqrt(MAX_TRACED_SAMPLES * aspect) / s + 2));
  while (width >= 1 && !fits(width)) width--;
  return Math.max(0, width);
}
