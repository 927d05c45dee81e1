/**
 * The language worker's core and the page's client of it, in Node: edits are applied as they
 * come, a burst of them is built once, the diagnostics and the packed scene equal a fresh build of
 * the final text, stale results are dropped, and a failing worker leaves the page checking scenes
 * on its own thread.
 */

import { afterEach, describe, expect, it, vi } from 'vitest';
import { LanguageClient, type DocumentText } from '../../src/app/language-client.ts';
import { SceneDocument, buildSceneWith, type Diagnostic, type TextChange } from '../../src/scene-lang/index.ts';
import * as tracer from '../../src/tracer/index.ts';
import { packScene, type PackedScene } from '../../src/tracer/index.ts';
import type { FromLanguageWorker, ToLanguageWorker } from '../../src/workers/language-protocol.ts';
import { createLanguageWorker } from '../../src/workers/language-worker-core.ts';
import { PARSE_IN_PARTS_FROM, partBuffers, readPart, type ParsedPart } from '../../src/scene-lang/parse-parts.ts';
import { sphereSeriesScene } from '../../bench/sphere-series.ts';

const SCENE =
  'global {\n width 40\n height 30\n}\neye {\n coords -100 0 0\n}\nlight {\n coords -50 40 40\n}\n' +
  'item {\n type sphere\n radius 20\n color ff0000\n}\nitem {\n type plane\n coords 0 0 -20\n}\n';

/** Applies changes in order, as the worker's document must. */
function applied(text: string, changes: readonly TextChange[]): string {
  for (const { from, to, insert } of changes) text = text.slice(0, from) + insert + text.slice(to);
  return text;
}

/** The bytes of a packed scene, wherever it lives. */
const bytesOf = (packed: PackedScene) => new Uint8Array(packed.buffer, packed.byteOffset, packed.byteLength).slice();

/** The core, with everything it posts recorded; `settle()` waits until it has answered. */
function startCore() {
  const posted: FromLanguageWorker[] = [];
  const handle = createLanguageWorker((message) => posted.push(message));
  const settle = () => new Promise((resolve) => setTimeout(resolve, 20));
  return { posted, handle, settle };
}

const diagnosticsOf = (posted: FromLanguageWorker[]) => posted.filter((m) => m.type === 'diagnostics');

afterEach(() => {
  vi.restoreAllMocks();
});

