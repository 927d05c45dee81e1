/** Turns a finished sample buffer into the shown RGBA image. */

import type { PackedScene } from '../tracer/index.ts';
import { imageSize, resolvePixels, supersampling, type SampleImage } from '../tracer/index.ts';
import type { RgbaImage } from './png.ts';

export function shownImage(packed: PackedScene, samples: SampleImage): RgbaImage {
  const { width, height } = imageSize(packed);
  const data = new Uint8Array(width * height * 4);
  resolvePixels(samples, supersampling(packed), width, height, data);
  return { width, height, data };
}
