/**
 * How the page answers while a big scene is opened and typed into (`npm run bench:browser`, the
 * "interactive" section; `-- --interactive` runs it alone). For each sphere-series size it measures,
 * in the page, with a `longtask` PerformanceObserver and the app's data hooks:
 *
 * - opening it through `#url=`: the longest main-thread task, and the time to the 32-pass painted;
 * - typing 10 characters at 10 a second into one item's block: the longest task, and each
 *   keystroke's time from its key event's own time stamp to the end of the frame that shows the
 *   character (key → shown), beside Event Timing's key → paint and the older figure (`KeyTiming`);
 * - single keystrokes (each left to settle): the time to the diagnostics of that revision shown
 *   (`#editor[data-lint-revision]`) and, with Live on, to that revision's 32-pass painted
 *   (`#render-status[data-revision]` and `data-ms-first-pass`).
 *
 * The characters are digits appended to the first sphere's radius, so the scene stays valid and
 * every edit is inside one item's block, the first one: the edit that moves the most text after it.
 */

import type { Page } from 'playwright';
import { median } from './median.ts';

/** Longest tasks, from the observer installed by `watchLongTasks`. */
interface PageProbe {
  longTasks: { start: number; duration: number }[];
}

declare global {
  interface Window {
    benchProbe?: PageProbe;
  }
}

export interface InteractiveResult {
  readonly name: string;
  readonly megabytes: number;
  readonly open: { longestTaskMs: number; firstPassMs: number | null };
  readonly typing: { longestTaskMs: number; keys: KeyTiming[] };
  readonly edits: { keyToDiagnosticsMs: (number | null)[]; keyToFirstPassMs: (number | null)[] };
  readonly error?: string;
}

/** The median of the figures a hook answered, or null when none did. */
const medianKnown = (values: readonly (number | null)[]): number | null => {
  const known = values.filter((v): v is number => v !== null);
  return known.length ? median(known) : null;
};

/** Installs the long-task observer (once per page) and empties its record. */
async function watchLongTasks(page: Page): Promise<void> {
  await page.evaluate(() => {
    if (!window.benchProbe) {
      const probe: PageProbe = { longTasks: [] };
      window.benchProbe = probe;
      new PerformanceObserver((list) => {
        for (const entry of list.getEntries()) probe.longTasks.push({ start: entry.startTime, duration: entry.duration });
      }).observe({ type: 'longtask', buffered: false });
    }
    window.benchProbe.longTasks = [];
  });
}

/** The longest task since `watchLongTasks` (0 when none lasted 50 ms, the observer's threshold). */
const longestTask = (page: Page) =>
  page.evaluate(() => Math.round(Math.max(0, ...window.benchProbe!.longTasks.map((task) => task.duration))));

/** Opens `fragment`; returns ms from setting the hash to the opening render's 32-pass painted. */
async function openAndTime(page: Page, fragment: string): Promise<number | null> {
  const painted = await page.evaluate(
    (value) =>
      new Promise<number | null>((resolve) => {
        const status = document.querySelector<HTMLElement>('#render-status')!;
        status.dataset.state = 'opening';
        delete status.dataset.msFirstPass;
        const started = performance.now();
        const observer = new MutationObserver(() => {
          if (status.dataset.msFirstPass !== undefined) {
            observer.disconnect();
            resolve(Math.round(performance.now() - started));
          } else if (status.dataset.state === 'error') {
            observer.disconnect();
            resolve(null);
          }
        });
        observer.observe(status, { attributes: true });
        location.hash = value;
      }),
    fragment,
  );
  await page.waitForSelector('#render-status[data-state="done"]', { state: 'attached', timeout: 600_000 });
  return painted;
}

/**
 * Opens `fragment` (a scene, or `url=…`) in a page of the app and waits for its render, then 2 s
 * more for the opening's own work (the linter's first build) to settle, and puts the cursor at
 * the end of the first sphere's `radius` line.
 */
export async function openForTyping(page: Page, fragment: string): Promise<void> {
  await page.evaluate((value) => {
    document.querySelector<HTMLElement>('#render-status')!.dataset.state = 'opening';
    location.hash = value;
  }, fragment);
  await page.waitForSelector('#render-status[data-state="done"]', { state: 'attached', timeout: 600_000 });
  await page.waitForTimeout(2000);
  await placeCursorInFirstSphere(page);
}

/** Puts the cursor at the end of the first sphere's `radius` line. */
export async function placeCursorInFirstSphere(page: Page): Promise<void> {
  await page.locator('.cm-content').click();
  await page.keyboard.press('ControlOrMeta+Home');
  await page.locator('.cm-line', { hasText: /^\s*radius / }).first().click();
  await page.keyboard.press('End');
}

