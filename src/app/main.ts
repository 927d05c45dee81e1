/**
 * The page: wires the editor, the gallery, the buttons, the language client, the render
 * controller and the worker pool together. Everything with behaviour of its own lives in its own
 * module; this file only connects them.
 */

import type { Text } from '@codemirror/state';
import type { Diagnostic } from '../scene-lang/index.ts';
import { BrowserPool } from '../workers/browser-pool.ts';
import { TRACE_ENGINES, isTraceEngine } from '../tracer/kernel/engine.ts';
import { CanvasFit } from './canvas-fit.ts';
import { attachCanvasZoom } from './canvas-zoom.ts';
import { ProblemsPanel } from './problems-panel.ts';
import { CanvasPicker } from './canvas-picker.ts';
import { CameraGestures } from './camera-gestures.ts';
import { TextPreview } from './text-preview.ts';
import { valueHandles } from './value-handles.ts';
import { ItemOutline } from './item-outline.ts';
import { ReferencePanel } from './reference-panel.ts';
import { SceneTransfer, isShareFragment } from './scene-transfer.ts';
import { HUNG_WORKER } from '../workers/tile-pool.ts';
import { DraftSaver } from './draft-saver.ts';
import { Gallery } from './gallery.ts';
import { LanguageClient } from './language-client.ts';
import { liveSetting } from './live-setting.ts';
import { RenderController } from './render-controller.ts';
import { RenderNotice } from './render-notice.ts';
import { RenderStatus, type RenderTrigger } from './render-status.ts';
import { downloadCanvasPng } from './downloads.ts';
import { DEFAULT_SCENE, GALLERY, decodeFragment, draftKeyOf, editorText, fetchScene, findScene, loadDraft, pageStorage, saveDraft, type GalleryScene } from './scene-library.ts';
import { SceneEditor, textChanges } from './scene-editor.ts';
import { ExportDialog } from './export-dialog.ts';
import './app.css';
import './narrow-layout.css';

function element<T extends HTMLElement>(selector: string): T {
  const found = document.querySelector<T>(selector);
  if (!found) throw new Error(`the page has no ${selector}`);
  return found;
}

const canvas = element<HTMLCanvasElement>('canvas#render');
const runButton = element<HTMLButtonElement>('#run');
const stopButton = element<HTMLButtonElement>('#stop');
const saveButton = element<HTMLButtonElement>('#save');
const revertButton = element<HTMLButtonElement>('#revert');
const sceneLabel = element<HTMLElement>('#scene-name');
const messages = element<HTMLElement>('#messages');
const editorElement = element<HTMLElement>('#editor');
const liveBox = element<HTMLInputElement>('#live');
const actualSizeButton = element<HTMLButtonElement>('#actual-size');

/** A button in a message: its label and what it does (the message closes after). */
type MessageAction = readonly [label: string, act: () => void];

/** Shows a short message under the canvas; worker errors and notices go here. Text is only ever inserted as text. */
function showMessage(kind: 'error' | 'notice', text: string, actions: readonly MessageAction[] = []): HTMLElement {
  // The same message again (a link opened twice, a worker replaced again) is one line with a count.
  for (const shown of messages.querySelectorAll<HTMLElement>('.message')) {
    if (shown.dataset.kind !== kind || shown.dataset.text !== text || actions.length > 0) continue;
    const count = Number(shown.dataset.count ?? 1) + 1;
    shown.dataset.count = String(count);
    const badge = shown.querySelector<HTMLElement>('.message-count') ?? shown.insertBefore(document.createElement('span'), shown.querySelector('.message-close'));
    badge.className = 'message-count';
    badge.textContent = `×${count}`;
    messages.prepend(shown);
    return shown;
  }
  const item = document.createElement('div');
  item.className = `message ${kind}`;
  item.dataset.kind = kind;
  item.dataset.text = text;
  const body = item.appendChild(document.createElement('span'));
  body.className = 'message-text';
  body.textContent = text;
  for (const [label, act] of actions) {
    const action = item.appendChild(document.createElement('button'));
    action.className = 'message-action';
    action.textContent = label;
    action.addEventListener('click', () => {
      item.remove();
      act();
    });
  }
  const close = item.appendChild(document.createElement('button'));
  close.className = 'message-close';
  close.textContent = '×';
  close.setAttribute('aria-label', 'Dismiss');
  close.addEventListener('click', () => item.remove());
  messages.prepend(item);
  while (messages.childElementCount > 4) messages.lastElementChild?.remove();
  return item;
}

/** Storage refused a draft (full, blocked, broken): said once per page, since edits stay in the editor's memory. */
let toldStorageFailed = false;
/** Scenes too long for storage, each said once. */
const toldTooLarge = new Set<string>();

