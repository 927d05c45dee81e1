/**
 * Where a file a scene names (a `tex` image, a `mesh` OBJ) is fetched from in a browser. A path
 * resolves against the scene file's folder, in project paths (a gallery scene lives at
 * `scenes/NAME.rt`); the site serves the project's `public/` folder at its root, so a resolved
 * path under `public/` maps to a site URL and any other path cannot be fetched. Absolute http(s)
 * URLs are used as written, and a scene opened from a URL resolves its files against that URL.
 */

export type AssetLocation = { readonly url: string } | { readonly error: string };

const ABSOLUTE_URL = /^[a-z][a-z0-9+.-]*:/i;

/**
 * The URL of the file `path` written in the scene at project path `scenePath`, given the
 * site's base URL (`import.meta.env.BASE_URL`, ending in `/`).
 */
export function assetUrl(path: string, scenePath: string, baseUrl: string): AssetLocation {
  if (ABSOLUTE_URL.test(path)) {
    return /^https?:/i.test(path) ? { url: path } : { error: `only http(s) URLs can be fetched, not ${path}` };
  }
  // A scene opened from a URL: its textures resolve against that URL, as a browser would.
  if (/^https?:/i.test(scenePath)) return { url: new URL(path, scenePath).href };
  const resolved = projectPath(path, scenePath);
  if (resolved === null) return { error: `"${path}" points above the project's folder` };
  if (!resolved.startsWith('public/')) {
    return { error: `it resolves to ${resolved}, outside public/, the only folder the site serves` };
  }
  return { url: baseUrl + resolved.slice('public/'.length) };
}

/** `path` resolved against the folder of `scenePath`, as a project path; null above the root. */
export function projectPath(path: string, scenePath: string): string | null {
  const folder = scenePath.includes('/') ? scenePath.slice(0, scenePath.lastIndexOf('/') + 1) : '';
  const parts = (path.startsWith('/') ? path.slice(1) : folder + path).split('/');
  const out: string[] = [];
  for (const part of parts) {
    if (part === '' || part === '.') continue;
    if (part === '..') {
      if (out.length === 0) return null;
      out.pop();
    } else out.push(part);
  }
  return out.join('/');
}
