/**
 * Scenes in and out of the page besides the gallery: **Share** puts a link holding the whole text
 * in the address bar and on the clipboard; **Open** (or a file dropped on the editor) reads a
 * `.rt` from disk; **Download** saves the text being edited. What arrives is handed to the host,
 * which makes it one of the user's own scenes (own-scenes.ts), so it never writes over a gallery
 * scene's saved edits nor passes for a gallery scene.
 */

import { downloadSceneText } from './downloads.ts';
import { readSceneFile } from './open-scene-file.ts';
import { LONG_LINK_LENGTH, MAX_SHARE_LINK_LENGTH, readShareFragment, shareFragment, SHARE_PREFIX } from './share-link.ts';

/** A scene that came into the page from outside. */
export type Arrival = { readonly kind: 'file'; readonly name: string; readonly text: string } | { readonly kind: 'shared'; readonly fragment: string; readonly text: string };

export interface TransferHost {
  /** The text being edited, and the name of its scene (for file names). */
  text(): string;
  sceneName(): string;
  /** A scene arrived: from a file (its name without `.rt`), or in a link (the fragment without `#`). */
  arrived(arrival: Arrival): void;
  /** Share put `fragment` (without `#`) in the address bar for the scene being edited. */
  shared?(fragment: string): void;
  /** Shows a message, with buttons (a label and what it does) when `actions` has any. */
  message(kind: 'error' | 'notice', text: string, actions?: readonly (readonly [label: string, act: () => void])[]): void;
}

/** A reason as the start of a message: its first letter a capital. */
const asSentence = (reason: string) => reason.charAt(0).toUpperCase() + reason.slice(1);

/** Whether a URL fragment (without `#`) is a shared scene. */
export const isShareFragment = (fragment: string) => fragment.startsWith(SHARE_PREFIX);

export class SceneTransfer {
  constructor(private readonly host: TransferHost) {}

  /** Wires the buttons, the hidden file input and drops on `dropTarget`. */
  attach(buttons: { share: HTMLElement; open: HTMLElement; download: HTMLElement }, fileInput: HTMLInputElement, dropTarget: HTMLElement): void {
    buttons.share.addEventListener('click', () => void this.share());
    buttons.download.addEventListener('click', () => this.download());
    buttons.open.addEventListener('click', () => fileInput.click());
    fileInput.addEventListener('change', () => {
      const file = fileInput.files?.[0];
      fileInput.value = ''; // the same file chosen again is a new choice
      if (file) void this.openFile(file);
    });
    // A file dropped on the editor opens it; text dragged within the editor stays CodeMirror's.
    const carriesFiles = (event: DragEvent) => event.dataTransfer?.types.includes('Files') === true;
    dropTarget.addEventListener('dragover', (event) => {
      if (!carriesFiles(event)) return;
      event.preventDefault();
      event.dataTransfer!.dropEffect = 'copy';
    }, { capture: true });
    dropTarget.addEventListener('drop', (event) => {
      if (!carriesFiles(event)) return;
      event.preventDefault();
      event.stopPropagation();
      const file = event.dataTransfer?.files[0];
      if (file) void this.openFile(file);
    }, { capture: true });
  }

  /** Puts a link holding the scene in the address bar and, where allowed, on the clipboard. */
  async share(): Promise<void> {
    const fragment = await shareFragment(this.host.text());
    if (fragment.length > MAX_SHARE_LINK_LENGTH) {
      this.host.message('error', `This scene makes a link of ${fragment.length} characters, more than the limit of ${MAX_SHARE_LINK_LENGTH}; Download it and send the file instead.`);
      return;
    }
    // Replaced, not pushed: the link names the text shown, and opening it again must not reload it.
    history.replaceState(null, '', `#${fragment}`);
    this.host.shared?.(fragment);
    const length = location.href.length;
    // A link longer than most places keep is cut or refused when pasted: say so, with the file at hand.
    const tooLong = length > LONG_LINK_LENGTH
      ? ` It is ${length.toLocaleString('en')} characters long: most sites and chats keep links of up to ${LONG_LINK_LENGTH.toLocaleString('en')}, so send the scene as a file instead.`
      : '';
    const actions = tooLong ? [['Download', () => this.download()] as const] : [];
    try {
      await navigator.clipboard.writeText(location.href);
      this.host.message('notice', `A link holding this scene is in the address bar and on the clipboard.${tooLong}`, actions);
    } catch {
      this.host.message('notice', `A link holding this scene is in the address bar; copy it from there (the clipboard was not available).${tooLong}`, actions);
    }
  }

  /** Saves the text being edited as a `.rt` file. */
  download(): void {
    downloadSceneText(this.host.text(), `${this.host.sceneName()}.rt`);
  }

  /** Opens the scene of a `scene=…` fragment, or says why it cannot. Returns whether it opened. */
  async openShared(fragment: string): Promise<boolean> {
    const read = await readShareFragment(fragment);
    if ('error' in read) {
      this.host.message('error', `${asSentence(read.error)}.`);
      return false;
    }
    this.host.arrived({ kind: 'shared', fragment, text: read.text });
    return true;
  }

  async openFile(file: File): Promise<void> {
    const read = await readSceneFile(file);
    if ('error' in read) {
      this.host.message('error', `${asSentence(read.error)}; nothing was opened.`);
      return;
    }
    this.host.arrived({ kind: 'file', name: file.name.replace(/\.rt$/i, '') || 'scene', text: read.text });
  }
}
