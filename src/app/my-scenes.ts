/**
 * The user's own scenes on the page: **New** (a template scene), the **My scenes** list, files
 * and shared links landing there, the "my scene" badge beside the name, and the question before
 * a tab with unsaved edits closes. `main.ts` hands it what it needs of the page (`MyScenesPage`).
 */

import { MyScenesPanel } from './my-scenes-panel.ts';
import { isOwnScene, OWN_SCENE_PREFIX, OwnScenes, type OwnScene } from './own-scenes.ts';
import type { Arrival } from './scene-transfer.ts';
import { loadDraft, textHash, type GalleryScene } from './scene-library.ts';
import { NEW_SCENE_TEMPLATE } from './scene-template.ts';
import { rememberShare, sharedFrom } from './share-origin.ts';

export interface MyScenesPage {
  current(): GalleryScene;
  currentText(): string;
  /** Shows a scene and puts its link in the address bar. */
  show(scene: GalleryScene): void;
  /** Shows the default gallery scene (the one being edited was deleted). */
  showDefault(): void;
  /** Writes the waiting draft now. */
  flush(): void;
  /** Whether some scene's edits are kept in memory only (storage refused them). */
  hasUnstoredEdits(): boolean;
  message(kind: 'error' | 'notice', text: string, actions?: readonly (readonly [string, () => void])[]): void;
}

export class MyScenes {
  readonly scenes: OwnScenes;
  private readonly panel: MyScenesPanel;
  private readonly badge: HTMLElement;
  private toldStorageFailed = false;

  constructor(
    private readonly page: MyScenesPage,
    elements: { panel: HTMLElement; toggle: HTMLButtonElement; newButton: HTMLButtonElement; badge: HTMLElement },
  ) {
    this.badge = elements.badge;
    this.scenes = new OwnScenes({
      storageFailed: (reason) => {
        if (this.toldStorageFailed) return;
        this.toldStorageFailed = true;
        page.message('error', `My scenes cannot be kept in this browser: ${reason}. They stay while this page is open; Download the ones you want to keep.`);
      },
      changed: () => this.panel?.render(),
    });
    this.panel = new MyScenesPanel(elements.panel, elements.toggle, this.scenes, {
      current: page.current,
      currentText: page.currentText,
      open: (scene) => page.show(scene),
      renamed: (scene) => page.current() === scene && this.shown(scene),
      leave: page.showDefault,
      flush: page.flush,
      notice: (text, actions) => page.message('notice', text, actions),
    });
    elements.newButton.addEventListener('click', () => this.create());
    // Edits are written to storage as the page goes (drafts.flush on pagehide); ask only when some
    // could not be: storage refused them, or an own scene is in no storage at all.
    addEventListener('beforeunload', (event) => {
      page.flush();
      if (page.hasUnstoredEdits() || this.scenes.unsaved.size > 0) {
        event.preventDefault();
        event.returnValue = '';
      }
    });
  }

  /** Reads the stored scenes (once); resolves even when storage fails. */
  load(): Promise<void> {
    return this.scenes.load();
  }

  /** **New**: a scene of the user's own from the template, opened. */
  create(): OwnScene {
    const scene = this.scenes.add('untitled', NEW_SCENE_TEMPLATE, 'new');
    this.page.show(scene);
    this.panel.show(true);
    return scene;
  }

  /** A file opened or a link followed: it becomes an own scene (a link opened before reopens its scene, with the edits since). */
  arrived(arrival: Arrival): void {
    let scene: OwnScene;
    if (arrival.kind === 'file') {
      scene = this.scenes.add(arrival.name, arrival.text, 'file');
    } else {
      const hash = textHash(arrival.fragment);
      scene = this.scenes.findShared(hash) ?? this.scenes.add('shared', arrival.text, 'shared', hash);
    }
    this.page.show(scene);
    this.panel.show(true);
  }

  /** Share put a link to the scene being edited in the address bar: a reload of it here reopens this scene. */
  shared(linkFragment: string, sceneFragment: string): void {
    rememberShare(linkFragment, sceneFragment);
  }

  /** The fragment to open instead of the link `linkFragment` (one this tab shared), or null. */
  insteadOfLink(linkFragment: string): string | null {
    return sharedFrom(linkFragment);
  }

  /** The own scene of a `my=ID` fragment, or null (after `load`). */
  fromFragment(fragment: string): OwnScene | null {
    return fragment.startsWith(OWN_SCENE_PREFIX) ? (this.scenes.find(fragment.slice(OWN_SCENE_PREFIX.length)) ?? null) : null;
  }

  /** The text an own scene opens with: its draft (newer than the stored record, see own-scenes.ts) or its record. */
  textOf(scene: OwnScene): { text: string; fromDraft: boolean } {
    const draft = loadDraft(scene.key);
    return draft === null ? { text: scene.record.text, fromDraft: false } : { text: draft, fromDraft: true };
  }

  /** The drafts kept `text` of `scene`: an own scene's goes on into IndexedDB. */
  kept(scene: GalleryScene, text: () => string): void {
    if (isOwnScene(scene)) this.scenes.kept(scene, text());
  }

  /** `scene` is now shown (opened or renamed): its label, the title, the badge saying whether it is the user's own, and the list's mark. */
  shown(scene: GalleryScene): void {
    const own = isOwnScene(scene);
    this.badge.hidden = !own;
    document.title = `${scene.name}.rt${own ? ' (my scene)' : ''} · rt studio`;
    const label = document.querySelector('#scene-name');
    if (label) label.textContent = `${scene.name}.rt`;
    this.panel.render();
  }
}

export { isOwnScene, OWN_SCENE_PREFIX };
