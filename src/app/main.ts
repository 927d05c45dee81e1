/**
 * The page: wires the editor, the gallery, the buttons, the language client, the render
 * controller and the worker pool together. Everything with behaviour of its own lives in its own
 * module; this file only connects them.
 */

import type { Text } from '@codemirror/state';
import type { Diagnostic } from '../scene-lang/index.ts';
import { BrowserPool } from '../workers/browser-pool.ts';
import { TRACE_ENGINES, engineAvailable, isTraceEngine } from '../tracer/kernel/engine.ts';
import { sharedFramesAvailable } from '../tracer/image/shared-frame.ts';
import { CanvasFit } from './canvas-fit.ts';
import { attachCanvasZoom } from './canvas-zoom.ts';
import { ProblemsPanel } from './problems-panel.ts';
import { CanvasPicker } from './canvas-picker.ts';
import { CameraGestures } from './camera-gestures.ts';
import { TextPreview } from './text-preview.ts';
import { DocumentParses } from './document-parse.ts';
import { valueHandles } from './value-handles.ts';
import { ItemOutline } from './item-outline.ts';
import { ReferencePanel } from './reference-panel.ts';
import { SceneTransfer, isShareFragment } from './scene-transfer.ts';
import { HUNG_WORKER } from '../workers/tile-pool.ts';
import { DraftSaver } from './draft-saver.ts';
import { Gallery } from './gallery.ts';
import { LanguageClient, type DocumentText } from './language-client.ts';
import { afterNextFrame } from './after-frame.ts';
import { SLICED_DOCUMENT_LENGTH, documentInSlices } from './document-slices.ts';
import { liveSetting } from './live-setting.ts';
import { RenderController } from './render-controller.ts';
import { RenderNotice } from './render-notice.ts';
import { RenderStatus, type RenderTrigger } from './render-status.ts';
import { downloadCanvasPng } from './downloads.ts';
import { DEFAULT_SCENE, GALLERY, decodeFragment, draftKeyOf, editorText, fetchScene, findScene, loadDraft, pageStorage, saveDraft, type GalleryScene } from './scene-library.ts';
import { SceneEditor, textChanges } from './scene-editor.ts';
import { ExportDialog } from './export-dialog.ts';
import { isOwnScene, MyScenes, OWN_SCENE_PREFIX } from './my-scenes.ts';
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

/**
 * `?engine=simd|scalar|js` makes every worker trace with that engine (a test hook: docs/browser-app.md),
 * if this page can run it (the CLI's `--engine` rule); an unknown or unavailable one is reported and ignored.
 */
const forcedEngine = new URLSearchParams(location.search).get('engine');
const usableEngine = forcedEngine !== null && isTraceEngine(forcedEngine) && engineAvailable(forcedEngine) ? forcedEngine : undefined;
const pool = new BrowserPool({
  onWorkerFailure: (reason) => showMessage('error', `A trace worker failed and was replaced: ${reason}`),
  engine: usableEngine,
});
if (forcedEngine !== null && !isTraceEngine(forcedEngine)) {
  showMessage('error', `?engine=${forcedEngine} is not an engine (${TRACE_ENGINES.join(', ')}): the workers choose their fastest`);
} else if (forcedEngine !== null && usableEngine === undefined) {
  showMessage('error', `?engine=${forcedEngine} cannot run here (this page's WebAssembly lacks what it needs, or may not be compiled): the workers choose their fastest`);
}
const status = new RenderStatus(element('#render-status'));
const gallery = new Gallery(element('#gallery'), GALLERY, (scene) => loadDraft(scene.key) !== null);
// Defect fixes of issue 20: Live turned back on renders the edits made while it was off, and
// the long-render notice goes with its render.
let editedSinceRender = false;
const live = liveSetting(liveBox, () => editedSinceRender && rayTrace('edit'));
const longRenderNotice = new RenderNotice();

/** Scenes whose edits storage refused (kept in memory only): closing the tab asks first. */
const unstored = new Set<string>();

