/**
 * Every message between the page and its language worker, in one place. The page numbers every
 * version of every document it sends with a revision (one counter for all documents, so a
 * revision alone names a document's version); results carry the revision they were computed for,
 * and the page drops those of a revision it has already moved past. Keystrokes send only their
 * changes, never the whole text.
 */

import type { BuiltScene, Diagnostic, ImageResize, PickMapUpdate, TextChange } from '../scene-lang/index.ts';
import type { PackedScene, RenderCostFacts } from '../tracer/pack/packed-scene.ts';

/** Page → language worker. */
export type ToLanguageWorker =
  /** A document's whole text (a scene opened, or the worker being told it afresh). */
  | {
      readonly type: 'open';
      readonly docId: string;
      readonly revision: number;
      readonly text: string;
      /** The scene's project path or URL, against which its texture paths resolve. */
      readonly scenePath: string;
    }
  /** One edit of an open document: a change set in application order (see `TextChange`). */
  | { readonly type: 'edit'; readonly docId: string; readonly revision: number; readonly changes: readonly TextChange[] }
  /**
   * Pack the scene of `revision` for the trace workers, or of the newest revision of the same
   * document when edits came after it: a render shows the text as it is by the time it starts.
   * A newer request replaces one still waiting.
   */
  | {
      readonly type: 'render';
      readonly docId: string;
      readonly revision: number;
      readonly requestId: number;
      /** Render at another size (and `highdef u`), the framing kept (`resizeScene`): the page's Export…. */
      readonly resize?: ImageResize;
    };

/** Milliseconds each stage of a build took (as `BuiltScene.ms`). */
export type BuildTimes = BuiltScene['ms'];

/** Language worker → page. */
export type FromLanguageWorker =
  /** The parse and compile diagnostics of a revision, in text order. */
  | { readonly type: 'diagnostics'; readonly revision: number; readonly diagnostics: readonly Diagnostic[]; readonly ms: BuildTimes }
  /**
   * The packed scene of a revision (its diagnostics were sent just before), in shared memory
   * where the page is cross-origin isolated, else in a buffer transferred with the message.
   */
  | {
      readonly type: 'scene';
      readonly revision: number;
      readonly requestId: number;
      readonly packed: PackedScene;
      /**
       * Which blocks of this revision's text drew each item, for picking items on the canvas
       * (transferred); the per-item columns null where they are those sent last (`PickMapUpdate`).
       */
      readonly pickMap: PickMapUpdate;
      /** What its render's time grows with (read here, not on the page: it scans every item). */
      readonly cost: RenderCostFacts;
      /** Milliseconds spent packing. */
      readonly ms: { readonly pack: number };
    }
  /** A render request that gave no scene: the revision has errors (its diagnostics say which). */
  | { readonly type: 'not-rendered'; readonly revision: number; readonly requestId: number; readonly reason: 'errors' }
  /** A render request whose `resize` passes the scene language's limits for this scene: why. */
  | { readonly type: 'not-rendered'; readonly revision: number; readonly requestId: number; readonly reason: 'size'; readonly message: string }
  /** The worker hit a bug of its own (never a problem in the text, which is a diagnostic). */
  | { readonly type: 'failed'; readonly message: string };
