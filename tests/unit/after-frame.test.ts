/**
 * `afterNextFrame` runs its work once, in a task after the next animation frame, or after a pause
 * where no frame comes (a hidden page draws none). Node has no animation frames: the test hands
 * them out itself.
 */

import { afterEach, describe, expect, it, vi } from 'vitest';
import { afterNextFrame } from '../../src/app/after-frame.ts';
import { nextTask } from '../../src/app/document-slices.ts';

/** Stands in for the browser's animation frames: `frame()` runs the callbacks asked for so far. */
function stubFrames() {
  const waiting: FrameRequestCallback[] = [];
  vi.stubGlobal('requestAnimationFrame', (callback: FrameRequestCallback) => waiting.push(callback));
  return { frame: () => waiting.splice(0).forEach((callback) => callback(0)) };
}

describe('afterNextFrame', () => {
  afterEach(() => {
    vi.useRealTimers();
    vi.unstubAllGlobals();
  });

  it('runs the work once, in a task after the frame, and not again when the pause ends', async () => {
    const frames = stubFrames();
    vi.useFakeTimers({ toFake: ['setTimeout', 'clearTimeout'] });
    const work = vi.fn();
    afterNextFrame(work);
    await nextTask();
    expect(work).not.toHaveBeenCalled();
    frames.frame();
    // Not within the frame's own callbacks: in a task after them.
    expect(work).not.toHaveBeenCalled();
    await nextTask();
    await nextTask();
    expect(work).toHaveBeenCalledTimes(1);
    vi.advanceTimersByTime(1000);
    expect(work).toHaveBeenCalledTimes(1);
  });

  it('runs the work after a pause when no frame comes, and not again at a later frame', async () => {
    const frames = stubFrames();
    vi.useFakeTimers({ toFake: ['setTimeout', 'clearTimeout'] });
    const work = vi.fn();
    afterNextFrame(work);
    vi.advanceTimersByTime(249);
    expect(work).not.toHaveBeenCalled();
    vi.advanceTimersByTime(1);
    expect(work).toHaveBeenCalledTimes(1);
    frames.frame();
    await nextTask();
    await nextTask();
    expect(work).toHaveBeenCalledTimes(1);
  });
});
