/**
 * The **My scenes** list, a strip above the gallery that the toolbar's **My scenes** button shows
 * and hides: one item per own scene (its name opens it), each with Rename (the name becomes a text
 * field: Enter keeps, Escape drops), Duplicate and Delete (undone from the message it leaves), and
 * at its head **Duplicate this scene**, which copies the scene being edited (a gallery scene too)
 * into the list. Names are set as text, never as markup.
 */

import { isOwnScene, MAX_SCENE_NAME_LENGTH, type OwnScene, type OwnScenes } from './own-scenes.ts';
import type { GalleryScene } from './scene-library.ts';
import './my-scenes.css';

export interface MyScenesHost {
  /** The scene being edited, and its text as the editor holds it now. */
  current(): GalleryScene;
  currentText(): string;
  /** Opens an own scene (and puts its link in the address bar). */
  open(scene: OwnScene): void;
  /** `scene` has a new name (the page's title and label name it). */
  renamed(scene: OwnScene): void;
  /** The scene being edited was deleted: show another one. */
  leave(): void;
  /** Writes the waiting draft now (before a copy or a delete reads the stored text). */
  flush(): void;
  /** Shows a notice with buttons. */
  notice(text: string, actions: readonly (readonly [string, () => void])[]): void;
}

export class MyScenesPanel {
  private readonly list: HTMLUListElement;
  private readonly empty: HTMLElement;
  private renaming: string | null = null;

  constructor(
    private readonly root: HTMLElement,
    private readonly toggle: HTMLButtonElement,
    private readonly scenes: OwnScenes,
    private readonly host: MyScenesHost,
  ) {
    root.replaceChildren();
    const head = root.appendChild(document.createElement('div'));
    head.className = 'my-scenes-head';
    const title = head.appendChild(document.createElement('h2'));
    title.id = 'my-scenes-title';
    title.textContent = 'My scenes';
    root.setAttribute('aria-labelledby', title.id);
    const note = head.appendChild(document.createElement('span'));
    note.className = 'my-scenes-note';
    note.textContent = 'kept in this browser';
    const copy = head.appendChild(document.createElement('button'));
    copy.type = 'button';
    copy.className = 'my-scenes-copy';
    copy.textContent = 'Duplicate this scene';
    copy.title = 'Make a copy of the scene being edited in My scenes';
    copy.addEventListener('click', () => this.duplicateCurrent());
    this.list = root.appendChild(document.createElement('ul'));
    this.list.className = 'my-scenes-list';
    this.empty = root.appendChild(document.createElement('p'));
    this.empty.className = 'my-scenes-empty';
    this.empty.textContent = 'None yet: New starts one, and Open, a shared link or Duplicate this scene add one here.';
    toggle.setAttribute('aria-controls', root.id);
    toggle.setAttribute('aria-expanded', 'false');
    toggle.addEventListener('click', () => this.show(root.hidden));
    this.render();
  }

  /** Shows or hides the list. */
  show(visible: boolean): void {
    this.root.hidden = !visible;
    this.toggle.setAttribute('aria-expanded', String(visible));
    if (visible) this.render();
  }

  /** Draws the list again (a scene added, renamed, removed, or another one opened). */
  render(): void {
    const current = this.host.current();
    const items = this.scenes.all.map((scene) => this.item(scene, isOwnScene(current) && current.id === scene.id));
    this.list.replaceChildren(...items);
    this.empty.hidden = items.length > 0;
    this.list.querySelector<HTMLElement>('[aria-current="page"]')?.scrollIntoView({ block: 'nearest', inline: 'nearest' });
  }

  private item(scene: OwnScene, selected: boolean): HTMLLIElement {
    const item = document.createElement('li');
    item.className = 'my-scene';
    item.dataset.id = scene.id;
    item.dataset.name = scene.name;
    if (this.renaming === scene.id) {
      const field = item.appendChild(document.createElement('input'));
      field.className = 'my-scene-rename-field';
      field.value = scene.name;
      field.maxLength = MAX_SCENE_NAME_LENGTH;
      field.setAttribute('aria-label', `New name for ${scene.name}.rt`);
      const finish = (keep: boolean) => {
        if (this.renaming !== scene.id) return;
        this.renaming = null;
        if (keep && this.scenes.rename(scene, field.value) !== null) this.host.renamed(scene);
        this.render();
      };
      field.addEventListener('keydown', (event) => {
        if (event.key === 'Enter') finish(true);
        else if (event.key === 'Escape') finish(false);
        else return;
        event.preventDefault();
      });
      field.addEventListener('blur', () => finish(true));
      queueMicrotask(() => {
        field.focus();
        field.select();
      });
    } else {
      const open = item.appendChild(document.createElement('button'));
      open.type = 'button';
      open.className = 'my-scene-open';
      open.textContent = `${scene.name}.rt`;
      open.title = `Open ${scene.name}.rt (${originText(scene.record.origin)})`;
      if (selected) {
        item.classList.add('selected');
        open.setAttribute('aria-current', 'page');
      }
      open.addEventListener('click', () => this.host.open(scene));
    }
    const control = (label: string, text: string, act: () => void) => {
      const button = item.appendChild(document.createElement('button'));
      button.type = 'button';
      button.className = `my-scene-${label.toLowerCase()}`;
      button.textContent = text;
      button.title = `${label} ${scene.name}.rt`;
      button.setAttribute('aria-label', `${label} ${scene.name}.rt`);
      button.addEventListener('click', act);
    };
    control('Rename', 'rename', () => {
      this.renaming = scene.id;
      this.render();
    });
    control('Duplicate', 'duplicate', () => this.duplicate(scene));
    control('Delete', 'delete', () => this.delete(scene));
    return item;
  }

  /** Copies the scene being edited (gallery or own) into the list, and opens the copy. */
  duplicateCurrent(): void {
    const current = this.host.current();
    const origin = isOwnScene(current) ? 'copy' : `copy:${current.name}`;
    this.host.open(this.scenes.add(`${current.name} copy`, this.host.currentText(), origin));
    this.show(true);
  }

  private duplicate(scene: OwnScene): void {
    this.host.flush();
    const current = this.host.current();
    const text = current === scene ? this.host.currentText() : scene.record.text;
    this.host.open(this.scenes.add(`${scene.name} copy`, text, 'copy'));
  }

  private delete(scene: OwnScene): void {
    this.host.flush();
    const wasCurrent = this.host.current() === scene;
    const record = this.scenes.remove(scene);
    if (wasCurrent) this.host.leave();
    this.render();
    this.host.notice(`${record.name}.rt was deleted from My scenes.`, [
      [
        'Undo',
        () => {
          if (this.scenes.find(record.id)) return;
          const restored = this.scenes.restore(record);
          if (wasCurrent) this.host.open(restored);
          this.render();
        },
      ],
    ]);
  }
}

/** Where an own scene came from, in words. */
function originText(origin: string): string {
  if (origin === 'new') return 'started with New';
  if (origin === 'file') return 'opened from a file';
  if (origin === 'shared') return 'from a shared link';
  if (origin.startsWith('copy:')) return `a copy of the gallery’s ${origin.slice(5)}.rt`;
  return 'a copy';
}