describe('the language worker core', () => {
  it('applies edits as they come, and its diagnostics equal a fresh build of the edited text', async () => {
    const { posted, handle, settle } = startCore();
    handle({ type: 'open', docId: 'a', revision: 1, text: SCENE, scenePath: 'scenes/a.rt' });
    await settle();
    // Break the radius, then add an unknown key: both edits in one change set, in application order.
    const at = SCENE.indexOf('radius 20') + 'radius '.length;
    const changes: TextChange[] = [
      { from: at, to: at + 2, insert: '2o' },
      { from: SCENE.indexOf('coords 0 0 -20'), to: SCENE.indexOf('coords 0 0 -20'), insert: 'wobble 3\n ' },
    ];
    handle({ type: 'edit', docId: 'a', revision: 2, changes });
    await settle();
    const last = diagnosticsOf(posted).at(-1)!;
    expect(last.revision).toBe(2);
    const fresh = buildSceneWith(applied(SCENE, changes));
    expect(last.diagnostics).toEqual(fresh.diagnostics);
    expect(last.diagnostics.map((d) => d.severity)).toContain('error');
  });

  it('builds a burst of queued edits once, for the newest revision', async () => {
    const { posted, handle, settle } = startCore();
    const build = vi.spyOn(SceneDocument.prototype, 'build');
    handle({ type: 'open', docId: 'a', revision: 1, text: SCENE, scenePath: 'scenes/a.rt' });
    let text = SCENE;
    for (let revision = 2; revision <= 6; revision++) {
      const change = { from: text.length, to: text.length, insert: `# comment ${revision}\n` };
      text = applied(text, [change]);
      handle({ type: 'edit', docId: 'a', revision, changes: [change] });
    }
    await settle();
    expect(build).toHaveBeenCalledTimes(1);
    expect(diagnosticsOf(posted).map((m) => m.revision)).toEqual([6]);
  });

  it('packs the built scene for a render without building it again, equal to a fresh pack', async () => {
    const { posted, handle, settle } = startCore();
    const build = vi.spyOn(SceneDocument.prototype, 'build');
    handle({ type: 'open', docId: 'a', revision: 1, text: SCENE, scenePath: 'scenes/a.rt' });
    handle({ type: 'render', docId: 'a', revision: 1, requestId: 7 });
    await settle();
    expect(build).toHaveBeenCalledTimes(1);
    expect(posted.map((m) => m.type)).toEqual(['diagnostics', 'scene']);
    const scene = posted[1] as Extract<FromLanguageWorker, { type: 'scene' }>;
    expect([scene.revision, scene.requestId]).toEqual([1, 7]);
    // The sphere and the plane, drawn from blocks 3 and 4 (after global, eye and light), ungrouped.
    expect([...scene.pickMap.itemBlock!]).toEqual([3, 4]);
    expect([...scene.pickMap.groupBlock!]).toEqual([-1, -1]);
    expect(scene.pickMap.blockFrom[3]).toBe(SCENE.indexOf('item'));
    expect(scene.pickMap.blockTo[4]).toBe(SCENE.length - 1);
    expect(bytesOf(scene.packed)).toEqual(bytesOf(packScene(buildSceneWith(SCENE).scene!)));
    // Asked again for the same revision: packed again from the same build.
    handle({ type: 'render', docId: 'a', revision: 1, requestId: 8 });
    await settle();
    expect(build).toHaveBeenCalledTimes(1);
    expect(posted.at(-1)).toMatchObject({ type: 'scene', revision: 1, requestId: 8 });
    // Its pick map's per-item columns are those sent before: left out, the blocks' offsets sent.
    const again = (posted.at(-1) as Extract<FromLanguageWorker, { type: 'scene' }>).pickMap;
    expect([again.itemBlock, again.groupBlock, again.shape]).toEqual([null, null, null]);
    expect(again.blockFrom[3]).toBe(SCENE.indexOf('item'));
  });

  it('renders the newest text when edits come after the request, and answers only the newest request', async () => {
    const { posted, handle, settle } = startCore();
    handle({ type: 'open', docId: 'a', revision: 1, text: SCENE, scenePath: 'scenes/a.rt' });
    handle({ type: 'render', docId: 'a', revision: 1, requestId: 1 });
    const recolour = { from: SCENE.indexOf('ff0000'), to: SCENE.indexOf('ff0000') + 6, insert: '00ff00' };
    handle({ type: 'edit', docId: 'a', revision: 2, changes: [recolour] });
    handle({ type: 'render', docId: 'a', revision: 2, requestId: 2 });
    await settle();
    const scenes = posted.filter((m) => m.type === 'scene');
    expect(scenes.map((m) => [m.revision, m.requestId])).toEqual([[2, 2]]);
    expect(bytesOf(scenes[0].packed)).toEqual(bytesOf(packScene(buildSceneWith(applied(SCENE, [recolour])).scene!)));
  });

  it('re-packs each rendered revision from the last, to the bytes of a fresh pack, and the compile reuses unchanged blocks', async () => {
    const { posted, handle, settle } = startCore();
    const repack = vi.spyOn(tracer, 'repackForWorkers');
    handle({ type: 'open', docId: 'a', revision: 1, text: SCENE, scenePath: 'scenes/a.rt' });
    handle({ type: 'render', docId: 'a', revision: 1, requestId: 1 });
    await settle();
    let text = SCENE;
    // A colour (the packing is copied), then a radius (a box moves: packed afresh), then a new item.
    const edits = [
      { from: text.indexOf('ff0000'), to: text.indexOf('ff0000') + 6, insert: '00ff00' },
      { from: text.indexOf('radius 20') + 7, to: text.indexOf('radius 20') + 9, insert: '25' },
      { from: text.length, to: text.length, insert: 'item {\n type sphere\n coords 0 30 0\n radius 5\n}\n' },
    ];
    for (const [i, change] of edits.entries()) {
      text = applied(text, [change]);
      handle({ type: 'edit', docId: 'a', revision: i + 2, changes: [change] });
      handle({ type: 'render', docId: 'a', revision: i + 2, requestId: i + 2 });
      await settle();
      const scene = posted.at(-1) as Extract<FromLanguageWorker, { type: 'scene' }>;
      expect(scene).toMatchObject({ type: 'scene', revision: i + 2 });
      expect(bytesOf(scene.packed)).toEqual(bytesOf(packScene(buildSceneWith(text).scene!)));
    }
    expect(repack).toHaveBeenCalledTimes(edits.length);
  });

  it('builds an edited document with the blocks the edit left taken from the last build', async () => {
    const document = new SceneDocument(SCENE, 'scenes/a.rt');
    await document.build();
    const at = SCENE.indexOf('ff0000');
    document.edit([{ from: at, to: at + 6, insert: '0000ff' }]);
    const built = await document.build();
    // Two item blocks: the sphere was edited, the plane was not.
    expect(document.reusedItemBlocks).toBe(1);
    const fresh = buildSceneWith(applied(SCENE, [{ from: at, to: at + 6, insert: '0000ff' }]));
    expect(bytesOf(packScene(built.scene!))).toEqual(bytesOf(packScene(fresh.scene!)));
    expect(built.diagnostics).toEqual(fresh.diagnostics);
  });

  it('gives with a render the block offsets of the text rendered, after edits that moved them', async () => {
    const { posted, handle, settle } = startCore();
    handle({ type: 'open', docId: 'a', revision: 1, text: SCENE, scenePath: 'scenes/a.rt' });
    handle({ type: 'render', docId: 'a', revision: 1, requestId: 1 });
    await settle();
    const comment = { from: 0, to: 0, insert: '# a comment before every block\n' };
    handle({ type: 'edit', docId: 'a', revision: 2, changes: [comment] });
    handle({ type: 'render', docId: 'a', revision: 2, requestId: 2 });
    await settle();
    const [before, after] = posted.filter((m) => m.type === 'scene');
    expect([...after.pickMap.blockFrom]).toEqual([...before.pickMap.blockFrom].map((from) => from + comment.insert.length));
    expect(after.pickMap.blockFrom[3]).toBe(applied(SCENE, [comment]).indexOf('item'));
  });

  it('answers a render of a text with errors with not-rendered, after its diagnostics', async () => {
    const { posted, handle, settle } = startCore();
    handle({ type: 'open', docId: 'a', revision: 1, text: SCENE.replace('radius 20', 'radius 2o'), scenePath: 'scenes/a.rt' });
    handle({ type: 'render', docId: 'a', revision: 1, requestId: 3 });
    await settle();
    expect(posted.map((m) => m.type)).toEqual(['diagnostics', 'not-rendered']);
    expect(posted[1]).toEqual({ type: 'not-rendered', revision: 1, requestId: 3, reason: 'errors' });
  });

  it('keeps one document per id, and builds the one rendered', async () => {
    const { posted, handle, settle } = startCore();
    handle({ type: 'open', docId: 'a', revision: 1, text: SCENE, scenePath: 'scenes/a.rt' });
    handle({ type: 'open', docId: 'b', revision: 2, text: 'item {\n type plane\n}\n', scenePath: 'scenes/b.rt' });
    handle({ type: 'render', docId: 'a', revision: 1, requestId: 1 });
    await settle();
    expect(posted.filter((m) => m.type === 'scene').map((m) => m.revision)).toEqual([1]);
  });

  it('reports an edit outside the text as a failure of its own, not a diagnostic', async () => {
    const { posted, handle, settle } = startCore();
    handle({ type: 'open', docId: 'a', revision: 1, text: SCENE, scenePath: 'scenes/a.rt' });
    handle({ type: 'edit', docId: 'a', revision: 2, changes: [{ from: SCENE.length + 5, to: SCENE.length + 6, insert: 'x' }] });
    await settle();
    expect(posted.find((m) => m.type === 'failed')?.message).toMatch(/outside the text/);
  });

  it('reports a build that throws once, and does not retry it until the next message', async () => {
    const { posted, handle, settle } = startCore();
    vi.spyOn(SceneDocument.prototype, 'build').mockImplementation(() => Promise.reject(new Error('a bug in the compiler')));
    handle({ type: 'open', docId: 'a', revision: 1, text: SCENE, scenePath: 'scenes/a.rt' });
    handle({ type: 'render', docId: 'a', revision: 1, requestId: 1 });
    await settle();
    await settle();
    expect(posted.map((m) => m.type)).toEqual(['failed']);
    vi.restoreAllMocks();
    handle({ type: 'render', docId: 'a', revision: 1, requestId: 2 });
    await settle();
    expect(posted.map((m) => m.type)).toEqual(['failed', 'diagnostics', 'scene']);
  });
});

