/**
 * CodeMirror's document of a big text, built a slice of lines per task. `EditorState.create`
 * splits a whole text into its lines and builds their tree in one task: for a 100 000-sphere
 * scene (700 000 lines) that one task and its garbage held the page's thread for 150–250 ms.
 * Here each task splits one slice of whole lines and appends its tree, so the page answers
 * between slices while the language worker parses the same text.
 */

import { Text } from '@codemirror/state';

/** Texts at least this long are built in slices; a shorter one is one task's work anyway. */
export const SLICED_DOCUMENT_LENGTH = 1 << 20;

/** Characters per slice (about 40 000 lines of a sphere series; a few ms each). */
const SLICE_LENGTH = 1 << 19;

/** CodeMirror's own line split (`EditorState.create`'s default): so a sliced document has the same lines. */
const LINE_BREAK = /\r\n?|\n/;

/** Runs the next slice in a task of its own, without a timer's clamping of nested waits. */
export type NextTask = () => Promise<void>;

const channel = typeof MessageChannel === 'function' ? new MessageChannel() : null;
const waiting: (() => void)[] = [];
if (channel) channel.port1.onmessage = () => waiting.shift()?.();

export const nextTask: NextTask = () =>
  new Promise((resolve) => {
    if (!channel) return void setTimeout(resolve, 0);
    waiting.push(resolve);
    channel.port2.postMessage(null);
  });

/**
 * The document of `text`, equal to `Text.of(text.split(/\r\n?|\n/))`, built a slice per task.
 * Slices end just after a `\n`, so no line break (`\r\n` included) is cut in two; each slice's last
 * line (empty, after its `\n`) joins the next slice's first.
 */
export async function documentInSlices(text: string, next: NextTask = nextTask): Promise<Text> {
  let doc: Text | null = null;
  let from = 0;
  while (from < text.length || doc === null) {
    const cut = text.indexOf('\n', from + SLICE_LENGTH);
    const to = cut < 0 ? text.length : cut + 1;
    const slice = Text.of(text.slice(from, to).split(LINE_BREAK));
    doc = doc === null ? slice : doc.append(slice);
    from = to;
    if (from < text.length) await next();
  }
  return doc;
}
