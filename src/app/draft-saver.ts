/**
 * Keeps the user's edits in localStorage without costing keystrokes: an edit only marks its scene
 * as waiting, and the whole text is compared with the original and written when the page is next
 * idle (or hidden, so a reload or a closed tab loses nothing). A scene too long for storage is not
 * written at all: its edits stay in the editor's memory for the session, and the page says so.
 */

import type { Text } from '@codemirror/state';
import { removeDraft, saveDraft, type GalleryScene } from './scene-library.ts';

/**
 * The longest text kept as a draft, in characters: browsers give a site about 5 million
 * characters of localStorage (10 MB of UTF-16) for every draft together, so one scene near that
 * would crowd out the rest, and writing it would hold the page for tens of ms.
 */
export const MAX_DRAFT_LENGTH = 2_000_000;

/** How long a draft may wait for an idle moment before it is written anyway, in ms. */
const MAX_DRAFT_WAIT_MS = 2000;

/** `requestIdleCallback` where the browser has it (Safari does not), else a short pause. */
const whenIdle: (work: () => void, options: IdleRequestOptions) => number =
  typeof requestIdleCallback === 'function' ? (work, options) => requestIdleCallback(work, options) : (work) => setTimeout(work, 200) as unknown as number;
const cancelIdle: (handle: number) => void = typeof cancelIdleCallback === 'function' ? (handle) => cancelIdleCallback(handle) : (handle) => clearTimeout(handle);

/** What became of a scene's text when it was kept. */
export type DraftOutcome = 'saved' | 'unedited' | 'too-large' | 'refused';

export class DraftSaver {
  private waiting: { readonly scene: GalleryScene; doc: Text } | null = null;
  private idle: number | null = null;

  /** `onKept` hears, for each write, whether the text differs from the original and what storage did. */
  constructor(private readonly onKept: (scene: GalleryScene, edited: boolean, outcome: DraftOutcome) => void) {
    const flushNow = () => this.flush();
    addEventListener('pagehide', flushNow);
    document.addEventListener('visibilitychange', () => document.visibilityState === 'hidden' && flushNow());
  }

  /** `scene` now reads `doc`: keep it at the next idle moment (a later edit moves that moment on). */
  edited(scene: GalleryScene, doc: Text): void {
    if (this.waiting && this.waiting.scene !== scene) this.flush();
    this.waiting = { scene, doc };
    if (this.idle !== null) cancelIdle(this.idle);
    this.idle = whenIdle(() => this.flush(), { timeout: MAX_DRAFT_WAIT_MS });
  }

  /** Writes the waiting draft now, if any. */
  flush(): void {
    if (this.idle !== null) cancelIdle(this.idle);
    this.idle = null;
    const waiting = this.waiting;
    this.waiting = null;
    if (!waiting) return;
    const { scene, doc } = waiting;
    const edited = isEdited(scene, doc);
    let outcome: DraftOutcome;
    if (!edited) outcome = removeDraft(scene) ? 'unedited' : 'refused';
    // An older, shorter draft would come back on reload in place of these edits: drop it.
    else if (doc.length > MAX_DRAFT_LENGTH) outcome = removeDraft(scene) ? 'too-large' : 'refused';
    else outcome = saveDraft(scene, doc.toString()) ? 'saved' : 'refused';
    this.onKept(scene, edited, outcome);
  }
}

/**
 * Whether `doc` differs from the scene as shipped: a length that differs answers at once, else
 * the lines are compared (CodeMirror splits the original into lines the same way).
 */
export function isEdited(scene: GalleryScene, doc: Text): boolean {
  if (doc.length !== scene.original.length && !scene.original.includes('\r')) return true;
  return doc.toString() !== scene.original.replace(/\r\n?/g, '\n');
}
