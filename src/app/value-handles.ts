/**
 * Numbers and colours by hand in the editor: a swatch beside every `RRGGBB` value (a CodeMirror
 * widget) opens the browser's colour picker, and Alt-drag on a number scrubs it, one step of its
 * last written digit per 4 pixels (Shift: ten). While the picker or the drag runs each value is
 * rendered live through `TextPreview`; the end is one undoable edit.
 */

import type { Extension } from '@codemirror/state';
import { Decoration, EditorView, ViewPlugin, WidgetType, type DecorationSet, type ViewUpdate } from '@codemirror/view';
import { COLOUR_DIGITS_IN_TEXT } from '../scene-lang/value-words.ts';
import { enclosingBlock } from './enclosing-block.ts';
import type { TextPreview } from './text-preview.ts';
import { colourText, inputColour, scrubNumber, scrubbable, valueTokens, type ValueToken } from './value-tokens.ts';
import './value-handles.css';

/** Pixels of drag per step of a scrubbed number. */
const PIXELS_PER_STEP = 4;

/** The value tokens of the line at `pos` (of its enclosing block's keys). */
function tokensOfLine(view: EditorView, pos: number): ValueToken[] {
  const line = view.state.doc.lineAt(pos);
  const block = enclosingBlock(view.state.doc, line.from);
  if (block === null || block === 'unknown') return [];
  return valueTokens(line.text, line.from, block);
}

class SwatchWidget extends WidgetType {
  constructor(readonly colour: string) {
    super();
  }

  override eq(other: SwatchWidget): boolean {
    return other.colour === this.colour;
  }

  toDOM(): HTMLElement {
    const swatch = document.createElement('span');
    swatch.className = 'cm-colour-swatch';
    swatch.style.backgroundColor = inputColour(this.colour);
    swatch.setAttribute('role', 'button');
    swatch.setAttribute('aria-label', `Pick a colour for ${this.colour}`);
    swatch.title = 'Pick a colour';
    return swatch;
  }

  override ignoreEvent(): boolean {
    return false;
  }
}

/** The swatches of the lines in view. */
function swatches(view: EditorView): DecorationSet {
  const marks = [];
  for (const { from, to } of view.visibleRanges) {
    for (let pos = from; pos <= to; ) {
      const line = view.state.doc.lineAt(pos);
      if (COLOUR_DIGITS_IN_TEXT.test(line.text)) {
        for (const token of tokensOfLine(view, line.from)) {
          if (token.kind === 'colour') marks.push(Decoration.widget({ widget: new SwatchWidget(token.text), side: -1 }).range(token.from));
        }
      }
      pos = line.to + 1;
    }
  }
  return Decoration.set(marks);
}

/** Opens the colour input for the colour token at `pos`; its changes are previewed, its `change` committed. */
function pickColour(view: EditorView, preview: TextPreview, pos: number, anchor: HTMLElement): void {
  const token = tokensOfLine(view, pos).find((t) => t.kind === 'colour' && t.from === pos);
  if (!token) return;
  const input = document.createElement('input');
  input.type = 'color';
  input.className = 'colour-picker-input';
  input.setAttribute('aria-label', `Colour ${token.text}`);
  input.value = inputColour(token.text);
  const box = anchor.getBoundingClientRect();
  input.style.left = `${box.left}px`;
  input.style.top = `${box.bottom}px`;
  document.body.append(input);
  preview.begin();
  const edit = () => [{ from: token.from, to: token.to, insert: colourText(input.value, token.text) }];
  let closed = false;
  const done = (write: boolean) => {
    // Removing the input blurs it: the blur that follows a change must do nothing.
    if (closed) return;
    closed = true;
    if (write) preview.commit('input.colour', edit());
    else preview.cancel();
    input.remove();
  };
  input.addEventListener('input', () => preview.step(edit()));
  input.addEventListener('change', () => done(true));
  input.addEventListener('blur', () => done(input.value !== inputColour(token.text)));
  input.focus();
  try {
    input.showPicker();
  } catch {
    input.click();
  }
}

/** Alt-drag from a number token: each step previewed at the next frame, the release committed. */
function scrub(view: EditorView, preview: TextPreview, token: ValueToken, start: MouseEvent): void {
  preview.begin();
  view.dom.dataset.scrubbing = '';
  let steps = 0;
  let frame = 0;
  const edit = () => [{ from: token.from, to: token.to, insert: scrubNumber(token.text, steps, token.kind) }];
  const move = (event: MouseEvent) => {
    const pixels = event.clientX - start.clientX;
    steps = Math.trunc(pixels / PIXELS_PER_STEP) * (event.shiftKey ? 10 : 1);
    frame ||= requestAnimationFrame(() => {
      frame = 0;
      preview.step(edit());
    });
  };
  const up = () => {
    window.removeEventListener('mousemove', move, true);
    window.removeEventListener('mouseup', up, true);
    if (frame) cancelAnimationFrame(frame);
    delete view.dom.dataset.scrubbing;
    if (steps === 0) preview.cancel();
    else preview.commit('input.scrub', edit());
  };
  window.addEventListener('mousemove', move, true);
  window.addEventListener('mouseup', up, true);
}

/** The editor extension: swatches, the colour picker and Alt-drag scrubbing, all through `preview`. */
export function valueHandles(preview: () => TextPreview): Extension {
  const swatchPlugin = ViewPlugin.fromClass(
    class {
      decorations: DecorationSet;
      constructor(view: EditorView) {
        this.decorations = swatches(view);
      }
      update(update: ViewUpdate) {
        if (update.docChanged || update.viewportChanged) this.decorations = swatches(update.view);
      }
    },
    { decorations: (plugin) => plugin.decorations },
  );
  return [
    swatchPlugin,
    EditorView.domEventHandlers({
      mousedown(event, view) {
        const target = event.target as HTMLElement;
        if (target.classList?.contains('cm-colour-swatch')) {
          event.preventDefault();
          pickColour(view, preview(), view.posAtDOM(target), target);
          return true;
        }
        if (!event.altKey || event.button !== 0) return false;
        const pos = view.posAtCoords({ x: event.clientX, y: event.clientY });
        if (pos === null) return false;
        const token = tokensOfLine(view, pos).find((t) => scrubbable(t) && t.from <= pos && pos <= t.to);
        if (!token) return false;
        event.preventDefault();
        scrub(view, preview(), token, event);
        return true;
      },
    }),
  ];
}