let current: GalleryScene = findScene(DEFAULT_SCENE) ?? GALLERY[0];

/** `?engine=simd|scalar|js` makes every worker trace with that engine (a test hook: docs/browser-app.md). */
const forcedEngine = new URLSearchParams(location.search).get('engine');
const pool = new BrowserPool({
  onWorkerFailure: (reason) => showMessage('error', `A trace worker failed and was replaced: ${reason}`),
  engine: forcedEngine !== null && isTraceEngine(forcedEngine) ? forcedEngine : undefined,
});
if (forcedEngine !== null && !isTraceEngine(forcedEngine)) {
  showMessage('error', `?engine=${forcedEngine} is not an engine (${TRACE_ENGINES.join(', ')}): the workers choose their fastest`);
}
const status = new RenderStatus(element('#render-status'));
const gallery = new Gallery(element('#gallery'), GALLERY, (scene) => loadDraft(scene.key) !== null);
// Defect fixes of issue 20: Live turned back on renders the edits made while it was off, and
// the long-render notice goes with its render.
let editedSinceRender = false;
const live = liveSetting(liveBox, () => editedSinceRender && rayTrace('edit'));
const longRenderNotice = new RenderNotice();

const drafts = new DraftSaver((scene, edited, outcome) => {
  if (scene === current) showEdited(edited);
  else gallery.markEdited(scene.key, edited);
  if (outcome === 'refused' && !toldStorageFailed) {
    toldStorageFailed = true;
    showMessage('error', 'This browser’s storage refused your edits (it is full or blocked). They are kept while this page is open; copy them somewhere before you close it.');
  } else if (outcome === 'too-large' && !toldTooLarge.has(scene.key)) {
    toldTooLarge.add(scene.key);
    showMessage('notice', `${scene.name}.rt is too long for this browser’s storage: your edits are kept while this page is open, but not after you close or reload it.`);
  }
});

const editor = new SceneEditor(editorElement, {
  onChange: (changes, doc, mapping) => {
    // Typing during a gesture (issue 20, by hand) ends its preview: the worker goes back to the editor's text first.
    textPreview.cancel();
    const revision = language.edit(changes);
    editorElement.dataset.revision = String(revision);
    picker.edited(revision, mapping);
    drafts.edited(current, doc);
    // A length that differs says "edited" at once; an equal one waits for the draft's comparison.
    if (doc.length !== current.original.length) showEdited(true);
    editedSinceRender = true;
    if (live.on) rayTrace('edit');
  },
  onRun: () => rayTrace('key'),
  onCursor: () => picker.cursorMoved(),
});

const problems = new ProblemsPanel(element('#problems'), (diagnostic) => editor.reveal(diagnostic));

/** Shows diagnostics of `revision` in the editor if it is the text shown, with the test hooks (see docs/browser-app.md). */
function showDiagnostics(revision: number, diagnostics: readonly Diagnostic[]): void {
  if (revision !== language.revision) return;
  editor.showDiagnostics(diagnostics);
  problems.show(diagnostics);
  if (!diagnostics.some((d) => d.severity === 'error')) status.sceneFixed();
  editorElement.dataset.lintRevision = String(revision);
  editorElement.dataset.diagnostics = JSON.stringify(diagnostics.map(({ severity, line, column, message }) => ({ severity, line, column, message })));
}

const language = new LanguageClient({
  onDiagnostics: showDiagnostics,
  onFailure: (message) => showMessage('error', message),
  shownText: (): Text => textPreview.text ?? editor.doc,
});

const controller = new RenderController(language, pool, canvas, status, {
  onDiagnostics: showDiagnostics,
  // A dead worker is already reported by the pool; what is left are tiles the tracer failed.
  onWorkerError: (message) => {
    if (message.startsWith(HUNG_WORKER)) showMessage('notice', `A trace worker stopped answering and was replaced: ${message.slice(HUNG_WORKER.length + 2)}.`);
    else if (!message.startsWith('a worker died')) showMessage('error', `A tile failed and is traced again: ${message}`);
  },
  onRunningChange: (running) => {
    stopButton.disabled = !running;
    longRenderNotice.end();
  },
  onLongRender: (ms) =>
    longRenderNotice.show(
      showMessage('notice', `This render will take about ${Math.round(ms / 1000)} s (an estimate from this machine’s last renders); Stop ends it and keeps what is painted.`),
    ),
  sceneKey: () => current.key,
  onSceneShown: (scene) => {
    picker.show(scene);
    exporter.sceneShown(scene.packed);
  },
  onItemIds: (pixels) => picker.rendered(pixels),
  onImageRestored: ({ scene, itemIds }) => picker.restored(scene, itemIds),
});

