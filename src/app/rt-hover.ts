/**
 * Hover docs for `.rt` text: over a key, its doc, what it expects and its default (from the key
 * table); over a block name, the block's doc.
 */

import { hoverTooltip, type Tooltip } from '@codemirror/view';
import { blockSpec, keySpec } from '../scene-lang/index.ts';
import { keySummary } from './rt-completion.ts';
import { enclosingBlock } from './enclosing-block.ts';

const WORD_CHAR = /[^\s#{}]/;

/**
 * The event a hover's "Reference" button sends (bubbling, from the tooltip): `detail` names the
 * block and, for a key, the key. The reference panel listens for it and opens that section.
 */
export const REFERENCE_REQUEST_EVENT = 'rt-reference-request';

/** What a `REFERENCE_REQUEST_EVENT` asks for. */
export interface ReferenceRequest {
  readonly block: string;
  readonly key?: string;
}

function tooltipDom(title: string, summary: string, doc: string, request?: ReferenceRequest): HTMLElement {
  const dom = document.createElement('div');
  dom.className = 'rt-doc';
  const head = dom.appendChild(document.createElement('div'));
  head.className = 'rt-doc-head';
  head.appendChild(document.createElement('code')).textContent = title;
  if (summary) head.appendChild(document.createElement('span')).textContent = summary;
  dom.appendChild(document.createElement('div')).textContent = doc;
  if (request) {
    const open = dom.appendChild(document.createElement('button'));
    open.type = 'button';
    open.className = 'rt-doc-reference';
    open.textContent = 'Open in the reference';
    open.addEventListener('click', () => open.dispatchEvent(new CustomEvent<ReferenceRequest>(REFERENCE_REQUEST_EVENT, { bubbles: true, detail: request })));
  }
  return dom;
}

/** The hover-docs extension of the `.rt` language. */
export const rtHover = hoverTooltip((view, pos, side): Tooltip | null => {
  const line = view.state.doc.lineAt(pos);
  const text = line.text;
  let start = pos - line.from;
  let end = start;
  while (start > 0 && WORD_CHAR.test(text[start - 1])) start--;
  while (end < text.length && WORD_CHAR.test(text[end])) end++;
  if (start === end || (start === pos - line.from && side < 0) || (end === pos - line.from && side > 0)) return null;
  const hash = text.indexOf('#');
  if (hash >= 0 && hash < start) return null;
  const word = text.slice(start, end);
  // Only the first word of an entry is a key (or the first after a `{` on the same line).
  const head = text.slice(0, start);
  const isFirst = head.slice(head.lastIndexOf('{') + 1).trim() === '' && !head.includes('}');
  const block = enclosingBlock(view.state.doc, line.from + start);
  let dom: HTMLElement | null = null;
  if (block === null) {
    const spec = blockSpec(word);
    if (spec) dom = tooltipDom(spec.name, spec.single ? 'block · once' : 'block', spec.doc, { block: spec.name });
  } else if (block !== 'unknown' && isFirst) {
    const spec = keySpec(block, word);
    dom = spec
      ? tooltipDom(`${block}.${spec.key}`, keySummary(spec), spec.doc, { block, key: spec.key })
      : tooltipDom(word, `not a key of ${block}`, 'Unknown keys are accepted and have no effect.');
  }
  if (!dom) return null;
  const content = dom;
  return { pos: line.from + start, end: line.from + end, above: true, create: () => ({ dom: content }) };
});
