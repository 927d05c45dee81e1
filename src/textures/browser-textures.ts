/**
 * Loads a scene's textures in a browser, in the page or in a worker (the language worker builds
 * scenes off the main thread), so that the texels equal what the Node hosts decode:
 * PNG through `createImageBitmap` with no colour-space conversion and no premultiplication (read
 * back from an OffscreenCanvas), JPEG through jpeg-js, the CLI's own decoder (browsers' JPEG
 * decoders round differently by a few levels). Failures come back as data for the compiler,
 * which reports them on the `tex` line. Where a file may be fetched from, and the cache of
 * decoded files by URL, are shared with meshes (`browserAssetLoader`).
 */

import { browserAssetLoader } from '../assets/browser-assets.ts';
import { MAX_TEXTURE_SIDE, type TextureLoad } from '../scene-lang/index.ts';
import { MAX_TEXTURE_FILE_BYTES, NOT_AN_IMAGE, declaredTooLarge, decodeFailure, imageFormat } from './formats.ts';

/** Loads every requested texture of the scene at project path `scenePath`, keyed by the path as written. */
export const loadBrowserTextures = browserAssetLoader<TextureLoad>({ noun: 'textures', maxBytes: MAX_TEXTURE_FILE_BYTES, decode: decodeTexture });

/** Decodes PNG or JPEG bytes, chosen by their signature rather than the file name. */
export async function decodeTexture(bytes: Uint8Array): Promise<TextureLoad> {
  const refused = declaredTooLarge(bytes);
  if (refused) return refused;
  try {
    switch (imageFormat(bytes)) {
      case 'jpeg': {
        // Loaded on first use: most scenes have no JPEG.
        const { decodeJpeg } = await import('./jpeg.ts');
        return decodeJpeg(bytes);
      }
      case 'png':
        return await decodeWithBrowser(bytes);
      default:
        return NOT_AN_IMAGE;
    }
  } catch (error) {
    return decodeFailure(error);
  }
}

async function decodeWithBrowser(bytes: Uint8Array): Promise<TextureLoad> {
  const bitmap = await createImageBitmap(new Blob([bytes as Uint8Array<ArrayBuffer>]), {
    colorSpaceConversion: 'none',
    premultiplyAlpha: 'none',
  });
  try {
    const { width, height } = bitmap;
    if (width > MAX_TEXTURE_SIDE || height > MAX_TEXTURE_SIDE) {
      return { error: `it is ${width}×${height} texels, larger than the limit of ${MAX_TEXTURE_SIDE} on a side` };
    }
    const canvas = new OffscreenCanvas(width, height);
    const context = canvas.getContext('2d', { willReadFrequently: true });
    if (!context) return { error: 'the browser gave no 2D canvas to decode it' };
    context.drawImage(bitmap, 0, 0);
    const pixels = context.getImageData(0, 0, width, height);
    return { width, height, rgba: new Uint8Array(pixels.data.buffer, pixels.data.byteOffset, pixels.data.byteLength) };
  } finally {
    bitmap.close();
  }
}
