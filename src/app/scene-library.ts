/**
 * The project's scenes (`scenes/*.rt`, bundled at build time) and the user's edits of them, kept
 * in localStorage per scene (written in idle time by `DraftSaver`) so that a reload loses nothing.
 */

import { MAX_SCENE_LENGTH } from '../scene-lang/index.ts';

export interface GalleryScene {
  /** File name without `.rt`; also the URL fragment that opens it (`#welcome`). */
  readonly name: string;
  /**
   * Project path of the file, against which its texture paths resolve; for a scene opened from a
   * URL (`#url=…`), that absolute URL.
   */
  readonly path: string;
  /** Where its edits are kept: the name for a gallery scene, `url:` and the URL for one from a link, `my:ID` for an own scene (own-scenes.ts). */
  readonly key: string;
  /** The text as shipped, with its line breaks as the editor holds them (`editorText`). */
  readonly original: string;
  /** The URL fragment that opens it, for a scene that is neither `#NAME` nor `#url=…` (an own scene's `#my=ID`). */
  readonly fragment?: string;
}

/**
 * A scene's text with every line break a `\n`, as CodeMirror's document holds it (it splits lines
 * at CRLF and CR too, and counts each break as one character). Every text the page shows goes
 * through this first, so the offsets of an edit mean the same in the editor, in the language
 * worker's copy of the text and in the original it is compared with. (The language reads CRLF
 * and LF alike, so the scene is the same.)
 */
export function editorText(text: string): string {
  return text.includes('\r') ? text.replace(/\r\n?/g, '\n') : text;
}

/** The scene opened when the URL names none. */
export const DEFAULT_SCENE = 'welcome';

const files = import.meta.glob('/scenes/*.rt', { query: '?raw', import: 'default', eager: true }) as Record<string, string>;

/** Every gallery scene: the default first, the rest by name. */
export const GALLERY: readonly GalleryScene[] = Object.entries(files)
  .map(([file, original]) => {
    const name = file.slice(file.lastIndexOf('/') + 1, -'.rt'.length);
    return { name, path: `scenes/${name}.rt`, key: name, original: editorText(original) };
  })
  .sort((a, b) => (a.name === DEFAULT_SCENE ? -1 : b.name === DEFAULT_SCENE ? 1 : a.name.localeCompare(b.name)));

const STORAGE_PREFIX = 'rt-studio.draft.';

export function findScene(name: string): GalleryScene | undefined {
  return GALLERY.find((scene) => scene.name === name);
}

/** The longest `#url=` a link may carry: a scene's address, not a scene. */
export const MAX_SCENE_URL_LENGTH = 2048;

const shown = (text: string) => JSON.stringify(text.length > 80 ? `${text.slice(0, 80)}…` : text);

/**
 * A scene fetched from a URL of this site (`#url=/scenes/x.rt`): its textures resolve against
 * that URL. Only http(s) URLs of the page's own origin are fetched, and only a scene within the
 * size limit is read. Throws with a message for the user otherwise.
 */
