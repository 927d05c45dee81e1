/**
 * The page's side of the language worker: it owns the worker, numbers every version of every
 * document it sends, passes on the diagnostics of the text the editor shows (and drops those of a
 * text already edited further), and answers a render with the packed scene of the newest text.
 * The worker builds each revision once, for the linter and a render alike.
 *
 * When the worker cannot start, throws or dies, the page says so and runs the same worker core on
 * its own thread, for scenes up to `IN_PAGE_LANGUAGE_LIMIT`; a larger scene is refused with a
 * message rather than freezing the page.
 */

import { PickMapReceiver, type Diagnostic, type ImageResize, type PickMap, type TextChange } from '../scene-lang/index.ts';
import type { PackedScene, RenderCostFacts } from '../tracer/index.ts';
import type { FromLanguageWorker, ToLanguageWorker } from '../workers/language-protocol.ts';
import { createLanguageWorker } from '../workers/language-worker-core.ts';
import { loadBrowserMeshes } from '../meshes/browser-meshes.ts';
import { loadBrowserTextures } from '../textures/browser-textures.ts';

/**
 * The longest scene checked and packed on the page's own thread once the worker failed, in
 * characters. Opening one there costs its whole parse, compile and pack in one task, about
 * 0.05 ms per kB (400 ms for the 8.4 MB scene of 100 000 spheres; `npm run bench -- --language`),
 * and each edit's render a repack proportional to the scene: a 1 MB scene keeps both within a
 * frame or three, and much longer ones would make the page stutter at every keystroke.
 */
export const IN_PAGE_LANGUAGE_LIMIT = 1_000_000;

/**
 * How long a render may wait for the language worker before it counts as hung (a loop in the
 * parser or compiler, which sends no event), for a text of `characters`: ten seconds, and one
 * more per megabyte (the million-sphere scene's 84 MB build and pack take about 5 s).
 */
export function languageDeadlineMs(characters: number): number {
  return 10_000 + characters / 1000;
}

/** A document as the client reads it, only when a new host must be told its whole text. */
export interface DocumentText {
  readonly length: number;
  toString(): string;
}

export interface LanguageClientOptions {
  /** The diagnostics of the revision the editor shows, as soon as they are known. */
  onDiagnostics(revision: number, diagnostics: readonly Diagnostic[]): void;
  /** Something the user should know: the worker failed, a scene is too large to check. */
  onFailure(message: string): void;
  /** The text of the document shown, read only when a host must be told it whole (the worker was replaced). */
  shownText(): DocumentText;
  /** Starts the worker; tests pass one that fails. */
  startWorker?: () => Worker;
  /** How long a render may wait for the worker (`languageDeadlineMs` by default; tests pass a short one). */
  deadlineMs?: (characters: number) => number;
  /**
   * When keystrokes' edits go out: `send` is called once for the edits since the last call (the
   * page passes `afterNextFrame`, so the worker's build does not take the cores while the frame
   * that shows the keystroke is drawn). At once by default. Anything else sent first sends them.
   */
  sendEditsLater?: (send: () => void) => void;
}

/** What a render gets: a revision's diagnostics, and its packed scene unless it has errors. */
export interface RenderableScene {
  readonly revision: number;
  readonly diagnostics: readonly Diagnostic[];
  /** Null when the revision has errors. */
  readonly packed: PackedScene | null;
  /** Which blocks of the revision's text drew each item (null with `packed`). */
  readonly pickMap: PickMap | null;
  /** What its render's time grows with, for the estimate; null when it has errors. */
  readonly cost: RenderCostFacts | null;
  /** Milliseconds packing took. */
  readonly msPack: number;
  /** Why a render asked at another size was refused (it passes the language's limits); null otherwise. */
  readonly sizeProblem?: string;
}

/** A render request that a newer one replaced before it was answered. */
export class RenderSuperseded extends Error {
  constructor() {
    super('a newer render was asked for');
    this.name = 'RenderSuperseded';
  }
}

/** Where the language work runs: its port, and whether it is the worker or the page itself. */
interface LanguageHost {
  readonly inPage: boolean;
  post(message: ToLanguageWorker): void;
  close(): void;
}