const picker = new CanvasPicker(canvas, editor, status, new ItemOutline(element<HTMLCanvasElement>('canvas#pick-overlay')));

// By hand (issue 20): camera and item gestures on the image, colour swatches and number
// scrubbing in the editor; their steps are rendered, not put in the editor, until they end.
const textPreview = new TextPreview(editor.view, (changes): number => {
  const revision: number = language.edit(textChanges(changes));
  picker.edited(revision, changes.desc);
  if (live.on) rayTrace('edit');
  return revision;
});
new CameraGestures(canvas, element('#render-status'), { view: editor.view, picker, preview: textPreview });
editor.addExtension(valueHandles(() => textPreview));

function showEdited(edited: boolean): void {
  gallery.markEdited(current.key, edited);
  revertButton.disabled = !edited;
  sceneLabel.classList.toggle('edited', edited);
}

function rayTrace(trigger: RenderTrigger, startedAt = performance.now()): void {
  editedSinceRender = false;
  void controller.start(trigger, startedAt);
}

/** The fragment that opens a scene: `#NAME` for a gallery scene, `#url=…` for another. */
const fragmentOf = (scene: GalleryScene) =>
  scene.fragment ?? (scene.key === scene.name ? `#${scene.name}` : `#url=${encodeURIComponent(scene.path)}`);

function openScene(name: string): void {
  const scene = findScene(name);
  if (!scene) {
    showMessage('notice', `There is no scene named “${name}”; showing ${current.name}.`);
    history.replaceState(null, '', fragmentOf(current));
    return;
  }
  showScene(scene);
}

/** Opens a scene fetched from a URL; on failure the current scene stays and the reason is shown. */
function openUrlScene(url: string): void {
  fetchScene(url).then(showScene, (error: Error) => {
    showMessage('error', `${error.message}; showing ${current.name}.`);
    history.replaceState(null, '', fragmentOf(current));
    // A link that opened the page: nothing is shown yet, so show what the message promises.
    if (!shownOnce) showScene(current);
  });
}

/** Puts the fragment that opens `scene` in the address bar (none for a scene from a file). */
function showFragmentOf(scene: GalleryScene): void {
  history.replaceState(null, '', fragmentOf(scene) || location.pathname + location.search);
}

/** Opens a shared link's scene; on failure the current scene stays (or, at start-up, the default one is shown). */
function openSharedScene(fragment: string): void {
  void transfer.openShared(fragment).then((opened) => {
    if (opened) return;
    showFragmentOf(current);
    if (!shownOnce) showScene(current);
  });
}

/** Opens `hash` (`#NAME`, `#url=…` or `#scene=…`) unless it names the scene already open. */
function openFragment(hash: string): void {
  const fragment = decodeFragment(hash.slice(1));
  if (isShareFragment(fragment)) {
    if (`#${fragment}` !== current.fragment) openSharedScene(fragment);
  } else if (fragment.startsWith('url=')) {
    if (fragment.slice(4) !== current.path) openUrlScene(fragment.slice(4));
  } else if (fragment && fragment !== current.name) {
    openScene(fragment);
  }
}

/** Whether any scene has been put in the editor yet (a failed `#url=` at start-up has none). */
let shownOnce = false;

function showScene(scene: GalleryScene): void {
  // A gesture's preview (issue 20, by hand) is of the scene being left: its worker copy goes back first.
  textPreview.cancel();
  // The draft of the scene being left is written before `current` moves on.
  drafts.flush();
  shownOnce = true;
  current = scene;
  const stored = loadDraft(scene.key);
  const draft = stored === null ? null : editorText(stored);
  const fresh = !editor.has(scene.key);
  // The one message of the whole text: a scene shown before is known to the worker already. It
  // goes first, so the worker parses while CodeMirror builds its document of the same text.
  picker.clear();
  const revision = fresh ? language.open(scene.key, draft ?? scene.original, scene.path) : language.show(scene.key, scene.path);
  editor.open(scene.key, draft ?? scene.original);
  editorElement.dataset.revision = String(revision);
  sceneLabel.textContent = `${scene.name}.rt`;
  document.title = `${scene.name}.rt · rt studio`;
  gallery.select(scene.key);
  // A draft is kept only while it differs from the original; a kept editor state is compared afresh.
  if (fresh) {
    drafts.opened(scene, editor.doc, draft === null);
    showEdited(draft !== null);
  } else {
    drafts.edited(scene, editor.doc);
  }
  rayTrace('open');
}