/** A stand-in for the browser's Worker whose answers the test sends itself. */
class ScriptedWorker extends EventTarget {
  readonly received: ToLanguageWorker[] = [];
  terminated = false;
  postMessage(message: ToLanguageWorker): void {
    this.received.push(message);
  }
  answer(message: FromLanguageWorker): void {
    this.dispatchEvent(Object.assign(new Event('message'), { data: message }));
  }
  fail(reason: string): void {
    this.dispatchEvent(Object.assign(new Event('error', { cancelable: true }), { message: reason }));
  }
  terminate(): void {
    this.terminated = true;
  }
}

function startClient(text: { value: string }) {
  const worker = new ScriptedWorker();
  const shown: { revision: number; diagnostics: readonly Diagnostic[] }[] = [];
  const failures: string[] = [];
  const client = new LanguageClient({
    onDiagnostics: (revision, diagnostics) => shown.push({ revision, diagnostics }),
    onFailure: (message) => failures.push(message),
    shownText: (): DocumentText => text.value,
    startWorker: () => worker as unknown as Worker,
  });
  return { worker, client, shown, failures };
}

const NO_TIMES = { parse: 0, textures: 0, compile: 0 };
const NO_PICK_MAP = { itemBlock: new Int32Array(0), groupBlock: new Int32Array(0), shape: new Uint8Array(0), blockFrom: new Int32Array(0), blockTo: new Int32Array(0) };

