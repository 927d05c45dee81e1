/**
 * Work an edit starts that the frame showing the edit does not need: posting the keystroke to the
 * language worker, restarting the Live render, outlining the cursor's block. Run in the
 * keystroke's own task or in that frame's animation-frame callbacks, it held the frame up (the
 * page's thread does it before style, layout and paint), and the language worker's build and the
 * trace workers it sets going took the 2 cores the frame needed: with Live on, a keystroke's
 * frame came about twice as late as with Live off (docs/browser-app.md, "A keystroke's frame").
 */

import { nextTask } from './document-slices.ts';

/**
 * How long work waits for a frame at most: a hidden page draws none (its animation frames wait
 * until it is shown), so the work then runs after this pause instead.
 */
const NO_FRAME_MS = 250;

/** Runs `work` once, in a task after the next frame's rendering (or after `NO_FRAME_MS` without a frame). */
export function afterNextFrame(work: () => void): void {
  let done = false;
  const run = () => {
    if (done) return;
    done = true;
    clearTimeout(fallback);
    work();
  };
  const fallback = setTimeout(run, NO_FRAME_MS);
  requestAnimationFrame(() => void nextTask().then(run));
}
