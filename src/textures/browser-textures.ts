/**
 * Loads a scene's textures in a browser, in the page or in a worker (the language worker builds
 * scenes off the main thread), so that the texels equal what the Node hosts decode:
 * PNG through `createImageBitmap` with no colour-space conversion and no premultiplication (read
 * back from an OffscreenCanvas), JPEG through jpeg-js, the CLI's own decoder (browsers' JPEG
 * decoders round differently by a few levels). Failures come back as data for the compiler,
 * which reports them on the `tex` line. Decoded images are cached by URL.
 */

import { MAX_TEXTURE_SIDE, type TextureLoad, type TextureRequest } from '../scene-lang/index.ts';
import { NOT_AN_IMAGE, declaredTooLarge, decodeFailure, fileTooLarge, imageFormat } from './formats.ts';
import { textureUrl } from './texture-url.ts';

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
      const where = textureUrl(path, scenePath, baseUrl);
      if ('error' in where) {
        loads.set(path, where);
        return;
      }
      // `self.location` is the page's address in the page and the script's in a worker; both are
      // on the site's origin, and the URLs resolved here are absolute paths or absolute URLs.
      const url = new URL(where.url, self.location.href);
      // A scene must not make the page fetch from another site (and COEP would block it anyway).
      if (url.origin !== self.location.origin) {
        loads.set(path, { error: `it is on another site (${url.origin}); textures are read only from this site` });
        return;
      }
      loads.set(path, await cachedLoad(url.href));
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
  return fileTooLarge(bytes.length) ?? decodeTexture(bytes);
}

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
