/**
 * The scene-language reference beside the editor: docs/scene-language.md, turned into HTML when
 * the app was built (vite.config.ts), in a side panel that stays open while the user types. It
 * has a table of contents, a search box that keeps only the sections and key rows that match,
 * and on each block an example block and on each key an example line, each with an **Insert**
 * button that puts it at the editor's cursor as one undoable edit. A hover's "Open in the
 * reference" (rt-hover.ts) opens the section of its block or key. The HTML is the project's own,
 * made from the key table; no text of a scene ever goes into it, and the examples are set as text.
 */

import referenceHtml from 'virtual:scene-language-reference';
import { BLOCKS, keysOf } from '../scene-lang/index.ts';
import { blockExample, keyExample } from './reference-examples.ts';
import { REFERENCE_REQUEST_EVENT, type ReferenceRequest } from './rt-hover.ts';
import './reference-panel.css';

/** The id of a key's row in the panel. */
const rowId = (block: string, key: string) => `reference-${block}-${key}`;

export interface ReferenceTarget {
  /** Inserts lines at the editor's cursor, as one undoable edit. */
  insert(lines: string): void;
}

export class ReferencePanel {
  private readonly body: HTMLElement;
  private readonly search: HTMLInputElement;
  private readonly toc: HTMLElement;
  private readonly noMatch: HTMLElement;
  /** The body's sections, one per heading: the heading, what follows it, and its entry in the table of contents. */
  private readonly sections: { root: HTMLElement; heading: HTMLElement; entry: HTMLElement }[] = [];

  constructor(
    private readonly panel: HTMLElement,
    private readonly toggle: HTMLButtonElement,
    private readonly target: ReferenceTarget,
  ) {
    const body = panel.querySelector<HTMLElement>('.reference-body');
    const search = panel.querySelector<HTMLInputElement>('.reference-search');
    const toc = panel.querySelector<HTMLElement>('.reference-toc');
    if (!body || !search || !toc) throw new Error('the reference panel lacks .reference-body, .reference-search or .reference-toc');
    this.body = body;
    this.search = search;
    this.toc = toc;
    body.innerHTML = referenceHtml;
    this.sectionize();
    this.addExamples();
    this.noMatch = body.appendChild(document.createElement('p'));
    this.noMatch.className = 'reference-no-match';
    this.noMatch.hidden = true;
    search.addEventListener('input', () => this.filter(search.value));
    search.addEventListener('keydown', (event) => {
      if (event.key === 'Escape' && search.value) {
        event.preventDefault();
        event.stopPropagation();
        search.value = '';
        this.filter('');
      }
    });
    panel.querySelector('.reference-close')?.addEventListener('click', () => this.show(false));
    panel.addEventListener('keydown', (event) => {
      if (event.key === 'Escape' && !event.defaultPrevented) this.show(false);
    });
    toggle.setAttribute('aria-controls', panel.id);
    toggle.setAttribute('aria-expanded', String(!panel.hidden));
    toggle.addEventListener('click', () => {
      this.show(panel.hidden);
      if (!panel.hidden) search.focus();
    });
    document.addEventListener(REFERENCE_REQUEST_EVENT, (event) => {
      const { block, key } = (event as CustomEvent<ReferenceRequest>).detail;
      this.reveal(block, key);
    });
  }

  /** Opens or closes the panel; it stays open while the user types in the editor. */
  show(visible: boolean): void {
    this.panel.hidden = !visible;
    this.toggle.setAttribute('aria-expanded', String(visible));
  }

  /** Opens the panel at the section of `block` (at `key`'s row, highlighted, when given). */
  reveal(block: string, key?: string): void {
    this.show(true);
    if (this.search.value) {
      this.search.value = '';
      this.filter('');
    }
    const target = (key && this.body.querySelector<HTMLElement>(`#${CSS.escape(rowId(block, key))}`)) || this.body.querySelector<HTMLElement>(`#${CSS.escape(block)}`);
    if (!target) return;
    target.scrollIntoView({ block: 'start' });
    for (const old of this.body.querySelectorAll('.reference-target')) old.classList.remove('reference-target');
    target.classList.add('reference-target');
  }