const defaultWorker = () => new Worker(new URL('../workers/language-worker.ts', import.meta.url), { type: 'module', name: 'language' });

const megabytes = (characters: number) => `${(characters / 1e6).toFixed(1)} MB`;

export class LanguageClient {
  private host: LanguageHost;
  private nextRevision = 1;
  private nextRequestId = 1;
  /** Each open document's newest revision, and the revision the host holds of it. */
  private readonly revisions = new Map<string, number>();
  private readonly told = new Map<string, number>();
  /** Documents too large for the page's own thread, already said so. */
  private readonly refused = new Set<string>();
  private shown: { readonly docId: string; readonly scenePath: string } | null = null;
  /** The diagnostics last received, whichever revision they are of. */
  private lastDiagnostics: { readonly revision: number; readonly diagnostics: readonly Diagnostic[] } | null = null;
  /** The scene last packed: a render of the same revision reuses it (and the trace workers keep it). */
  private lastScene: RenderableScene | null = null;
  private waiting: {
    readonly requestId: number;
    /** Asked at another size: its scene is not the text's own, so it is not kept for reuse. */
    readonly resize: ImageResize | undefined;
    readonly resolve: (scene: RenderableScene) => void;
    readonly reject: (error: Error) => void;
  } | null = null;
  /** The hang deadline of the render waiting, and the revision a worker last hung on. */
  private deadline: ReturnType<typeof setTimeout> | null = null;
  private hungOn = 0;
  /** The pick maps' columns the host sent last (a host that replaces one sends its first whole). */
  private readonly pickMaps = new PickMapReceiver();
  /** Edits numbered and waiting for `sendEditsLater`, in order (for the host they were numbered for). */
  private unsent: ToLanguageWorker[] = [];

  constructor(private readonly options: LanguageClientOptions) {
    this.host = this.startHost();
  }

  /** Whether the language work runs on the page's own thread (the worker failed or could not start). */
  get inPage(): boolean {
    return this.host.inPage;
  }

  /** The newest revision of the document shown (0 before any). */
  get revision(): number {
    return this.shown ? (this.revisions.get(this.shown.docId) ?? 0) : 0;
  }

  /** Shows a document whose text is `text` (new, or replacing what was known of it); returns its revision. */
  open(docId: string, text: string, scenePath: string): number {
    const revision = this.nextRevision++;
    this.revisions.set(docId, revision);
    this.shown = { docId, scenePath };
    this.refused.delete(docId);
    this.tell(docId, text);
    return revision;
  }

  /** Shows a document opened before, as it was left; returns its revision. */
  show(docId: string, scenePath: string): number {
    this.shown = { docId, scenePath };
    return this.revisions.get(docId) ?? this.open(docId, this.options.shownText().toString(), scenePath);
  }

  /** The shown document changed by `changes`; returns the new revision. */
  edit(changes: readonly TextChange[]): number {
    const docId = this.shown!.docId;
    const revision = this.nextRevision++;
    this.revisions.set(docId, revision);
    if (this.told.has(docId)) {
      this.told.set(docId, revision);
      this.sendEdit({ type: 'edit', docId, revision, changes });
    } else {
      this.tell(docId, this.options.shownText());
    }
    return revision;
  }

  /**
   * The packed scene of the shown document's newest text (or, if edits come while it is being
   * built, of a newer one); rejects with `RenderSuperseded` when another render is asked for first.
   * With `resize`, the scene at that size with its framing kept (`resizeScene`), or `sizeProblem`.
   */
  render(resize?: ImageResize): Promise<RenderableScene> {
    const docId = this.shown!.docId;
    const revision = this.revision;
    this.waiting?.reject(new RenderSuperseded());
    this.waiting = null;
    this.armDeadline();
    if (!resize && this.lastScene?.revision === revision) return Promise.resolve({ ...this.lastScene, msPack: 0 });
    if (!this.told.has(docId)) this.tell(docId, this.options.shownText());
    if (this.refused.has(docId)) return Promise.reject(new Error(this.tooLargeMessage(this.options.shownText().length)));
    const requestId = this.nextRequestId++;
    return new Promise((resolve, reject) => {
      this.waiting = { requestId, resize, resolve, reject };
      this.post({ type: 'render', docId, revision, requestId, resize });
      this.armDeadline();
    });
  }

