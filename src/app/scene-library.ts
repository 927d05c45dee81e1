/**
 * The project's scenes (`scenes/*.rt`, bundled at build time) and the user's edits of them, kept
 * in localStorage per scene as they are typed so that a reload loses nothing.
 */

export interface GalleryScene {
  /** File name without `.rt`; also the URL fragment that opens it (`#welcome`). */
  readonly name: string;
  /**
   * Project path of the file, against which its texture paths resolve; for a scene opened from a
   * URL (`#url=…`), that absolute URL.
   */
  readonly path: string;
  /** Where its edits are kept: the name for a gallery scene, `url:` and the URL for another. */
  readonly key: string;
  /** The text as shipped. */
  readonly original: string;
}

/** The scene opened when the URL names none. */
export const DEFAULT_SCENE = 'welcome';

const files = import.meta.glob('/scenes/*.rt', { query: '?raw', import: 'default', eager: true }) as Record<string, string>;

/** Every gallery scene: the default first, the rest by name. */
export const GALLERY: readonly GalleryScene[] = Object.entries(files)
  .map(([file, original]) => {
    const name = file.slice(file.lastIndexOf('/') + 1, -'.rt'.length);
    return { name, path: `scenes/${name}.rt`, key: name, original };
  })
  .sort((a, b) => (a.name === DEFAULT_SCENE ? -1 : b.name === DEFAULT_SCENE ? 1 : a.name.localeCompare(b.name)));

const STORAGE_PREFIX = 'rt-studio.draft.';

export function findScene(name: string): GalleryScene | undefined {
  return GALLERY.find((scene) => scene.name === name);
}

/**
 * A scene fetched from a URL (`#url=/scenes/x.rt`, or any URL the page may fetch): its textures
 * resolve against that URL. Throws when the fetch fails, with a message for the user.
 */
export async function fetchScene(url: string): Promise<GalleryScene> {
  const href = new URL(url, document.baseURI).href;
  const response = await fetch(href);
  if (!response.ok) throw new Error(`could not open ${href}: ${response.status} ${response.statusText}`);
  const file = new URL(href).pathname.split('/').pop() || 'scene.rt';
  return { name: file.replace(/\.rt$/, ''), path: href, key: `url:${href}`, original: await response.text() };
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

/** The text to show for a scene: the draft if there is one, else the original. */
export function sceneText(scene: GalleryScene): string {
  return loadDraft(scene.key) ?? scene.original;
}

export function thumbnailUrl(scene: GalleryScene): string {
  return `${import.meta.env.BASE_URL}thumbnails/${scene.name}.png`;
}
