/**
 * The parse a camera gesture starts with, on the 100 000-sphere scene: a whole parse (what each
 * gesture start did) against `DocumentParses` after a gesture's commit (an edit in the eye block)
 * and for the same document again. `npx tsx bench/gesture-start.ts`.
 */
import { EditorState } from '@codemirror/state';
import { sphereSeriesScene } from './sphere-series.ts';
import { parse } from '../src/scene-lang/index.ts';
import { DocumentParses } from '../src/app/document-parse.ts';
const text = sphereSeriesScene(100000);
let state = EditorState.create({ doc: text });
const time = (f: () => void) => { const t = performance.now(); f(); return performance.now() - t; };
const before: number[] = [];
for (let i = 0; i < 5; i++) before.push(time(() => parse(state.doc.toString())));
const parses = new DocumentParses();
parses.of(state.doc);
const after: number[] = [];
const eye = text.indexOf('eye');
for (let i = 0; i < 5; i++) {
  const coords = state.doc.toString().indexOf('coords', eye);
  const tr = state.update({ changes: { from: coords + 7, to: coords + 8, insert: String(i) } });
  parses.follow(tr); state = tr.state;
  after.push(time(() => parses.of(state.doc)));
}
const repeat = time(() => parses.of(state.doc));
console.log(`chars ${text.length}; whole parse ms: ${before.map((x) => x.toFixed(1)).join(' ')}; after an edit (reparse) ms: ${after.map((x) => x.toFixed(1)).join(' ')}; same doc ms: ${repeat.toFixed(3)}`);
const flatten = time(() => state.doc.toString());
console.log(`of which the document as one string: ${flatten.toFixed(1)} ms`);