  /** Ends the worker (a client made for one task, such as an export, when it is done). */
  close(): void {
    this.waiting?.reject(new RenderSuperseded());
    this.waiting = null;
    this.armDeadline();
    this.unsent = [];
    this.host.close();
  }

  /** An edit, sent now or (with `sendEditsLater`) with the others when it says. */
  private sendEdit(message: ToLanguageWorker): void {
    const later = this.options.sendEditsLater;
    if (!later) return this.host.post(message);
    this.unsent.push(message);
    if (this.unsent.length === 1) later(() => this.sendUnsent());
  }

  /** Sends the edits waiting, first: nothing may overtake them. */
  private sendUnsent(): void {
    const unsent = this.unsent;
    this.unsent = [];
    for (const message of unsent) this.host.post(message);
  }

  /** Sends `message` to the host, after the edits waiting. */
  private post(message: ToLanguageWorker): void {
    this.sendUnsent();
    this.host.post(message);
  }

  /** A new host is told the whole shown text, edits and all: those waiting were for the old one. */
  private replaceHost(host: LanguageHost): void {
    this.host = host;
    this.unsent = [];
    this.told.clear();
  }

  /** A worker that does not answer the waiting render in time is hung: `workerHung` ends it. */
  private armDeadline(): void {
    if (this.deadline !== null) clearTimeout(this.deadline);
    this.deadline = null;
    // The page's own thread cannot be timed from itself: a hang there is the page's.
    if (this.host.inPage || !this.waiting) return;
    const ms = (this.options.deadlineMs ?? languageDeadlineMs)(this.options.shownText().length);
    this.deadline = setTimeout(() => this.workerHung(ms), ms);
  }

  /**
   * The worker did not answer a render in `ms`: it is ended and a new one started with the
   * shown text. Falling back to the page's own thread would freeze the page on the same text,
   * so when a new worker hangs on the same revision too, the render fails with a message
   * instead, and the next edit tries again.
   */
  private workerHung(ms: number): void {
    this.deadline = null;
    const waiting = this.waiting;
    const shown = this.shown;
    if (!waiting || !shown) return;
    this.host.close();
    const revision = this.revision;
    const again = this.hungOn === revision;
    this.hungOn = revision;
    this.replaceHost(this.startHost());
    this.tell(shown.docId, this.options.shownText());
    if (again) {
      this.waiting = null;
      const message = `The language worker stopped answering on this text twice (no answer in ${Math.round(ms / 1000)} s; a bug): the scene is not rendered. Edit it to try again.`;
      this.options.onFailure(message);
      waiting.reject(new Error(message));
      return;
    }
    this.options.onFailure(`The language worker stopped answering (no answer in ${Math.round(ms / 1000)} s) and was replaced; the render goes on.`);
    this.post({ type: 'render', docId: shown.docId, revision, requestId: waiting.requestId, resize: waiting.resize });
    this.armDeadline();
  }

  /** Gives the host a document's whole text, unless the page's own thread cannot take it. */
  private tell(docId: string, text: DocumentText): void {
    this.told.delete(docId);
    if (this.host.inPage && text.length > IN_PAGE_LANGUAGE_LIMIT) {
      if (!this.refused.has(docId)) this.options.onFailure(this.tooLargeMessage(text.length));
      this.refused.add(docId);
      return;
    }
    const revision = this.revisions.get(docId)!;
    this.told.set(docId, revision);
    this.post({ type: 'open', docId, revision, text: text.toString(), scenePath: this.shown!.scenePath });
  }

  private tooLargeMessage(length: number): string {
    return (
      `This scene is ${megabytes(length)}, too large to check and render on the page’s own thread ` +
      `(the limit there is ${megabytes(IN_PAGE_LANGUAGE_LIMIT)}) now that the language worker has failed; reload the page to try again.`
    );
  }