const drafts = new DraftSaver((scene, edited, outcome, doc) => {
  if (outcome === 'refused' || outcome === 'too-large') unstored.add(scene.key);
  else unstored.delete(scene.key);
  myScenes.kept(scene, () => doc.toString());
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
    // The address bar holds a Share link no longer: show the scene's own (defect 5).
    if (shareLinkShown) {
      shareLinkShown = false;
      showFragmentOf(current);
    }
    // A length that differs says "edited" at once; an equal one waits for the draft's comparison.
    if (doc.length !== current.original.length) showEdited(true);
    editedSinceRender = true;
    // From after the frame that shows the keystroke, which its start would hold up.
    if (live.on) rayTrace('edit', performance.now(), 'after-frame');
  },
  onRun: () => rayTrace('key'),
  onCursor: () => picker.cursorMoved(),
});

const problems = new ProblemsPanel(element('#problems'), (diagnostic) => editor.reveal(diagnostic));

/** The diagnostics the editor and the problems panel show, as they were last given, and the editor's text then. */
let diagnosticsShown: { readonly revision: number; readonly diagnostics: readonly Diagnostic[]; readonly doc: Text } | null = null;

/** Shows diagnostics of `revision` in the editor if it is the text shown, with the test hooks (see docs/browser-app.md). */
function showDiagnostics(revision: number, diagnostics: readonly Diagnostic[]): void {
  if (revision !== language.revision) return;
  // The editor holds no document yet to mark: they wait for it.
  if (opening) {
    heldDiagnostics = { revision, diagnostics };
    return;
  }
  // A render of the revision shown brings its diagnostics again: showing them once more cost the
  // click an editor transaction, the panel's rebuild and their style and layout (ms on a small
  // scene). The same text object: the editor still holds them (a document put back is new text).
  const doc = editor.doc;
  const again = diagnosticsShown?.revision === revision && diagnosticsShown.diagnostics === diagnostics && diagnosticsShown.doc === doc;
  if (!again) {
    diagnosticsShown = { revision, diagnostics, doc };
    editor.showDiagnostics(diagnostics);
    problems.show(diagnostics);
    if (!diagnostics.some((d) => d.severity === 'error')) status.sceneFixed();
  }
  // The hooks say which revision's diagnostics were delivered, each time (a test that removes
  // them waits for the next delivery), though shown once.
  if (!again || editorElement.dataset.lintRevision !== String(revision) || editorElement.dataset.diagnostics === undefined) {
    editorElement.dataset.lintRevision = String(revision);
    editorElement.dataset.diagnostics = JSON.stringify(diagnostics.map(({ severity, line, column, message }) => ({ severity, line, column, message })));
  }
}

const language = new LanguageClient({
  onDiagnostics: showDiagnostics,
  onFailure: (message) => showMessage('error', message),
  shownText: (): DocumentText => textPreview.text ?? opening?.text ?? editor.doc,
  // A keystroke's build waits for the frame that shows it (after-frame.ts).
  sendEditsLater: afterNextFrame,
});

/**
 * `?frame=messages` keeps the painting on this thread, tiles coming as messages, where the page
 * could share a frame with its workers (a test hook: docs/browser-app.md).
 */
const sharedFrames = sharedFramesAvailable() && new URLSearchParams(location.search).get('frame') !== 'messages';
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
}, sharedFrames);

const picker = new CanvasPicker(canvas, editor, status, new ItemOutline(element<HTMLCanvasElement>('canvas#pick-overlay')));

// By hand (issue 20): camera and item gestures on the image, colour swatches and number
// scrubbing in the editor; their steps are rendered, not put in the editor, until they end.
// A gesture's step is an explicit request to see the view: it is rendered whatever Live says
// (else, with Live off, nothing showed and each frame waited its 1 s); the committed edit is
// rendered as Live decides, through the editor's onChange.
const textPreview = new TextPreview(editor.view, (changes, shown): number => {
  const revision: number = language.edit(textChanges(changes));
  picker.edited(revision, changes.desc);
  if (shown) rayTrace('edit');
  return revision;
});
const documentParses = new DocumentParses();
editor.addExtension(documentParses.extension);
new CameraGestures(canvas, element('#render-status'), { view: editor.view, picker, preview: textPreview, parses: documentParses });
editor.addExtension(valueHandles(() => textPreview));

function showEdited(edited: boolean): void {
  gallery.markEdited(current.key, edited);
  // An own scene is saved as it is edited, and has no shipped text to go back to.
  const own = isOwnScene(current);
  revertButton.disabled = own || !edited;
  sceneLabel.classList.toggle('edited', edited && !own);
}