describe('the language worker core with a parse helper', () => {
  /** A big scene (past PARSE_IN_PARTS_FROM), built once for the comparisons. */
  const BIG = sphereSeriesScene(14_000);
  const fresh = buildSceneWith(BIG);
  /** Whether two packed scenes hold the same bytes (compared whole: a per-element diff of megabytes is slow). */
  const sameBytes = (a: PackedScene, b: PackedScene) => Buffer.from(bytesOf(a)).equals(Buffer.from(bytesOf(b)));

  /** The core with a helper that reads its part on this thread, delivered as a message would be (or never, with `answer` false). */
  function startWithHelper(answer: boolean) {
    const posted: FromLanguageWorker[] = [];
    const asked: number[] = [];
    const parseHelper = (text: string, from: number): Promise<ParsedPart | null> => {
      asked.push(from);
      if (!answer) return Promise.resolve(null);
      const part = readPart(text, from);
      return new Promise((resolve) => setTimeout(() => resolve(structuredClone(part, { transfer: partBuffers(part) })), 0));
    };
    const handle = createLanguageWorker((message) => posted.push(message), { parseHelper });
    const settled = () => new Promise<void>((resolve) => {
      const poll = () => (posted.some((m) => m.type === 'scene' || m.type === 'failed') ? resolve() : setTimeout(poll, 10));
      poll();
    });
    return { posted, asked, handle, settled };
  }

  it('parses a big scene’s first opening in two parts, to the diagnostics and packed bytes of a fresh build', async () => {
    expect(BIG.length).toBeGreaterThan(PARSE_IN_PARTS_FROM);
    for (const answer of [true, false]) {
      const { posted, asked, handle, settled } = startWithHelper(answer);
      handle({ type: 'open', docId: 'big', revision: 1, text: BIG, scenePath: 'scenes/big.rt' });
      handle({ type: 'render', docId: 'big', revision: 1, requestId: 1 });
      await settled();
      expect(asked).toHaveLength(1);
      expect(asked[0]).toBeGreaterThan(BIG.length / 2);
      const [diagnostics, scene] = posted as [Extract<FromLanguageWorker, { type: 'diagnostics' }>, Extract<FromLanguageWorker, { type: 'scene' }>];
      expect(diagnostics.diagnostics).toEqual(fresh.diagnostics);
      expect(sameBytes(scene.packed, packScene(fresh.scene!))).toBe(true);
    }
  });

  it('parses the edited text whole when an edit comes before the first build, and small scenes on one thread', async () => {
    const { posted, asked, handle, settled } = startWithHelper(true);
    handle({ type: 'open', docId: 'big', revision: 1, text: BIG, scenePath: 'scenes/big.rt' });
    const at = BIG.indexOf('radius') + 'radius '.length;
    const changes = [{ from: at, to: at, insert: '1' }];
    handle({ type: 'edit', docId: 'big', revision: 2, changes });
    handle({ type: 'render', docId: 'big', revision: 2, requestId: 1 });
    await settled();
    const scene = posted.find((m) => m.type === 'scene') as Extract<FromLanguageWorker, { type: 'scene' }>;
    expect(scene.revision).toBe(2);
    expect(sameBytes(scene.packed, packScene(buildSceneWith(applied(BIG, changes)).scene!))).toBe(true);
    handle({ type: 'open', docId: 'small', revision: 3, text: SCENE, scenePath: 'scenes/a.rt' });
    expect(asked).toHaveLength(1);
  });
});