  private receive(message: FromLanguageWorker): void {
    switch (message.type) {
      case 'diagnostics':
        this.lastDiagnostics = { revision: message.revision, diagnostics: message.diagnostics };
        if (message.revision === this.revision) this.options.onDiagnostics(message.revision, message.diagnostics);
        break;
      case 'scene':
      case 'not-rendered': {
        // Every pick map, also one of a render no longer waited for: the next may keep its columns.
        const pickMap = message.type === 'scene' ? this.pickMaps.receive(message.pickMap) : null;
        const waiting = this.waiting;
        if (waiting?.requestId !== message.requestId) return;
        this.waiting = null;
        this.hungOn = 0;
        this.armDeadline();
        const diagnostics = this.lastDiagnostics?.revision === message.revision ? this.lastDiagnostics.diagnostics : [];
        const scene: RenderableScene =
          message.type === 'scene'
            ? { revision: message.revision, diagnostics, packed: message.packed, pickMap, cost: message.cost, msPack: message.ms.pack }
            : { revision: message.revision, diagnostics, packed: null, pickMap: null, cost: null, msPack: 0, sizeProblem: message.reason === 'size' ? message.message : undefined };
        if (scene.packed && !waiting.resize) this.lastScene = scene;
        waiting.resolve(scene);
        break;
      }
      case 'failed':
        this.hostFailed(message.message);
        break;
    }
  }

  /** The worker failed: say so, and carry on with the same core on this thread. */
  private hostFailed(reason: string): void {
    if (this.host.inPage) {
      // The core itself threw (a bug): nothing is left to fall back to, so the render fails.
      this.options.onFailure(`Checking the scene failed: ${reason}`);
      const waiting = this.waiting;
      this.waiting = null;
      waiting?.reject(new Error(reason));
      return;
    }
    this.host.close();
    this.options.onFailure(
      `The language worker failed (${reason}); scenes up to ${megabytes(IN_PAGE_LANGUAGE_LIMIT)} are checked and rendered on the page itself from now on, which is slower.`,
    );
    this.replaceHost(inPageHost((message) => this.receive(message)));
    this.armDeadline(); // no deadline on the page's own thread
    const shown = this.shown;
    if (!shown) return;
    this.tell(shown.docId, this.options.shownText());
    const waiting = this.waiting;
    if (!waiting) return;
    if (this.refused.has(shown.docId)) {
      this.waiting = null;
      waiting.reject(new Error(this.tooLargeMessage(this.options.shownText().length)));
    } else {
      this.post({ type: 'render', docId: shown.docId, revision: this.revision, requestId: waiting.requestId, resize: waiting.resize });
    }
  }

  private startHost(): LanguageHost {
    let worker: Worker;
    try {
      worker = (this.options.startWorker ?? defaultWorker)();
    } catch (error) {
      this.options.onFailure(
        `The language worker cannot start here (${(error as Error)?.message ?? error}); scenes up to ${megabytes(IN_PAGE_LANGUAGE_LIMIT)} are checked on the page itself, which is slower.`,
      );
      return inPageHost((message) => this.receive(message));
    }
    let failed = false;
    const fail = (reason: string) => {
      if (failed) return;
      failed = true;
      this.hostFailed(reason);
    };
    worker.addEventListener('message', (event: MessageEvent<FromLanguageWorker>) => !failed && this.receive(event.data));
    worker.addEventListener('error', (event) => {
      // Handled here: the page falls back and shows the message.
      event.preventDefault();
      fail(event.message || 'it failed to start or threw');
    });
    worker.addEventListener('messageerror', () => fail('a message from it could not be read'));
    return {
      inPage: false,
      post: (message) => worker.postMessage(message),
      close: () => {
        failed = true;
        worker.terminate();
      },
    };
  }
}

/** The worker's core on the page's own thread, each message handled a task later, as a worker would. */
function inPageHost(receive: (message: FromLanguageWorker) => void): LanguageHost {
  let closed = false;
  const handle = createLanguageWorker((message) => setTimeout(() => !closed && receive(message), 0), { loaders: { textures: loadBrowserTextures, meshes: loadBrowserMeshes } });
  return {
    inPage: true,
    post: (message) => setTimeout(() => !closed && handle(message), 0),
    close: () => {
      closed = true;
    },
  };
}
