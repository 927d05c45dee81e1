/**
 * Every problem of the text shown, listed under the render: `line:column`, severity and message,
 * errors first; a click puts the cursor on it. Warnings stay listed after a render is done (the
 * status only counts them). A scene with thousands of problems lists the first few hundred: the
 * rest are underlined in the editor all the same.
 */

import type { Diagnostic } from '../scene-lang/index.ts';

/** The most problems listed: more would only slow the page down for a file that is broken throughout. */
const MAX_LISTED = 300;

export class ProblemsPanel {
  private readonly summary: HTMLElement;
  private readonly list: HTMLElement;

  constructor(
    private readonly root: HTMLElement,
    private readonly reveal: (diagnostic: Diagnostic) => void,
  ) {
    root.replaceChildren();
    const details = root.appendChild(document.createElement('details'));
    details.open = true;
    this.summary = details.appendChild(document.createElement('summary'));
    this.list = details.appendChild(document.createElement('ul'));
    this.list.className = 'problem-list';
    root.hidden = true;
  }

  show(diagnostics: readonly Diagnostic[]): void {
    // Most edits of a clean scene leave it clean: then the page has nothing to change.
    if (diagnostics.length === 0 && this.root.hidden) return;
    const errors = diagnostics.filter((d) => d.severity === 'error');
    const others = diagnostics.filter((d) => d.severity !== 'error');
    this.root.hidden = diagnostics.length === 0;
    this.root.dataset.count = String(diagnostics.length);
    const counts = [
      errors.length ? `${errors.length} error${errors.length === 1 ? '' : 's'}` : '',
      others.length ? `${others.length} warning${others.length === 1 ? '' : 's'}` : '',
    ].filter(Boolean);
    this.summary.textContent = `Problems: ${counts.join(', ')}`;
    const items: HTMLElement[] = [];
    for (const diagnostic of [...errors, ...others].slice(0, MAX_LISTED)) {
      const item = document.createElement('li');
      item.className = `problem ${diagnostic.severity}`;
      item.dataset.line = String(diagnostic.line);
      const button = item.appendChild(document.createElement('button'));
      button.type = 'button';
      const where = button.appendChild(document.createElement('span'));
      where.className = 'problem-where';
      where.textContent = `${diagnostic.line}:${diagnostic.column}`;
      const what = button.appendChild(document.createElement('span'));
      what.className = 'problem-message';
      what.textContent = `${diagnostic.severity}: ${diagnostic.message}`;
      button.addEventListener('click', () => this.reveal(diagnostic));
      items.push(item);
    }
    if (diagnostics.length > MAX_LISTED) {
      const more = document.createElement('li');
      more.className = 'problem-more';
      more.textContent = `and ${diagnostics.length - MAX_LISTED} more, underlined in the editor`;
      items.push(more);
    }
    this.list.replaceChildren(...items);
  }
}