describe('the page’s language client', () => {
  it('replaces a worker that does not answer a render in time, and fails the render when the new one hangs on the same text too', async () => {
    // The client's clock is faked: the deadline passes when the test says so, not by waiting.
    vi.useFakeTimers();
    try {
      const workers: ScriptedWorker[] = [];
      const failures: string[] = [];
      const client = new LanguageClient({
        onDiagnostics: () => {},
        onFailure: (message) => failures.push(message),
        shownText: (): DocumentText => SCENE,
        startWorker: () => {
          workers.push(new ScriptedWorker());
          return workers.at(-1) as unknown as Worker;
        },
        deadlineMs: () => 10_000,
      });
      const revision = client.open('a', SCENE, 'scenes/a.rt');
      const render = client.render();
      const failed = expect(render).rejects.toThrow('stopped answering on this text twice');
      vi.advanceTimersByTime(9_999);
      expect(workers).toHaveLength(1);
      vi.advanceTimersByTime(1);
      // The first worker is ended; a second one is told the text and asked for the same render.
      expect(workers).toHaveLength(2);
      expect(workers[0].terminated).toBe(true);
      expect(workers[1].received.map((m) => m.type)).toEqual(['open', 'render']);
      expect(failures).toEqual([expect.stringContaining('stopped answering (no answer in 10 s) and was replaced')]);
      // It hangs too: the render fails with a message, and a third worker waits for the next edit.
      vi.advanceTimersByTime(10_000);
      await failed;
      expect(workers).toHaveLength(3);
      expect(workers[1].terminated).toBe(true);
      expect(client.inPage).toBe(false);
      // A worker that answers in time is not replaced.
      const next = client.render();
      const request = workers[2].received.at(-1) as Extract<ToLanguageWorker, { type: 'render' }>;
      const packed = packScene(buildSceneWith(SCENE).scene!);
      workers[2].answer({ type: 'scene', revision, requestId: request.requestId, packed, pickMap: NO_PICK_MAP, cost: tracer.renderCostFacts(packed), ms: { pack: 1 } });
      expect((await next).packed).toBe(packed);
      vi.advanceTimersByTime(60_000);
      expect(workers).toHaveLength(3);
    } finally {
      vi.useRealTimers();
    }
  });

  it('sends a keystroke as its changes and drops diagnostics of a text already edited further', () => {
    const text = { value: SCENE };
    const { worker, client, shown } = startClient(text);
    const opened = client.open('a', SCENE, 'scenes/a.rt');
    const edited = client.edit([{ from: 0, to: 0, insert: '#' }]);
    expect(worker.received.map((m) => m.type)).toEqual(['open', 'edit']);
    expect(worker.received[1]).toEqual({ type: 'edit', docId: 'a', revision: edited, changes: [{ from: 0, to: 0, insert: '#' }] });
    worker.answer({ type: 'diagnostics', revision: opened, diagnostics: [], ms: NO_TIMES });
    expect(shown).toEqual([]);
    worker.answer({ type: 'diagnostics', revision: edited, diagnostics: [], ms: NO_TIMES });
    expect(shown.map((s) => s.revision)).toEqual([edited]);
  });

  it('sends keystrokes when sendEditsLater says, in order, and never behind a later message', () => {
    const worker = new ScriptedWorker();
    const later: (() => void)[] = [];
    const client = new LanguageClient({
      onDiagnostics: () => {},
      onFailure: () => {},
      shownText: (): DocumentText => SCENE,
      startWorker: () => worker as unknown as Worker,
      sendEditsLater: (send) => later.push(send),
    });
    client.open('a', SCENE, 'scenes/a.rt');
    const first = client.edit([{ from: 0, to: 0, insert: '#' }]);
    const second = client.edit([{ from: 1, to: 1, insert: '#' }]);
    // Numbered at once, sent once, together, when asked.
    expect(second).toBe(first + 1);
    expect(client.revision).toBe(second);
    expect(worker.received.map((m) => m.type)).toEqual(['open']);
    expect(later).toHaveLength(1);
    later.shift()!();
    expect(worker.received.map((m) => (m.type === 'edit' ? m.revision : m.type))).toEqual(['open', first, second]);
    // A render asked for before then sends the waiting edits first; their later call sends nothing more.
    const third = client.edit([{ from: 2, to: 2, insert: '#' }]);
    void client.render().catch(() => {});
    expect(worker.received.slice(3).map((m) => (m.type === 'edit' ? m.revision : m.type))).toEqual([third, 'render']);
    later.shift()!();
    expect(worker.received).toHaveLength(5);
  });

  it('gives a render only the answer to its own request, and reuses a scene already packed', async () => {
    const { worker, client } = startClient({ value: SCENE });
    const revision = client.open('a', SCENE, 'scenes/a.rt');
    const first = client.render();
    const second = client.render();
    await expect(first).rejects.toThrow('a newer render');
    const request = worker.received.at(-1) as Extract<ToLanguageWorker, { type: 'render' }>;
    const packed = packScene(buildSceneWith(SCENE).scene!);
    worker.answer({ type: 'scene', revision, requestId: request.requestId - 1, packed, pickMap: NO_PICK_MAP, cost: tracer.renderCostFacts(packed), ms: { pack: 1 } });
    worker.answer({ type: 'scene', revision, requestId: request.requestId, packed, pickMap: NO_PICK_MAP, cost: tracer.renderCostFacts(packed), ms: { pack: 1 } });
    expect((await second).packed).toBe(packed);
    const again = await client.render();
    expect(again.packed).toBe(packed);
    expect(worker.received.filter((m) => m.type === 'render')).toHaveLength(2);
  });

  it('falls back to the page’s own thread when the worker fails, and still renders', async () => {
    const text = { value: SCENE };
    const { worker, client, failures } = startClient(text);
    client.open('a', SCENE, 'scenes/a.rt');
    const rendering = client.render();
    worker.fail('injected');
    expect(worker.terminated).toBe(true);
    expect(failures[0]).toMatch(/language worker failed \(injected\)/);
    expect(client.inPage).toBe(true);
    const scene = await rendering;
    expect(bytesOf(scene.packed!)).toEqual(bytesOf(packScene(buildSceneWith(SCENE).scene!)));
  });

  it('refuses a scene too large for the page’s own thread with a message, not a frozen page', async () => {
    const huge = `${SCENE}${'# filler line\n'.repeat(100_000)}`;
    const { worker, client, failures } = startClient({ value: huge });
    client.open('a', huge, 'scenes/a.rt');
    worker.fail('injected');
    await expect(client.render()).rejects.toThrow(/too large to check and render on the page’s own thread/);
    expect(failures.filter((f) => /too large/.test(f))).toHaveLength(1);
  });
});
