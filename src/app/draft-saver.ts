/**
 * Keeps the user's edits in localStorage without costing keystrokes: an edit only marks its scene
 * as waiting; when the page is next idle (or hidden, so a reload or a closed tab loses nothing)
 * the text is compared with the original, through the parts they share, and written. A scene too long for storage is not
 * written at all: its edits stay in the editor's memory for the session, and the page says so.
 */

import { Text } from '@codemirror/state';
import { removeDraft, saveDraft, type GalleryScene } from './scene-library.ts';

/**
 * The longest text kept as a draft, in characters: browsers give a site about 5 million
 * characters of localStorage (10 MB of UTF-16) for every draft together, so one scene near that
 * would crowd out the rest, and writing it would hold the page for tens of ms.
 */
export const MAX_DRAFT_LENGTH = 2_000_000;

/** How long a draft may wait for an idle moment before it is written anyway, in ms. */
const MAX_DRAFT_WAIT_MS = 2000;

/**
 * Drafts longer than this (in characters) are written only after a pause in typing of
 * `TYPING_PAUSE_MS`: writing one costs about 50 ms per million characters here, a long task that
 * a keystroke arriving during it would wait for, so it should not follow every keystroke.
 */
const LONG_DRAFT_LENGTH = 250_000;
const TYPING_PAUSE_MS = 1000;

/** `requestIdleCallback` where the browser has it (Safari does not), else a short pause. */
const whenIdle: (work: () => void, options: IdleRequestOptions) => number =
  typeof requestIdleCallback === 'function' ? (work, options) => requestIdleCallback(work, options) : (work) => setTimeout(work, 200) as unknown as number;
const cancelIdle: (handle: number) => void = typeof cancelIdleCallback === 'function' ? (handle) => cancelIdleCallback(handle) : (handle) => clearTimeout(handle);

/** What became of a scene's text when it was kept. */
export type DraftOutcome = 'saved' | 'unedited' | 'too-large' | 'refused';

export class DraftSaver {
  private waiting: { readonly scene: GalleryScene; doc: Text } | null = null;
  private idle: number | null = null;
  private pause: ReturnType<typeof setTimeout> | null = null;
  /**
   * Each scene's original text as a document. The one the editor opened a scene with shares its
   * unchanged parts with every later version, so `Text.eq` skips them and costs only the edits.
   */
  private readonly originals = new Map<string, Text>();

  /**
   * `onKept` hears, for each write, whether the text differs from the original, what storage did,
   * and the text kept (an own scene copies it on into IndexedDB: own-scenes.ts).
   */
  constructor(private readonly onKept: (scene: GalleryScene, edited: boolean, outcome: DraftOutcome, doc: Text) => void) {
    const flushNow = () => this.flush();
    addEventListener('pagehide', flushNow);
    document.addEventListener('visibilitychange', () => document.visibilityState === 'hidden' && flushNow());
  }

  /** The editor opened `scene` as `doc`, which is its original text when `isOriginal`. */
  opened(scene: GalleryScene, doc: Text, isOriginal: boolean): void {
    if (isOriginal) this.originals.set(scene.key, doc);
  }

  /** `scene` now reads `doc`: keep it at the next idle moment (a later edit moves that moment on). */
  edited(scene: GalleryScene, doc: Text): void {
    if (this.waiting && this.waiting.scene !== scene) this.flush();
    this.waiting = { scene, doc };
    this.cancelTimers();
    const write = () => {
      this.pause = null;
      this.idle = whenIdle(() => this.flush(), { timeout: MAX_DRAFT_WAIT_MS });
    };
    if (doc.length > LONG_DRAFT_LENGTH) this.pause = setTimeout(write, TYPING_PAUSE_MS);
    else write();
  }

  /** Whether edits wait for their idle moment (`flush` writes them). */
  get pending(): boolean {
    return this.waiting !== null;
  }

  /** Writes the waiting draft now, if any. */
  flush(): void {
    this.cancelTimers();
    const waiting = this.waiting;
    this.waiting = null;
    if (!waiting) return;
    const { scene, doc } = waiting;
    const edited = !doc.eq(this.originalOf(scene));
    let outcome: DraftOutcome;
    if (!edited) outcome = removeDraft(scene) ? 'unedited' : 'refused';
    // An older, shorter draft would come back on reload in place of these edits: drop it.
    else if (doc.length > MAX_DRAFT_LENGTH) outcome = removeDraft(scene) ? 'too-large' : 'refused';
    else outcome = saveDraft(scene, doc.toString()) ? 'saved' : 'refused';
    this.onKept(scene, edited, outcome, doc);
  }

  private cancelTimers(): void {
    if (this.idle !== null) cancelIdle(this.idle);
    if (this.pause !== null) clearTimeout(this.pause);
    this.idle = null;
    this.pause = null;
  }

  /** The scene's original as a document: the editor's own where it opened the original, else split here once. */
  private originalOf(scene: GalleryScene): Text {
    let original = this.originals.get(scene.key);
    if (!original) {
      original = Text.of(scene.original.split(/\r\n?|\n/));
      this.originals.set(scene.key, original);
    }
    return original;
  }
}
