/**
 * The scene-language reference in the page: docs/scene-language.md, turned into HTML when the app
 * was built (vite.config.ts), shown in a dialog. The HTML is the project's own, made from the key
 * table; no text of a scene ever goes into it.
 */

import referenceHtml from 'virtual:scene-language-reference';

export class ReferencePanel {
  private readonly dialog: HTMLDialogElement;

  constructor(dialog: HTMLDialogElement) {
    this.dialog = dialog;
    const body = dialog.querySelector<HTMLElement>('.reference-body');
    if (!body) throw new Error('the reference dialog has no .reference-body');
    body.innerHTML = referenceHtml;
    dialog.querySelector('.reference-close')?.addEventListener('click', () => dialog.close());
    // A click on the backdrop (the dialog element itself, outside its content) closes it too.
    dialog.addEventListener('click', (event) => {
      if (event.target === dialog) dialog.close();
    });
  }

  open(): void {
    if (!this.dialog.open) this.dialog.showModal();
  }
}
