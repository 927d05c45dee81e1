/**
 * What the language worker does with each message, independent of the host (a browser worker,
 * the page's own thread when the worker failed, or a unit test): hold a `SceneDocument` per open
 * document, apply edits as they arrive, build the newest revision once the queued messages are
 * handled (so a burst of edits costs one build), post its diagnostics, and pack the built scene
 * when a render asks for it.
 */

import { PickMapSender, SceneDocument, pickMapOf, resizeScene, type AssetLoaders, type BuiltScene, type ImageResize } from '../scene-lang/index.ts';
import { packForWorkers, renderCostFacts, repackForWorkers, type PackedRevision } from '../tracer/index.ts';
import { joinParts, partCut, readHead, type ParsedPart } from '../scene-lang/parse-parts.ts';
import type { FromLanguageWorker, ToLanguageWorker } from './language-protocol.ts';
import type { ParseHelper } from './parse-helper.ts';

export type PostToPage = (message: FromLanguageWorker, transfer: ArrayBuffer[]) => void;

export interface LanguageWorkerOptions {
  /** Loads the textures and meshes a scene names (a kind without a loader is not loaded). */
  readonly loaders?: AssetLoaders;
  /**
   * Runs `work` after the messages already queued have been handled. By default a timer task:
   * messages that arrived before it run first, which is what makes a burst of edits one build.
   */
  readonly later?: (work: () => void) => void;
  /**
   * Reads a text from a cut on another thread: a big scene's first parse then runs on two cores
   * (`parse-parts.ts`). Without it every parse is this thread's.
   */
  readonly parseHelper?: ParseHelper;
}

interface OpenDocument {
  readonly document: SceneDocument;
  /** The revision of the document's current text. */
  revision: number;
  /** The text as opened, its cut and the helper's part of it, while that first parse is in two parts. */
  inParts: { readonly text: string; readonly cut: number; readonly part: Promise<ParsedPart | null> } | null;
}

/** A finished build: the document and revision it is of. */
interface Build {
  readonly docId: string;
  readonly revision: number;
  readonly result: BuiltScene;
}

const afterQueuedMessages = (work: () => void) => void setTimeout(work, 0);

