/**
 * The language worker's warm-up (`src/workers/warm-up.ts`): its scenes build with no problem and
 * pack, each step's text differs, and the steps run one per task only once the worker has been
 * idle long enough, put off by every message, and stop after a step that throws.
 */

import { afterEach, describe, expect, it, vi } from 'vitest';
import { SceneDocument } from '../../src/scene-lang/index.ts';
import { WARM_UP_AFTER_IDLE_MS, warmUpScene, warmUpStep, warmUpWhenIdle } from '../../src/workers/warm-up.ts';

describe('the warm-up scenes', () => {
  it('build with no diagnostics, every item kept, and pack', async () => {
    const built = await new SceneDocument(warmUpScene(200, 3), 'warm-up.rt').build();
    expect(built.diagnostics).toEqual([]);
    expect(built.scene!.items.count).toBe(200);
    await expect(warmUpStep(0)).resolves.toBeUndefined();
  });

  it('differ from step to step', () => {
    expect(warmUpScene(50, 0)).not.toBe(warmUpScene(50, 1));
  });
});

describe('warmUpWhenIdle', () => {
  afterEach(() => vi.useRealTimers());

  /** A warm-up of `steps` recorded steps, with fake timers; `fail` makes that step throw. */
  function recorded(steps: number, fail = -1) {
    vi.useFakeTimers();
    const ran: number[] = [];
    const touched = warmUpWhenIdle(
      async (index) => {
        ran.push(index);
        if (index === fail) throw new Error('a bug in a step');
      },
      steps,
    );
    return { ran, touched };
  }

  it('waits for the worker to be idle, then runs every step once, in order, one per task', async () => {
    const { ran } = recorded(3);
    await vi.advanceTimersByTimeAsync(WARM_UP_AFTER_IDLE_MS - 1);
    expect(ran).toEqual([]);
    await vi.advanceTimersByTimeAsync(1);
    expect(ran).toEqual([0]);
    // The next step follows at once (a task of its own), not after another idle wait.
    await vi.advanceTimersByTimeAsync(1);
    expect(ran).toEqual([0, 1]);
    await vi.advanceTimersByTimeAsync(10 * WARM_UP_AFTER_IDLE_MS);
    expect(ran).toEqual([0, 1, 2]);
    expect(vi.getTimerCount()).toBe(0);
  });

  it('puts the steps left off by a whole idle wait at every message', async () => {
    const { ran, touched } = recorded(3);
    await vi.advanceTimersByTimeAsync(WARM_UP_AFTER_IDLE_MS);
    expect(ran).toEqual([0]);
    touched();
    await vi.advanceTimersByTimeAsync(WARM_UP_AFTER_IDLE_MS - 1);
    expect(ran).toEqual([0]);
    touched();
    await vi.advanceTimersByTimeAsync(WARM_UP_AFTER_IDLE_MS - 1);
    expect(ran).toEqual([0]);
    await vi.advanceTimersByTimeAsync(1);
    expect(ran).toEqual([0, 1]);
  });

  it('ends after a step that throws', async () => {
    const { ran, touched } = recorded(4, 1);
    await vi.advanceTimersByTimeAsync(10 * WARM_UP_AFTER_IDLE_MS);
    expect(ran).toEqual([0, 1]);
    touched();
    await vi.advanceTimersByTimeAsync(10 * WARM_UP_AFTER_IDLE_MS);
    expect(ran).toEqual([0, 1]);
    expect(vi.getTimerCount()).toBe(0);
  });
});
