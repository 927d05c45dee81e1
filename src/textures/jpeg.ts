/**
 * JPEG decoding for every host, through jpeg-js: browsers' own JPEG decoders round differently by
 * a few levels, so the page uses this one too and its texels equal the CLI's. Throws on a file it
 * cannot decode.
 */

import jpeg from 'jpeg-js';
import { MAX_TEXTURE_SIDE, type Texture } from '../scene-lang/index.ts';

export function decodeJpeg(bytes: Uint8Array): Texture {
  const image = jpeg.decode(bytes, {
    useTArray: true,
    formatAsRGBA: true,
    maxResolutionInMP: (MAX_TEXTURE_SIDE * MAX_TEXTURE_SIDE) / 1e6,
    maxMemoryUsageInMB: 1024,
  });
  return { width: image.width, height: image.height, rgba: image.data };
}