export function createLanguageWorker(post: PostToPage, options: LanguageWorkerOptions = {}): (message: ToLanguageWorker) => void {
  const later = options.later ?? afterQueuedMessages;
  const documents = new Map<string, OpenDocument>();
  /** The document opened, edited or rendered last (the one shown): the one a build is for when no render waits. */
  let activeDocId: string | null = null;
  /** The newest build, kept so that a render of it does not build again. */
  let lastBuild: Build | null = null;
  let waitingRender: { readonly docId: string; readonly requestId: number; readonly resize?: ImageResize } | null = null;
  /**
   * The last scene packed and its packing, per document, so the next revision's render copies it
   * and rewrites only what an edit changed (`repackForWorkers`). Its buffer stays readable here:
   * shared memory is shared, and any other buffer is posted as a copy rather than handed over.
   */
  const lastPacked = new Map<string, PackedRevision>();
  /** The pick maps' columns sent last: the page keeps them when a revision's are the same. */
  const pickMaps = new PickMapSender();
  let scheduled = false;
  let working = false;
  /** A build or pack threw (a bug): nothing is retried until the next message, or it would loop. */
  let gaveUp = false;

  const fail = (error: unknown) => post({ type: 'failed', message: String((error as Error)?.stack ?? error) }, []);

  const isBuilt = (docId: string) => {
    const open = documents.get(docId);
    return open !== undefined && lastBuild !== null && lastBuild.docId === docId && lastBuild.revision === open.revision;
  };

  const schedule = () => {
    if (scheduled || working) return;
    scheduled = true;
    later(() => {
      scheduled = false;
      working = true;
      work()
        .catch((error) => {
          gaveUp = true;
          waitingRender = null;
          fail(error);
        })
        .finally(() => {
          working = false;
          // Messages that came during a build's texture loads still want their answer.
          if (needsWork()) schedule();
        });
    });
  };

  const needsWork = () => !gaveUp && (waitingRender !== null || (activeDocId !== null && !isBuilt(activeDocId)));

  async function work(): Promise<void> {
    while (needsWork()) {
      const docId = waitingRender?.docId ?? activeDocId!;
      const open = documents.get(docId);
      if (!open) throw new Error(`a render of ${docId}, which is not open`);
      if (!isBuilt(docId)) {
        const revision = open.revision;
        if (open.inParts) await parseInParts(open);
        const result = await open.document.build(options.loaders);
        lastBuild = { docId, revision, result };
        // Edits during the texture loads made this build stale: the loop builds the newest.
        if (open.revision !== revision) continue;
        post({ type: 'diagnostics', revision, diagnostics: result.diagnostics, ms: result.ms }, []);
      }
      const render = waitingRender;
      if (render === null || render.docId !== docId) continue;
      waitingRender = null;
      answerRender(render.requestId, lastBuild!, render.resize);
    }
  }

  /** The first parse of `open`'s text: up to the cut here while the helper reads from it, then joined. */
  async function parseInParts(open: OpenDocument): Promise<void> {
    const { text, cut, part } = open.inParts!;
    open.inParts = null;
    // Edited before the parse began: the helper's part is of an older text.
    if (open.document.text !== text) return;
    const started = performance.now();
    const head = readHead(text, cut);
    const tail = await part;
    // Edits that came meanwhile are parsed on from the whole text, as after any open.
    if (open.document.text === text) open.document.adoptParse(joinParts(text, head, tail), performance.now() - started);
  }

  function answerRender(requestId: number, build: Build, resize?: ImageResize): void {
    const { docId, revision, result } = build;
    if (!result.scene) {
      post({ type: 'not-rendered', revision, requestId, reason: 'errors' }, []);
      return;
    }
    const scene = resize ? resizeScene(result.scene, resize) : result.scene;
    if ('error' in scene) {
      post({ type: 'not-rendered', revision, requestId, reason: 'size', message: scene.error }, []);
      return;
    }
    const started = performance.now();
    const previous = lastPacked.get(docId);
    const packed = previous ? repackForWorkers(previous, scene) : packForWorkers(scene);
    // A resized scene is a one-off: the next revision's repack starts from the scene as written.
    if (!resize) lastPacked.set(docId, { scene, packed });
    const ms = { pack: performance.now() - started };
    // The document has not been edited since this build (a render waits for the newest build), so
    // its parse is the one the scene was compiled from, at this text's offsets. The packing is
    // not handed over: it stays readable here for the next revision's repack.
    const { update, transfer } = pickMaps.update(pickMapOf(scene, documents.get(build.docId)!.document.parse().ast));
    post({ type: 'scene', revision, requestId, packed, pickMap: update, cost: renderCostFacts(packed), ms }, transfer);
  }

  function handle(message: ToLanguageWorker): void {
    gaveUp = false;
    switch (message.type) {
      case 'open': {
        // A big text's first parse starts on the helper at once; this thread's half runs when it builds.
        const cut = options.parseHelper ? partCut(message.text) : -1;
        const inParts = cut > 0 ? { text: message.text, cut, part: options.parseHelper!(message.text, cut) } : null;
        documents.set(message.docId, { document: new SceneDocument(message.text, message.scenePath), revision: message.revision, inParts });
        lastPacked.delete(message.docId);
        if (lastBuild?.docId === message.docId) lastBuild = null;
        activeDocId = message.docId;
        break;
      }
      case 'edit': {
        const open = documents.get(message.docId);
        if (!open) throw new Error(`an edit of ${message.docId}, which is not open`);
        open.document.edit(message.changes);
        open.revision = message.revision;
        activeDocId = message.docId;
        break;
      }
      case 'render':
        waitingRender = { docId: message.docId, requestId: message.requestId, resize: message.resize };
        activeDocId = message.docId;
        break;
    }
    schedule();
  }

  return (message) => {
    try {
      handle(message);
    } catch (error) {
      fail(error);
    }
  };
}