/**
 * What a keystroke is timed by, three ways, all from its keydown's own time stamp (the key event's
 * creation, before the page has done anything with it):
 *
 * - `shown`, the figure that counts: to the end of the frame that shows the typed character. A
 *   capture keydown listener (the first code of the page that hears the key) asks for the next
 *   animation frame; when that frame comes and the editor's revision has moved on (the character
 *   is in its document, so this frame's style, layout and paint draw it), a task posted from the
 *   frame's callback runs after the frame's rendering work: its time is the end of the
 *   main thread's part of that frame. A frame before the edit (when the keydown and the
 *   character's input were handled apart) waits for the next.
 * - `paint`, Event Timing's `duration` of the key's events (keydown, keypress, input: the longest):
 *   from the time stamp to the next paint after their handlers, as the browser reports it (rounded to
 *   8 ms, and reported only from 16 ms: a keystroke under that counts as 16, an upper bound).
 * - `afterType`, the older figure: an animation frame asked for only after Playwright's `type`
 *   has returned, by a second round trip into the page; it adds both trips (CDP's answer to the
 *   key and the evaluate) and can catch a later frame than the keystroke's.
 */
export interface KeyTiming {
  readonly shown: number | null;
  readonly paint: number;
  readonly afterType: number;
}

/** The least figure Event Timing reports (`durationThreshold`'s floor): shorter events are not reported. */
const EVENT_TIMING_FLOOR_MS = 16;

/**
 * The page's keystroke probe, installed once per page (as source: functions written here would
 * carry tsx's naming helpers, which do not exist in the page). `window.keyProbe.keys` gets one
 * record per keydown; `events` the Event Timing entries of key events.
 */
const KEY_PROBE_SOURCE = `(() => {
  if (window.keyProbe) return;
  const probe = { keys: [], events: [] };
  window.keyProbe = probe;
  const editor = document.querySelector('#editor');
  const channel = new MessageChannel();
  const rendered = [];
  channel.port1.onmessage = () => {
    const key = rendered.shift();
    if (key) key.shown = performance.now() - key.at;
  };
  const awaitEditedFrame = (key) =>
    requestAnimationFrame(() => {
      if (editor.dataset.revision === key.revision) return awaitEditedFrame(key);
      rendered.push(key);
      channel.port2.postMessage(null);
    });
  addEventListener('keydown', (event) => {
    const key = { at: event.timeStamp, revision: editor.dataset.revision, shown: null };
    probe.keys.push(key);
    awaitEditedFrame(key);
  }, { capture: true });
  new PerformanceObserver((list) => {
    for (const entry of list.getEntries()) {
      if (entry.name === 'keydown' || entry.name === 'keypress' || entry.name === 'beforeinput' || entry.name === 'input') {
        probe.events.push({ start: entry.startTime, duration: entry.duration });
      }
    }
  }).observe({ type: 'event', durationThreshold: ${EVENT_TIMING_FLOOR_MS}, buffered: false });
})()`;

/** Types `key`; returns `afterType` (see `KeyTiming`). The probe must be installed (`KEY_PROBE_SOURCE`). */
async function typeAndAwaitFrame(page: Page, key: string): Promise<number> {
  const index = await page.evaluate(() => (window as unknown as { keyProbe: { keys: unknown[] } }).keyProbe.keys.length);
  await page.keyboard.type(key);
  return page.evaluate(
    (at) =>
      new Promise<number>((resolve) =>
        requestAnimationFrame(() => resolve(Math.round(performance.now() - (window as unknown as { keyProbe: { keys: { at: number }[] } }).keyProbe.keys[at].at))),
      ),
    index,
  );
}

/** The probe's `shown` and `paint` of the keystrokes since the `from`-th, with their `afterType`s. */
async function keyTimings(page: Page, from: number, afterType: readonly number[]): Promise<KeyTiming[]> {
  const probed = await page.evaluate((first) => {
    const probe = (window as unknown as { keyProbe: { keys: { at: number; shown: number | null }[]; events: { start: number; duration: number }[] } }).keyProbe;
    // The key's events share its time stamp (keydown, then the character's); keyup's is later.
    return probe.keys.slice(first).map((key) => ({
      shown: key.shown,
      durations: probe.events.filter((entry) => Math.abs(entry.start - key.at) < 1).map((entry) => entry.duration),
    }));
  }, from);
  return probed.map(({ shown, durations }, i) => ({
    shown: shown === null ? null : Math.round(shown),
    paint: Math.max(EVENT_TIMING_FLOOR_MS, ...durations),
    afterType: afterType[i],
  }));
}

/**
 * Types `key` and waits (up to `timeoutMs`) for that revision's diagnostics and, with Live on, its
 * 32-pass; returns both times from the keydown (null for a hook that never answered).
 */
