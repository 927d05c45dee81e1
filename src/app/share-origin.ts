/**
 * Which scene this tab's last **Share** link was made from, kept in sessionStorage (it lasts as
 * long as the tab, reloads included): a reload of that link in the same tab opens the scene it
 * came from, with the work done since, not the snapshot the link holds (defect 5 of issue 20).
 * Another tab or browser opening the link has no record and opens the link's own scene.
 */

import { textHash } from './scene-library.ts';

const KEY = 'rt-studio.shared-from';

/** Remembers that `linkFragment` (`scene=…`, without `#`) was shared from the scene opened by `sceneFragment`. */
export function rememberShare(linkFragment: string, sceneFragment: string): void {
  try {
    sessionStorage.setItem(KEY, JSON.stringify({ link: textHash(linkFragment), scene: sceneFragment }));
  } catch {
    // No sessionStorage: a reload opens the link's snapshot, as any other tab would.
  }
}

/** The fragment of the scene this tab shared `linkFragment` from, or null when it did not. */
export function sharedFrom(linkFragment: string): string | null {
  try {
    const record = JSON.parse(sessionStorage.getItem(KEY) ?? 'null') as { link?: unknown; scene?: unknown } | null;
    return record && record.link === textHash(linkFragment) && typeof record.scene === 'string' ? record.scene : null;
  } catch {
    return null;
  }
}
