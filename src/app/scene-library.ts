/**
 * The project's scenes (`scenes/*.rt`, bundled at build time) and the user's edits of them, kept
 * in localStorage per scene as they are typed so that a reload loses nothing.
 */

export interface GalleryScene {
  /** File name without `.rt`; also the URL fragment that opens it (`#welcome`). */
  readonly name: string;
  /** Project path of the file, against which its texture paths resolve. */
  readonly path: string;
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
    return { name, path: `scenes/${name}.rt`, original };
  })
  .sort((a, b) => (a.name === DEFAULT_SCENE ? -1 : b.name === DEFAULT_SCENE ? 1 : a.name.localeCompare(b.name)));

const STORAGE_PREFIX = 'rt-studio.draft.';

export function findScene(name: string): GalleryScene | undefined {
  return GALLERY.find((scene) => scene.name === name);
}

/** The user's edited text of a scene, or null when it is unedited (or storage is unavailable). */
export function loadDraft(name: string): string | null {
  try {
    return localStorage.getItem(STORAGE_PREFIX + name);
  } catch {
    return null;
  }
}

/** Keeps the edited text of a scene; text equal to the original clears the draft. Returns false when storage refused. */
export function saveDraft(scene: GalleryScene, text: string): boolean {
  try {
    if (text === scene.original) localStorage.removeItem(STORAGE_PREFIX + scene.name);
    else localStorage.setItem(STORAGE_PREFIX + scene.name, text);
    return true;
  } catch {
    return false;
  }
}

/** The text to show for a scene: the draft if there is one, else the original. */
export function sceneText(scene: GalleryScene): string {
  return loadDraft(scene.name) ?? scene.original;
}

export function thumbnailUrl(scene: GalleryScene): string {
  return `${import.meta.env.BASE_URL}thumbnails/${scene.name}.png`;
}
