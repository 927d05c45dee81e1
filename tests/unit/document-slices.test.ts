/** documentInSlices: the same document as CodeMirror's own split of the whole text, a slice per task. */

import { EditorState, Text } from '@codemirror/state';
import { describe, expect, it } from 'vitest';
import { SLICED_DOCUMENT_LENGTH, documentInSlices } from '../../src/app/document-slices.ts';

/** The document `EditorState.create` makes of `text` in one task. */
const wholeDocument = (text: string): Text => EditorState.create({ doc: text }).doc;

/** Builds `text` in slices, counting the tasks it waited for. */
async function sliced(text: string): Promise<{ doc: Text; tasks: number }> {
  let tasks = 0;
  const doc = await documentInSlices(text, async () => void tasks++);
  return { doc, tasks };
}

/** A text of `lines` lines of varied lengths, joined by `breaks` in turn. */
function linesText(lines: number, breaks: readonly string[]): string {
  let text = '';
  for (let i = 0; i < lines; i++) text += `sphere { radius ${i % 97} ${'x'.repeat(i % 13)} }${breaks[i % breaks.length]}`;
  return text;
}

describe('documentInSlices', () => {
  it('gives small texts the whole split’s document, in one task', async () => {
    for (const text of ['', '\n', '\n\n', 'a', 'a\n', 'a\r\nb', 'a\rb\r', '\r\n\r\n', 'a\r', 'x\n\ny\r\n']) {
      const { doc, tasks } = await sliced(text);
      expect(doc.eq(wholeDocument(text)), JSON.stringify(text)).toBe(true);
      expect(doc.lines).toBe(wholeDocument(text).lines);
      expect(tasks).toBe(0);
    }
  });

  it('gives a big text the same lines in several tasks, whatever its line breaks', async () => {
    for (const breaks of [['\n'], ['\r\n'], ['\r\n', '\n', '\r'], ['\r', '\n\n']]) {
      const text = linesText(120_000, breaks);
      expect(text.length).toBeGreaterThan(2 * SLICED_DOCUMENT_LENGTH);
      const whole = wholeDocument(text);
      const { doc, tasks } = await sliced(text);
      expect(doc.lines).toBe(whole.lines);
      expect(doc.length).toBe(whole.length);
      expect(doc.eq(whole), JSON.stringify(breaks)).toBe(true);
      expect(tasks).toBeGreaterThanOrEqual(4);
      // Lines read back at slice seams and everywhere else alike.
      for (let line = 1; line <= doc.lines; line += 997) expect(doc.line(line).text).toBe(whole.line(line).text);
    }
  });

  it('keeps a trailing line break and a text without one', async () => {
    const text = linesText(60_000, ['\n']);
    for (const variant of [text, text.slice(0, -1), `${text}\n`]) {
      const { doc } = await sliced(variant);
      expect(doc.toString()).toBe(wholeDocument(variant).toString());
    }
  });
});