  /** Wraps each heading and what follows it up to the next heading in a section, and lists the headings. */
  private sectionize(): void {
    const nodes = [...this.body.childNodes];
    this.body.replaceChildren();
    let section: HTMLElement | null = null;
    const list = document.createElement('ul');
    for (const node of nodes) {
      if (node instanceof HTMLHeadingElement && /^H[1-3]$/.test(node.tagName)) {
        section = this.body.appendChild(document.createElement('section'));
        section.className = `reference-section level-${node.tagName[1]}`;
        const entry = list.appendChild(document.createElement('li'));
        entry.className = `level-${node.tagName[1]}`;
        const link = entry.appendChild(document.createElement('button'));
        link.type = 'button';
        link.textContent = node.textContent;
        const heading = node;
        // Buttons, not `#id` links: the page's fragment names the scene.
        link.addEventListener('click', () => heading.scrollIntoView({ block: 'start' }));
        this.sections.push({ root: section, heading: node, entry });
      }
      (section ?? this.body).appendChild(node);
    }
    this.toc.replaceChildren(list);
  }

  /** An example block under each block's heading, an example line on each key's row, each with Insert. */
  private addExamples(): void {
    for (const { heading, root } of this.sections) {
      const block = BLOCKS.find((spec) => spec.name === heading.id);
      if (!block) continue;
      const example = document.createElement('div');
      example.className = 'reference-example';
      example.appendChild(document.createElement('pre')).appendChild(document.createElement('code')).textContent = blockExample(block.name);
      example.appendChild(this.insertButton(blockExample(block.name), `Insert ${/^[aeiou]/.test(block.name) ? 'an' : 'a'} ${block.name} block`));
      (root.querySelector('p') ?? heading).after(example);
      const table = root.querySelector('table');
      for (const row of table?.querySelectorAll<HTMLTableRowElement>('tbody tr') ?? []) {
        const key = row.cells[0]?.textContent?.trim() ?? '';
        const spec = keysOf(block.name).find((candidate) => candidate.key === key);
        if (!spec) continue;
        row.id = rowId(block.name, key);
        // Under the meaning, not in a column of its own: the panel is narrow.
        const example = row.cells[row.cells.length - 1].appendChild(document.createElement('div'));
        example.className = 'reference-key-example';
        example.appendChild(document.createElement('code')).textContent = keyExample(spec);
        example.appendChild(this.insertButton(`  ${keyExample(spec)}`, `Insert ${block.name}.${key}`));
      }
    }
  }

  private insertButton(text: string, label: string): HTMLButtonElement {
    const button = document.createElement('button');
    button.type = 'button';
    button.className = 'reference-insert';
    button.textContent = 'Insert';
    button.title = `${label} at the cursor (one undoable edit)`;
    button.setAttribute('aria-label', label);
    button.addEventListener('click', () => this.target.insert(text));
    return button;
  }

  /** Keeps the sections (and a block's key rows) whose text holds every word of `query`. */
  private filter(query: string): void {
    const words = query.toLowerCase().split(/\s+/).filter(Boolean);
    const matches = (text: string | null) => words.every((word) => (text ?? '').toLowerCase().includes(word));
    let shown = 0;
    for (const { root, heading, entry } of this.sections) {
      const rows = [...root.querySelectorAll<HTMLTableRowElement>('tbody tr')];
      let visible: boolean;
      if (words.length === 0 || matches(heading.textContent)) {
        for (const row of rows) row.hidden = false;
        visible = true;
      } else {
        let rowsShown = 0;
        for (const row of rows) {
          row.hidden = !matches(row.textContent);
          if (!row.hidden) rowsShown++;
        }
        visible = rowsShown > 0 || matches(root.textContent);
        // A section that matches only in its prose keeps its rows.
        if (visible && rowsShown === 0) for (const row of rows) row.hidden = false;
      }
      root.hidden = !visible;
      entry.hidden = !visible;
      if (visible) shown++;
    }
    this.noMatch.hidden = shown > 0;
    this.noMatch.textContent = shown > 0 ? '' : `Nothing in the reference matches “${query.trim()}”.`;
  }
}
