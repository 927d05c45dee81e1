/**
 * The language worker's warm-up. V8 runs a function as fast code only after it has run a while,
 * so the first big scene a fresh worker opens is parsed, compiled and packed at well under the
 * speed of the second: in Node, 100 000 spheres took 235 + 163 + 258 ms as a process's first and
 * 165 + 106 + 153 ms after ten builds of 2 000 spheres. So once the worker has been idle for a
 * moment (past the page's first render, which it would slow), it builds and packs a few small
 * generated scenes the way an opened one is, one per task, and drops them; a message puts the
 * rest off until the worker is idle again. Nothing it makes is kept or posted.
 */

import { SceneDocument } from '../scene-lang/index.ts';
import { packForWorkers } from '../tracer/index.ts';

/** How long the worker waits, idle, before each warm-up step: longer than a page's first render takes. */
export const WARM_UP_AFTER_IDLE_MS = 1000;

/** How many scenes the warm-up builds, and the items in each: enough calls for V8's optimising tiers. */
const WARM_UP_SCENES = 8;
const WARM_UP_ITEMS = 1000;

/**
 * A scene of `count` items of the kinds and keys big scenes are made of (spheres mostly, some
 * planes, cylinders and cones, turned, reflective, commented, braces on the name's line or the
 * next), its numbers varied by `seed` so that no two steps read the same text.
 */
export function warmUpScene(count: number, seed: number): string {
  const lines = ['global {\n  width 64\n  height 48\n}', 'eye {\n  coords -300 0 100\n  rot 0 10 0\n}', 'light {\n  coords -200 150 300\n  color FFEEDD\n}'];
  for (let i = 0; i < count; i++) {
    const n = i + seed * count;
    const colour = ((n * 2654435761) >>> 8).toString(16).padStart(6, '0');
    const place = `  coords ${(n % 97) * 3.5} ${((n * 7) % 89) - 44.25} ${(n % 13) * 0.125}`;
    const open = i % 3 === 0 ? 'item  # warm-up\n{' : 'item {';
    if (i % 10 === 0) lines.push(`${open}\n  type plane\n${place}\n  rot 0 ${n % 90} 0\n  color ${colour}\n  reflect ${n % 50}\n}`);
    else if (i % 10 === 1) lines.push(`${open}\n  type cylinder\n  radius ${(n % 5) + 0.5}\n${place}\n  rot ${n % 180} 0 ${n % 45}\n  color ${colour}\n}`);
    else if (i % 10 === 2) lines.push(`${open}\n  type cone\n  radius ${(n % 4) + 1}\n${place}\n  color ${colour}\n}`);
    else lines.push(`${open}\n  type sphere\n  radius ${((n % 9) + 1) * 0.75}\n${place}\n  color ${colour}\n}`);
  }
  return `${lines.join('\n')}\n`;
}

/** One warm-up step: the `index`th scene built and packed as an opened scene is, then dropped. */
export async function warmUpStep(index: number): Promise<void> {
  const built = await new SceneDocument(warmUpScene(WARM_UP_ITEMS, index), 'warm-up.rt').build();
  if (built.scene) packForWorkers(built.scene);
}

/**
 * Runs `step(0)`, `step(1)`, … `step(steps - 1)` one per task once the worker has been idle for
 * `afterIdleMs`; returns what to call on every message, which puts the steps left off until the
 * worker has been idle that long again. A step that throws ends the warm-up (it is only a head
 * start: the real build reports its own failures).
 */
export function warmUpWhenIdle(step: (index: number) => Promise<void> = warmUpStep, steps = WARM_UP_SCENES, afterIdleMs = WARM_UP_AFTER_IDLE_MS): () => void {
  let next = 0;
  let timer: ReturnType<typeof setTimeout> | undefined;
  const arm = (ms: number) => {
    clearTimeout(timer);
    timer = next < steps ? setTimeout(run, ms) : undefined;
  };
  const run = async () => {
    timer = undefined;
    try {
      await step(next++);
    } catch {
      next = steps;
    }
    // A message during the step has armed the idle wait again; otherwise the next step follows.
    if (timer === undefined) arm(0);
  };
  arm(afterIdleMs);
  return () => arm(afterIdleMs);
}