function rayTrace(trigger: RenderTrigger, startedAt = performance.now(), when: 'now' | 'after-frame' = 'now'): void {
  editedSinceRender = false;
  if (when === 'after-frame') controller.startAfterFrame(trigger, startedAt);
  else void controller.start(trigger, startedAt);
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

/** Opens the own scene of a `my=ID` fragment, once the stored scenes are read; else says so. */
async function openOwnScene(fragment: string): Promise<void> {
  await myScenes.load();
  const scene = myScenes.fromFragment(fragment);
  if (scene) {
    showScene(scene);
    return;
  }
  showMessage('notice', `That scene is not in My scenes of this browser (it was deleted, or made in another browser); showing ${current.name}.`);
  showFragmentOf(current);
  if (!shownOnce) showScene(current);
}

/** Opens a shared link's scene; on failure the current scene stays (or, at start-up, the default one is shown). */
async function openSharedScene(fragment: string): Promise<void> {
  // A link this tab shared opens the scene it came from, with the work since (defect 5).
  const instead = myScenes.insteadOfLink(fragment);
  if (instead !== null) {
    history.replaceState(null, '', instead);
    const target = decodeFragment(instead.slice(1));
    if (target.startsWith(OWN_SCENE_PREFIX)) {
      await openOwnScene(target);
    } else {
      openFragment(instead);
      if (!shownOnce) showScene(current);
    }
    return;
  }
  await myScenes.load();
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
    void openSharedScene(fragment);
  } else if (fragment.startsWith('url=')) {
    if (fragment.slice(4) !== current.path) openUrlScene(fragment.slice(4));
  } else if (fragment.startsWith(OWN_SCENE_PREFIX)) {
    if (`#${fragment}` !== current.fragment) void openOwnScene(fragment);
  } else if (fragment && fragment !== current.key) {
    // By key, not by name: an own scene named like a gallery scene must not hide its card (defect 3).
    openScene(fragment);
  }
}

/** Whether any scene has been put in the editor yet (a failed `#url=` at start-up has none). */
let shownOnce = false;

/**
 * The big scene whose document is being built in slices (`documentInSlices`), and its text, until
 * `open` shows it; a newer `showScene` supersedes it (the token tells the build it was left).
 */
let opening: { readonly token: number; readonly text: string } | null = null;
let openingTokens = 0;
/** The shown text's diagnostics that came while its document was being built: shown once it is. */
let heldDiagnostics: { readonly revision: number; readonly diagnostics: readonly Diagnostic[] } | null = null;

/** The shown scene's whole text: the editor's, or while its document is built, the text it is built of. */
const shownSceneText = (): string => opening?.text ?? editor.text;

function showScene(scene: GalleryScene): void {
  // A gesture's preview (issue 20, by hand) is of the scene being left: its worker copy goes back first.
  textPreview.cancel();
  // The draft of the scene being left is written before `current` moves on.
  drafts.flush();
  shownOnce = true;
  current = scene;
  opening = null;
  heldDiagnostics = null;
  const own = isOwnScene(scene) ? myScenes.textOf(scene) : null;
  const stored = own ? (own.fromDraft ? own.text : null) : loadDraft(scene.key);
  const draft = stored === null ? null : editorText(stored);
  const text = draft ?? scene.original;
  const fresh = !editor.has(scene.key);
  // The one message of the whole text: a scene shown before is known to the worker already. It
  // goes first, so the worker parses while CodeMirror builds its document of the same text.
  picker.clear();
  const revision = fresh ? language.open(scene.key, text, scene.path) : language.show(scene.key, scene.path);
  editorElement.dataset.revision = String(revision);
  myScenes.shown(scene);
  gallery.select(scene.key);
  if (fresh && text.length >= SLICED_DOCUMENT_LENGTH) {
    // A big text's document is built a slice per task, the render asked for at once: the worker
    // parses, compiles and packs while the page builds, and no task of the page's is long.
    const token = ++openingTokens;
    opening = { token, text };
    editor.showOpening();
    rayTrace('open');
    void documentInSlices(text).then((doc) => {
      if (opening?.token !== token) return;
      opening = null;
      editor.open(scene.key, doc);
      showOpened(scene, own !== null, draft !== null);
      const held = heldDiagnostics;
      heldDiagnostics = null;
      if (held) showDiagnostics(held.revision, held.diagnostics);
    });
    return;
  }
  editor.open(scene.key, text);
  if (fresh) showOpened(scene, own !== null, draft !== null);
  else drafts.edited(scene, editor.doc);
  rayTrace('open');
}

