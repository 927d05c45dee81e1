/** Turns a finished sample buffer into the shown RGBA image. */

import type { PackedScene } from '../tracer/index.ts';
import { resolvePixels, type SampleImage } from '../tracer/index.ts';
import { GlobalField } from '../tracer/pack.ts';
import type { RgbaImage } from './png.ts';

export function shownImage(packed: PackedScene, samples: SampleImage): RgbaImage {
  const width = packed.globals[GlobalField.Width];
  const height = packed.globals[GlobalField.Height];
  const data = new Uint8Array(width * height * 4);
  resolvePixels(samples, packed.globals[GlobalField.Supersample], width, height, data);
  return { width, height, data };
}
