/**
 * Loads the files a scene names in a browser, in the page or in a worker (the language worker
 * builds scenes off the main thread): one rule for where a path may be fetched from
 * (`assetUrl`, and only from this site), one size rule, and one cache by URL per kind of file, so
 * a file named again (the next build of an edited scene) is the same decoded object. Failures come
 * back as data for the compiler, which reports them where the path is written, and are not kept,
 * so a fixed file loads on the next try.
 */

import { assetUrl } from './asset-url.ts';
import { fileTooLarge, type AssetFailure, type AssetKind } from './asset-kind.ts';

/** A kind of file as the browser loads it: its decoder may answer later (`createImageBitmap`). */
export type BrowserAssetKind<Load> = AssetKind<Load, Promise<Load | AssetFailure> | Load | AssetFailure>;

/** Loads every requested file of the scene at project path `scenePath`, keyed by the path as written. */
export type BrowserAssetLoader<Load> = (
  requests: readonly { readonly path: string }[],
  scenePath: string,
  baseUrl?: string,
) => Promise<Map<string, Load | AssetFailure>>;

/** A loader for one kind of file, with its own cache of decoded files by URL. */
export function browserAssetLoader<Load>(kind: BrowserAssetKind<Load>): BrowserAssetLoader<Load> {
  const cache = new Map<string, Promise<Load | AssetFailure>>();
  const cachedLoad = (url: string): Promise<Load | AssetFailure> => {
    let load = cache.get(url);
    if (!load) {
      load = fetchAsset(url, kind);
      cache.set(url, load);
      void load.then((result) => {
        if (isFailure(result)) cache.delete(url);
      });
    }
    return load;
  };
  return async (requests, scenePath, baseUrl = import.meta.env.BASE_URL) => {
    const loads = new Map<string, Load | AssetFailure>();
    await Promise.all(
      requests.map(async ({ path }) => {
        const where = assetUrl(path, scenePath, baseUrl);
        if ('error' in where) {
          loads.set(path, where);
          return;
        }
        // `self.location` is the page's address in the page and the script's in a worker; both are
        // on the site's origin, and the URLs resolved here are absolute paths or absolute URLs.
        const url = new URL(where.url, self.location.href);
        // A scene must not make the page fetch from another site (and COEP would block it anyway).
        if (url.origin !== self.location.origin) {
          loads.set(path, { error: `it is on another site (${url.origin}); ${kind.noun} are read only from this site` });
          return;
        }
        loads.set(path, await cachedLoad(url.href));
      }),
    );
    return loads;
  };
}

const isFailure = (load: unknown): load is AssetFailure =>
  typeof load === 'object' && load !== null && 'error' in load && typeof (load as AssetFailure).error === 'string';

async function fetchAsset<Load>(url: string, kind: BrowserAssetKind<Load>): Promise<Load | AssetFailure> {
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
  // Refused before reading when the server says how big it is; checked again on what arrived.
  const declared = Number(response.headers.get('content-length') ?? NaN);
  const refused = Number.isFinite(declared) ? fileTooLarge(declared, kind.maxBytes) : null;
  if (refused) {
    void response.body?.cancel();
    return refused;
  }
  const bytes = new Uint8Array(await response.arrayBuffer());
  return fileTooLarge(bytes.length, kind.maxBytes) ?? (await kind.decode(bytes));
}