export async function typeAndAwaitResults(page: Page, key: string, timeoutMs: number): Promise<{ diagnostics: number | null; firstPass: number | null }> {
  await page.evaluate((timeout) => {
    const editor = document.querySelector<HTMLElement>('#editor')!;
    const status = document.querySelector<HTMLElement>('#render-status')!;
    const result: { diagnostics: number | null; firstPass: number | null; done: Promise<void> } = { diagnostics: null, firstPass: null, done: Promise.resolve() };
    (window as unknown as { editProbe: typeof result }).editProbe = result;
    result.done = new Promise<void>((resolve) => {
      let keyAt = 0;
      window.addEventListener('keydown', (event) => (keyAt = event.timeStamp), { once: true, capture: true });
      // (No named closures here: the bench runs through tsx, whose helpers do not exist in the page.)
      const observer = new MutationObserver(() => {
        const revision = editor.dataset.revision;
        if (!keyAt || revision === undefined) return;
        if (result.diagnostics === null && editor.dataset.lintRevision === revision) result.diagnostics = Math.round(performance.now() - keyAt);
        if (result.firstPass === null && status.dataset.revision === revision && status.dataset.msFirstPass !== undefined) {
          result.firstPass = Math.round(performance.now() - keyAt);
        }
        if (result.diagnostics !== null && result.firstPass !== null) {
          observer.disconnect();
          clearTimeout(timer);
          resolve();
        }
      });
      const timer = setTimeout(() => {
        observer.disconnect();
        resolve();
      }, timeout);
      observer.observe(editor, { attributes: true });
      observer.observe(status, { attributes: true });
    });
  }, timeoutMs);
  await page.keyboard.type(key);
  return page.evaluate(async () => {
    const probe = (window as unknown as { editProbe: { diagnostics: number | null; firstPass: number | null; done: Promise<void> } }).editProbe;
    await probe.done;
    return { diagnostics: probe.diagnostics, firstPass: probe.firstPass };
  });
}

/**
 * Types 10 characters at 10 a second where the cursor is, and times each (`KeyTiming`); then waits
 * 3 s for the tasks the burst started (and for Event Timing, which reports after the paint).
 */
export async function typeBurst(page: Page): Promise<KeyTiming[]> {
  await page.evaluate(KEY_PROBE_SOURCE);
  const from = await page.evaluate(() => (window as unknown as { keyProbe: { keys: unknown[] } }).keyProbe.keys.length);
  const afterType: number[] = [];
  for (let i = 0; i < 10; i++) {
    const startedAt = Date.now();
    afterType.push(await typeAndAwaitFrame(page, '1'));
    await page.waitForTimeout(Math.max(0, 100 - (Date.now() - startedAt)));
  }
  await page.waitForTimeout(3000);
  return keyTimings(page, from, afterType);
}

/** Measures one big scene, already served at `fragment`, in a page of the app. */
export async function measureInteractive(page: Page, name: string, fragment: string, megabytes: number): Promise<InteractiveResult> {
  await watchLongTasks(page);
  const firstPassMs = await openAndTime(page, fragment);
  const open = { longestTaskMs: await longestTask(page), firstPassMs };
  // Let the opening's own work (the linter's first build) settle before typing.
  await page.waitForTimeout(2000);
  await placeCursorInFirstSphere(page);
  await page.waitForTimeout(1000);

  await watchLongTasks(page);
  const keys = await typeBurst(page);
  const typing = { longestTaskMs: await longestTask(page), keys };

  const keyToDiagnosticsMs: (number | null)[] = [];
  const keyToFirstPassMs: (number | null)[] = [];
  for (let i = 0; i < 5; i++) {
    const { diagnostics, firstPass } = await typeAndAwaitResults(page, '1', 15_000);
    keyToDiagnosticsMs.push(diagnostics);
    keyToFirstPassMs.push(firstPass);
    await page.waitForTimeout(500);
  }
  return { name, megabytes, open, typing, edits: { keyToDiagnosticsMs, keyToFirstPassMs } };
}

/** The table rows of the results (medians of the per-keystroke figures). */
export function printInteractive(results: readonly InteractiveResult[]): void {
  const pad = (text: string | number | null, width: number) => String(text ?? '–').padStart(width);
  console.log('big scenes in the page (ms; medians of per-keystroke figures; – where a hook never answered):');
  console.log(`${'scene'.padEnd(16)}${pad('MB', 6)}${pad('open task', 11)}${pad('open→32', 9)}${pad('type task', 11)}${pad('key→shown', 11)}${pad('key→paint', 11)}${pad('after type', 12)}${pad('key→lint', 10)}${pad('key→32', 8)}`);
  for (const r of results) {
    if (r.error) {
      console.log(`${r.name.padEnd(16)}${pad(r.megabytes, 6)}  failed: ${r.error}`);
      continue;
    }
    console.log(
      `${r.name.padEnd(16)}${pad(r.megabytes, 6)}${pad(r.open.longestTaskMs, 11)}${pad(r.open.firstPassMs, 9)}${pad(r.typing.longestTaskMs, 11)}` +
        `${pad(medianKnown(r.typing.keys.map((k) => k.shown)), 11)}${pad(medianKnown(r.typing.keys.map((k) => k.paint)), 11)}` +
        `${pad(medianKnown(r.typing.keys.map((k) => k.afterType)), 12)}${pad(medianKnown(r.edits.keyToDiagnosticsMs), 10)}${pad(medianKnown(r.edits.keyToFirstPassMs), 8)}`,
    );
  }
}
