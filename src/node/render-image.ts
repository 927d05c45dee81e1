/** Turns a finished sample buffer into the shown RGBA image. */

import type { PackedScene } from '../tracer/index.ts';
import { imageSize, resolvePixels, supersampling, type SampleImage } from '../tracer/index.ts';
import type { RgbaImage } from './png.ts';

/** The shown `width × height` image of a sample buffer traced at `supersample` (see `supersampling`). */
export function resolveImage(samples: SampleImage, supersample: number, width: number, height: number): RgbaImage {
  const data = new Uint8Array(width * height * 4);
  resolvePixels(samples, supersample, width, height, data);
  return { width, height, data };
}

/** The shown image of a packed scene's finished sample buffer. */
export function shownImage(packed: PackedScene, samples: SampleImage): RgbaImage {
  const { width, height } = imageSize(packed);
  return resolveImage(samples, supersampling(packed), width, height);
}
