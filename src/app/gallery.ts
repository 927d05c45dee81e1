/**
 * The strip of gallery scenes: a thumbnail (rendered by the CLI, `npm run thumbnails`) and a name
 * per scene, each a link to `#NAME`. Scenes with unsaved edits carry a mark.
 */

import { thumbnailUrl, type GalleryScene } from './scene-library.ts';

export class Gallery {
  private readonly cards = new Map<string, HTMLAnchorElement>();

  constructor(private readonly root: HTMLElement, scenes: readonly GalleryScene[], isEdited: (scene: GalleryScene) => boolean) {
    root.replaceChildren();
    for (const scene of scenes) {
      const card = root.appendChild(document.createElement('a'));
      card.className = 'scene-card';
      card.href = `#${scene.name}`;
      card.title = `${scene.path}`;
      card.dataset.scene = scene.name;
      const image = card.appendChild(document.createElement('img'));
      image.src = thumbnailUrl(scene);
      image.alt = `Render of ${scene.name}`;
      image.loading = 'lazy';
      image.decoding = 'async';
      image.addEventListener('error', () => card.classList.add('no-thumbnail'), { once: true });
      const label = card.appendChild(document.createElement('span'));
      label.className = 'scene-name';
      label.textContent = scene.name;
      this.cards.set(scene.name, card);
      this.markEdited(scene.name, isEdited(scene));
    }
  }

  select(name: string): void {
    for (const [cardName, card] of this.cards) {
      const selected = cardName === name;
      card.classList.toggle('selected', selected);
      if (selected) card.setAttribute('aria-current', 'page');
      else card.removeAttribute('aria-current');
    }
    const card = this.cards.get(name);
    if (card) this.scrollToCard(card);
  }

  /**
   * Scrolls the strip sideways so that `card` is in view. Only the strip moves: `scrollIntoView`
   * would scroll the page too, and on a phone, where the page scrolls down, it jumped to the
   * gallery at the bottom on every scene opened.
   */
  private scrollToCard(card: HTMLElement): void {
    const strip = this.root.getBoundingClientRect();
    const shown = card.getBoundingClientRect();
    if (shown.left < strip.left) this.root.scrollLeft -= strip.left - shown.left;
    else if (shown.right > strip.right) this.root.scrollLeft += shown.right - strip.right;
  }

  markEdited(name: string, edited: boolean): void {
    this.cards.get(name)?.classList.toggle('edited', edited);
  }
}
