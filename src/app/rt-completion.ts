/**
 * Completion for `.rt` text: block names outside blocks, the keys of the enclosing block at the
 * start of an entry, and the words of `choice` keys (the shapes after `type`). Every option shows
 * its one-line doc from the key table, the one source of truth for the language.
 */

import {
  insertCompletionText,
  snippetCompletion,
  startCompletion,
  type Completion,
  type CompletionContext,
  type CompletionResult,
} from '@codemirror/autocomplete';
import type { EditorView } from '@codemirror/view';
import { BLOCKS, describeExpected, keySpec, keysOf, type KeySpec } from '../scene-lang/index.ts';
import { enclosingBlock } from './enclosing-block.ts';

/** A key's value summary, as completions and hover docs show it: `3 numbers · default 0 0 0`. */
export function keySummary(spec: KeySpec): string {
  const parts = [describeExpected(spec)];
  if (spec.required) parts.push('required');
  else if (spec.defaultText !== null) parts.push(`default ${spec.defaultText}`);
  return parts.join(' · ');
}

const blockOptions: Completion[] = BLOCKS.map((block) =>
  snippetCompletion(`${block.name}\n{\n\t\${}\n}`, { label: block.name, type: 'class', detail: 'block', info: block.doc }),
);

/** Inserts `key ` and opens the completion of its words (the shapes after `type`). */
function applyThenOfferChoices(view: EditorView, completion: Completion, from: number, to: number): void {
  view.dispatch(insertCompletionText(view.state, `${completion.label} `, from, to));
  startCompletion(view);
}

function keyOptions(block: Parameters<typeof keysOf>[0]): Completion[] {
  return keysOf(block).map((spec) => ({
    label: spec.key,
    type: 'property',
    detail: keySummary(spec),
    info: spec.doc,
    apply: spec.kind === 'choice' ? applyThenOfferChoices : `${spec.key} `,
  }));
}

/** The completion source of the `.rt` language. */
export function rtCompletion(context: CompletionContext): CompletionResult | null {
  const line = context.state.doc.lineAt(context.pos);
  const before = line.text.slice(0, context.pos - line.from);
  if (before.includes('#')) return null;
  const word = context.matchBefore(/[^\s#{}]*/);
  if (!word) return null;
  // Words already on the line before the one being typed, after any `{`.
  const head = before.slice(0, word.from - line.from);
  const words = head.slice(head.lastIndexOf('{') + 1).split(/\s+/).filter(Boolean);
  if (head.includes('}')) return null;
  if (word.from === word.to && !context.explicit && words.length === 0 && head.trim() === '') return null;
  const block = enclosingBlock(context.state.doc, word.from);
  if (block === null) {
    return words.length === 0 ? { from: word.from, options: blockOptions, validFor: /^\w*$/ } : null;
  }
  if (block === 'unknown') return null;
  if (words.length === 0) return { from: word.from, options: keyOptions(block), validFor: /^\w*$/ };
  if (words.length === 1) {
    const spec = keySpec(block, words[0]);
    if (spec?.kind === 'choice' && spec.choices) {
      return {
        from: word.from,
        options: spec.choices.map((choice) => ({ label: choice, type: 'enum', detail: spec.key, info: spec.doc })),
        validFor: /^\w*$/,
      };
    }
  }
  return null;
}