export async function fetchScene(url: string): Promise<GalleryScene> {
  if (url.length > MAX_SCENE_URL_LENGTH) throw new Error(`the #url= link is ${url.length} characters long, more than the limit of ${MAX_SCENE_URL_LENGTH}`);
  let parsed: URL;
  try {
    parsed = new URL(url, document.baseURI);
  } catch {
    throw new Error(`${shown(url)} is not a URL`);
  }
  if (parsed.protocol !== 'http:' && parsed.protocol !== 'https:') {
    throw new Error(`only http and https scenes can be opened by a link, not ${shown(parsed.protocol)}`);
  }
  if (parsed.origin !== location.origin) {
    throw new Error(`only scenes of this site can be opened by a link, not ones on ${shown(parsed.origin)}`);
  }
  const href = parsed.href;
  // Messages name the address as a person wrote it, not percent-encoded (`%3Cx%3E`).
  const where = shown(decodeFragment(href));
  const response = await fetch(href);
  if (response.status === 404) throw new Error(`no scene at ${where}`);
  if (!response.ok) throw new Error(`could not open ${where}: ${response.status} ${response.statusText}`);
  // A dev or preview server answers an unknown path with the page itself, and a path may name
  // an image or data: only text is a scene.
  const type = (response.headers.get('content-type') ?? '').split(';')[0].trim().toLowerCase();
  if (type === 'text/html' || type === 'application/xhtml+xml') throw new Error(`no scene at ${where} (the server answered with a web page)`);
  if (type && !type.startsWith('text/') && type !== 'application/octet-stream') {
    throw new Error(`no scene at ${where}: it is ${shown(type)}, not .rt text`);
  }
  const declared = Number(response.headers.get('content-length') ?? 0);
  if (declared > MAX_SCENE_LENGTH) throw new Error(`${where} is ${declared} bytes, more than the limit of ${MAX_SCENE_LENGTH} for a scene`);
  const text = await response.text();
  if (text.length > MAX_SCENE_LENGTH) throw new Error(`${where} is longer than the limit of ${MAX_SCENE_LENGTH} characters for a scene`);
  const notScene = notSceneText(text);
  if (notScene) throw new Error(`no scene at ${where}: ${notScene}`);
  const file = parsed.pathname.split('/').pop() || 'scene.rt';
  return { name: decodeFragment(file).replace(/\.rt$/, ''), path: href, key: `url:${href}`, original: editorText(text) };
}

/**
 * Why `text` cannot be a scene, judged by its content (for a server that labels everything
 * `text/plain`): a web page, or binary data. Null when it may be one (errors are the parser's).
 */
export function notSceneText(text: string): string | null {
  const start = text.slice(0, 512).trimStart().toLowerCase();
  if (start.startsWith('<!doctype html') || start.startsWith('<html')) return 'it is a web page, not .rt text';
  // NUL never occurs in text, and U+FFFD is what undecodable bytes became.
  const sample = text.slice(0, 4096);
  let unreadable = 0;
  for (let i = 0; i < sample.length; i++) {
    const code = sample.charCodeAt(i);
    if (code === 0) return 'it is binary data, not .rt text';
    if (code === 0xfffd) unreadable++;
  }
  return unreadable > 8 ? 'it is not UTF-8 text' : null;
}

/** FNV-1a of a text, as 8 hex digits: a short name for a text (a shared link's, see own-scenes.ts). */
export function textHash(text: string): string {
  let hash = 0x811c9dc5;
  for (let i = 0; i < text.length; i++) hash = Math.imul(hash ^ text.charCodeAt(i), 0x01000193) >>> 0;
  return hash.toString(16).padStart(8, '0');
}

/** The page's localStorage, or null where reading it throws (storage blocked). */
export function pageStorage(): Storage | null {
  try {
    return localStorage;
  } catch {
    return null;
  }
}

/** The scene key a localStorage key holds the draft of, or null for another key. */
export function draftKeyOf(storageKey: string | null): string | null {
  return storageKey !== null && storageKey.startsWith(STORAGE_PREFIX) ? storageKey.slice(STORAGE_PREFIX.length) : null;
}

/** The user's edited text of a scene (by its key), or null when it is unedited (or storage is unavailable). */
export function loadDraft(key: string): string | null {
  try {
    return localStorage.getItem(STORAGE_PREFIX + key);
  } catch {
    return null;
  }
}

/** Keeps the edited text of a scene; text equal to the original clears the draft. Returns false when storage refused. */
export function saveDraft(scene: GalleryScene, text: string): boolean {
  try {
    if (text === scene.original) localStorage.removeItem(STORAGE_PREFIX + scene.key);
    else localStorage.setItem(STORAGE_PREFIX + scene.key, text);
    return true;
  } catch {
    return false;
  }
}

/** Forgets the draft of a scene. Returns false when storage refused. */
export function removeDraft(scene: GalleryScene): boolean {
  try {
    localStorage.removeItem(STORAGE_PREFIX + scene.key);
    return true;
  } catch {
    return false;
  }
}

export function thumbnailUrl(scene: GalleryScene): string {
  return `${import.meta.env.BASE_URL}thumbnails/${scene.name}.png`;
}

/** `decodeURIComponent`, but a malformed escape (`%E0`) is kept as written rather than thrown. */
export function decodeFragment(text: string): string {
  try {
    return decodeURIComponent(text);
  } catch {
    return text;
  }
}