const transfer = new SceneTransfer({
  text: () => editor.text,
  sceneName: () => current.name,
  open: (scene) => {
    showScene(scene);
    showFragmentOf(scene);
  },
  message: (kind, text, actions) => showMessage(kind, text, actions),
});
transfer.attach(
  { share: element('#share'), open: element('#open'), download: element('#download') },
  element<HTMLInputElement>('#open-file'),
  editorElement,
);

const reference = new ReferencePanel(element<HTMLDialogElement>('dialog#reference'));
element('#reference-open').addEventListener('click', () => reference.open());

// Export…: the scene as a PNG at any size (the on-screen render pauses while it traces).
const exporter = new ExportDialog(element<HTMLDialogElement>('dialog#export'), pool, {
  scene: () => ({ text: editor.text, path: current.path, name: current.name }),
  pauseRender: () => {
    const running = controller.running;
    controller.stop();
    return running;
  },
  resumeRender: () => rayTrace('button'),
});
element('#export-open').addEventListener('click', () => exporter.open());

const canvasFit = new CanvasFit(canvas, element('.canvas-frame'));
actualSizeButton.addEventListener('click', () => {
  canvasFit.mode = canvasFit.mode === 'actual' ? 'fit' : 'actual';
  actualSizeButton.setAttribute('aria-pressed', String(canvasFit.mode === 'actual'));
});
// By hand (issue 20): 2× and 4× zoom, panned by a right-button drag.
attachCanvasZoom(canvasFit, element('.canvas-frame'), [element<HTMLButtonElement>('#zoom-2'), element<HTMLButtonElement>('#zoom-4')], actualSizeButton);

runButton.addEventListener('click', (event) => rayTrace('button', event.timeStamp || performance.now()));
stopButton.addEventListener('click', () => controller.stop());
saveButton.addEventListener('click', () => {
  downloadCanvasPng(canvas, `${current.name}.png`).catch((error: Error) => showMessage('error', error.message));
});
revertButton.addEventListener('click', () => {
  // One undoable change: Ctrl-Z brings the edits back.
  editor.replaceText(current.original);
  showMessage('notice', `${current.name}.rt is back to the original text (Ctrl/Cmd-Z undoes this).`);
});
// Ctrl/Cmd-Enter anywhere on the page (the editor has its own binding, which runs first).
window.addEventListener('keydown', (event) => {
  if (event.key === 'Enter' && (event.ctrlKey || event.metaKey) && !event.defaultPrevented) {
    event.preventDefault();
    rayTrace('key', event.timeStamp || performance.now());
  }
});
window.addEventListener('hashchange', () => openFragment(location.hash));

// Another tab saved a draft of the scene open here: say so and let the user choose, rather than
// let the next keystroke in either tab overwrite the other silently.
let otherTabNotice: HTMLElement | null = null;
window.addEventListener('storage', (event) => {
  if (event.storageArea !== null && event.storageArea !== pageStorage()) return;
  if (draftKeyOf(event.key) !== current.key) return;
  const scene = current;
  const theirs = event.newValue ?? scene.original;
  if (theirs === editor.text) return;
  otherTabNotice?.remove();
  otherTabNotice = showMessage('notice', `${scene.name}.rt was changed in another tab.`, [
    ['Use the other tab’s text', () => current === scene && editor.replaceText(theirs)],
    ['Keep mine', () => current === scene && saveDraft(scene, editor.text)],
  ]);
});

const isolated = globalThis.crossOriginIsolated === true && typeof SharedArrayBuffer === 'function';
element('#environment').textContent =
  `${pool.size} trace worker${pool.size === 1 ? '' : 's'} · ` +
  (isolated ? 'cross-origin isolated (SharedArrayBuffer available)' : 'not cross-origin isolated (no SharedArrayBuffer)');
element('#environment').dataset.isolated = String(isolated);

if (GALLERY.length === 0) {
  showMessage('error', 'No scenes were bundled: scenes/*.rt is empty.');
} else {
  const requested = decodeFragment(location.hash.slice(1));
  if (isShareFragment(requested)) {
    openSharedScene(requested);
  } else if (requested.startsWith('url=')) {
    openUrlScene(requested.slice(4));
  } else {
    if (requested && findScene(requested)) current = findScene(requested)!;
    else if (requested) showMessage('notice', `There is no scene named “${requested}”; showing ${current.name}.`);
    history.replaceState(null, '', `#${current.name}`);
    openScene(current.name);
  }
  // Focused without scrolling the page: on a phone the editor is below the image, which stays in view.
  editor.view.contentDOM.focus({ preventScroll: true });
}
