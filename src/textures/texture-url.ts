/**
 * Where a scene's `tex` path is fetched from. A path resolves against the scene file's folder, in
 * project paths (a gallery scene lives at `scenes/NAME.rt`); the site serves the project's
 * `public/` folder at its root, so a resolved path under `public/` maps to a site URL and any
 * other path cannot be fetched. Absolute http(s) URLs are used as written, and a scene opened from a
 * URL resolves its textures against that URL.
 */

export type TextureLocation = { readonly url: string } | { readonly error: string };

const ABSOLUTE_URL = /^[a-z][a-z0-9+.-]*:/i;

/**
 * The URL of texture `texPath` written in the scene at project path `scenePath`, given the
 * site's base URL (`import.meta.env.BASE_URL`, ending in `/`).
 */
export function textureUrl(texPath: string, scenePath: string, baseUrl: string): TextureLocation {
  if (ABSOLUTE_URL.test(texPath)) {
    return /^https?:/i.test(texPath) ? { url: texPath } : { error: `only http(s) URLs can be fetched, not ${texPath}` };
  }
  // A scene opened from a URL: its textures resolve against that URL, as a browser would.
  if (/^https?:/i.test(scenePath)) return { url: new URL(texPath, scenePath).href };
  const resolved = projectPath(texPath, scenePath);
  if (resolved === null) return { error: `"${texPath}" points above the project's folder` };
  if (!resolved.startsWith('public/')) {
    return { error: `it resolves to ${resolved}, outside public/, the only folder the site serves` };
  }
  return { url: baseUrl + resolved.slice('public/'.length) };
}

/** `texPath` resolved against the folder of `scenePath`, as a project path; null above the root. */
export function projectPath(texPath: string, scenePath: string): string | null {
  const folder = scenePath.includes('/') ? scenePath.slice(0, scenePath.lastIndexOf('/') + 1) : '';
  const parts = (texPath.startsWith('/') ? texPath.slice(1) : folder + texPath).split('/');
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