/** The drafts' and the Edited mark's part of showing `scene` afresh (its text opened from `draft` or its original). */
function showOpened(scene: GalleryScene, own: boolean, fromDraft: boolean): void {
  // A draft is kept only while it differs from the original.
  drafts.opened(scene, editor.doc, !fromDraft);
  showEdited(fromDraft);
  // An own scene's draft is newer than its stored text: store it.
  if (own && fromDraft) drafts.edited(scene, editor.doc);
}

// My scenes (the user's own, in IndexedDB), New, and the question before closing with unstored edits.
/** Whether the address bar holds the link of the last Share (until the next edit). */
let shareLinkShown = false;
const myScenes = new MyScenes(
  {
    current: () => current,
    currentText: shownSceneText,
    show: (scene) => {
      showScene(scene);
      showFragmentOf(scene);
    },
    showDefault: () => {
      const scene = findScene(DEFAULT_SCENE) ?? GALLERY[0];
      showScene(scene);
      showFragmentOf(scene);
    },
    flush: () => drafts.flush(),
    hasUnstoredEdits: () => drafts.pending || unstored.size > 0,
    message: (kind, text, actions) => showMessage(kind, text, actions),
  },
  { panel: element('#my-scenes'), toggle: element('#my-scenes-toggle'), newButton: element('#new-scene'), badge: element('#own-badge') },
);

const transfer = new SceneTransfer({
  text: shownSceneText,
  sceneName: () => current.name,
  arrived: (arrival) => myScenes.arrived(arrival),
  shared: (fragment) => {
    shareLinkShown = true;
    myScenes.shared(fragment, fragmentOf(current));
  },
  message: (kind, text, actions) => showMessage(kind, text, actions),
});
transfer.attach(
  { share: element('#share'), open: element('#open'), download: element('#download') },
  element<HTMLInputElement>('#open-file'),
  editorElement,
);

// The reference, a side panel beside the editor; its Insert buttons edit at the cursor.
new ReferencePanel(element('#reference'), element<HTMLButtonElement>('#reference-open'), { insert: (lines) => editor.insertAtCursor(lines) });

// Export…: the scene as a PNG at any size (the on-screen render pauses while it traces).
const exporter = new ExportDialog(element<HTMLDialogElement>('dialog#export'), pool, {
  scene: () => ({ text: shownSceneText(), path: current.path, name: current.name }),
  // While the export holds the pool, renders asked for (Back, a hash change, Ray Trace) wait for it.
  pauseRender: () => controller.hold(),
  resumeRender: (wasRunning) => {
    if (!controller.release() && wasRunning) rayTrace('button');
  },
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
// An own scene's draft is dropped once its record is in IndexedDB: a removal there is no revert,
// but a sign to read the record again, which has the other tab's text if it is newer than ours.
window.addEventListener('storage', (event) => {
  if (event.storageArea !== null && event.storageArea !== pageStorage()) return;
  if (draftKeyOf(event.key) !== current.key) return;
  const scene = current;
  if (isOwnScene(scene) && event.newValue === null) {
    void myScenes.scenes.storedSince(scene).then((stored) => stored && current === scene && offerOtherTabText(scene, stored.text));
    return;
  }
  offerOtherTabText(scene, event.newValue ?? scene.original);
});

/** Another tab's text `theirs` for `scene`, open here: the user chooses which to keep. */
function offerOtherTabText(scene: GalleryScene, theirs: string): void {
  if (theirs === shownSceneText()) return;
  otherTabNotice?.remove();
  otherTabNotice = showMessage('notice', `${scene.name}.rt was changed in another tab.`, [
    ['Use the other tab’s text', () => current === scene && editor.replaceText(theirs)],
    ['Keep mine', () => current === scene && saveDraft(scene, shownSceneText())],
  ]);
}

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
    void openSharedScene(requested);
  } else if (requested.startsWith(OWN_SCENE_PREFIX)) {
    void openOwnScene(requested);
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
// The My scenes list fills in as the stored scenes are read.
void myScenes.load();
