/**
 * The language worker's side of Export…: a render asked with a resize is the scene at that size
 * (`resizeScene`), packed as a fresh pack of the resized scene; one past the limits is refused with
 * the message; and the document's next plain render is the scene as written again.
 */

import { describe, expect, it } from 'vitest';
import { buildSceneWith, resizeScene, type Scene } from '../../src/scene-lang/index.ts';
import { imageSize, packScene, sizedSceneOf, type PackedScene } from '../../src/tracer/index.ts';
import type { FromLanguageWorker } from '../../src/workers/language-protocol.ts';
import { createLanguageWorker } from '../../src/workers/language-worker-core.ts';

const SCENE =
  'global {\n width 40\n height 30\n distscreen 50\n sampling jittered\n highdef 2\n}\neye {\n coords -100 0 0\n}\nlight {\n coords -50 40 40\n}\n' +
  'item {\n type sphere\n radius 20\n color ff0000\n}\n';

const bytesOf = (packed: PackedScene) => new Uint8Array(packed.buffer, packed.byteOffset, packed.byteLength).slice();

function startCore() {
  const posted: FromLanguageWorker[] = [];
  const handle = createLanguageWorker((message) => posted.push(message));
  const settle = () => new Promise((resolve) => setTimeout(resolve, 20));
  return { posted, handle, settle };
}

describe('a render with a resize', () => {
  it('is the resized scene, packed as a fresh pack of it; the next plain render is the scene as written', async () => {
    const { posted, handle, settle } = startCore();
    handle({ type: 'open', docId: 'a', revision: 1, text: SCENE, scenePath: 'scenes/a.rt' });
    handle({ type: 'render', docId: 'a', revision: 1, requestId: 1 });
    await settle();
    handle({ type: 'render', docId: 'a', revision: 1, requestId: 2, resize: { size: { scale: 3 }, supersample: 4 } });
    await settle();
    handle({ type: 'render', docId: 'a', revision: 1, requestId: 3 });
    await settle();
    const scenes = posted.filter((m) => m.type === 'scene');
    expect(scenes.map((m) => m.requestId)).toEqual([1, 2, 3]);
    const written = buildSceneWith(SCENE).scene!;
    const resized = resizeScene(written, { size: { scale: 3 }, supersample: 4 }) as Scene;
    expect(imageSize(scenes[1].packed)).toEqual({ width: 120, height: 90 });
    expect(bytesOf(scenes[1].packed)).toEqual(bytesOf(packScene(resized)));
    expect(bytesOf(scenes[2].packed)).toEqual(bytesOf(packScene(written)));
  });

  it('past the limits is refused with the message, and nothing is packed', async () => {
    const { posted, handle, settle } = startCore();
    handle({ type: 'open', docId: 'a', revision: 1, text: SCENE, scenePath: 'scenes/a.rt' });
    handle({ type: 'render', docId: 'a', revision: 1, requestId: 1, resize: { size: { width: 9000 } } });
    await settle();
    expect(posted.filter((m) => m.type === 'not-rendered')).toEqual([
      {
        type: 'not-rendered',
        revision: 1,
        requestId: 1,
        reason: 'size',
        message: 'width 9000 of the 40×30 image is 9000×6750 pixels; width and height must be from 1 to 8192 (here: a width of at most 8192)',
      },
    ]);
  });
});

describe('sizedSceneOf', () => {
  it('reads back what sizing reads, for every sampling strategy', () => {
    for (const sampling of ['corner', 'middle', 'grid', 'random', 'jittered', 'adaptive'] as const) {
      const scene = buildSceneWith(SCENE.replace('sampling jittered', `sampling ${sampling}`)).scene!;
      expect(sizedSceneOf(packScene(scene))).toEqual({ width: 40, height: 30, distscreen: 50, supersample: 2, sampling });
    }
  });
});
