/**
 * Loads a scene's textures in the page, so that the texels equal what the Node hosts decode:
 * PNG through `createImageBitmap` with no colour-space conversion and no premultiplication (read
 * back from an OffscreenCanvas), JPEG through jpeg-js, the CLI's own decoder (browsers' JPEG
 * decoders round differently by a few levels). Failures come back as data for the compiler,
 * which reports them on the `tex` line. Decoded images are cached by URL.
 */

import { MAX_TEXTURE_SIDE, type TextureLoad, type TextureRequest } from '../scene-lang/index.ts';
import { textureUrl } from './texture-url.ts';

/** Largest texture file fetched, in bytes (as the CLI's limit). */
const MAX_TEXTURE_FILE_BYTES = 64 * 1024 * 1024;

/** Decoded textures by URL; failures are not kept, so a fixed file loads on the next try. */
const cache = new Map<string, Promise<TextureLoad>>();

/** Loads every requested texture of the scene at project path `scenePath`, keyed by the path as written. */
export async function loadBrowserTextures(
  requests: readonly TextureRequest[],
  scenePath: string,
  baseUrl = import.meta.env.BASE_URL,
): Promise<Map<string, TextureLoad>> {
  const loads = new Map<string, TextureLoad>();
  await Promise.all(
    requests.map(async ({ path }) => {
      const location = textureUrl(path, scenePath, baseUrl);
      loads.set(path, 'error' in location ? location : await cachedLoad(new URL(location.url, document.baseURI).href));
    }),
  );
  return loads;
}

function cachedLoad(url: string): Promise<TextureLoad> {
  let load = cache.get(url);
  if (!load) {
    load = fetchTexture(url);
    cache.set(url, load);
    void load.then((result) => {
      if ('error' in result) cache.delete(url);
    });
  }
  return load;
}

async function fetchTexture(url: string): Promise<TextureLoad> {
  let response: Response;
  try {
    response = await fetch(url);
  } catch (error) {
    return { error: `it could not be fetched from ${url} (${(error as Error).message})` };
  }
  // A dev or preview server answers an unknown path with the page itself.
  if (!response.ok || (response.headers.get('content-type') ?? '').startsWith('text/html')) {
    return { error: `no file at ${url}${response.ok ? '' : ` (HTTP ${response.status})`}` };
  }
  const bytes = new Uint8Array(await response.arrayBuffer());
  if (bytes.length > MAX_TEXTURE_FILE_BYTES) {
    return { error: `the file is ${bytes.length} bytes, more than the limit of ${MAX_TEXTURE_FILE_BYTES}` };
  }
  return decodeTexture(bytes);
}

/** Decodes PNG or JPEG bytes, chosen by their signature rather than the file name. */
export async function decodeTexture(bytes: Uint8Array): Promise<TextureLoad> {
  try {
    if (bytes.length >= 3 && bytes[0] === 0xff && bytes[1] === 0xd8 && bytes[2] === 0xff) {
      // Loaded on first use: most scenes have no JPEG.
      const { default: jpeg } = await import('jpeg-js');
      const image = jpeg.decode(bytes, {
        useTArray: true,
        formatAsRGBA: true,
        maxResolutionInMP: (MAX_TEXTURE_SIDE * MAX_TEXTURE_SIDE) / 1e6,
        maxMemoryUsageInMB: 1024,
      });
      return { width: image.width, height: image.height, rgba: image.data };
    }
    if (bytes.length >= 8 && bytes[0] === 0x89 && bytes[1] === 0x50 && bytes[2] === 0x4e && bytes[3] === 0x47) {
      return await decodeWithBrowser(bytes);
    }
    return { error: 'it is neither a PNG nor a JPEG file' };
  } catch (error) {
    return { error: `it could not be decoded (${(error as Error).message})` };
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
