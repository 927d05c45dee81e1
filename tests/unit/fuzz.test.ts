/**
 * The fuzzer's fixed-seed round (the long runs are `npm run fuzz`, see the README): mutated
 * corpus and project scenes through parse → compile → pack → trace, none of which may throw,
 * put a diagnostic outside its text, return a non-finite colour or take over 2 s.
 */

import { execFile } from 'node:child_process';
import { readdirSync } from 'node:fs';
import { join } from 'node:path';
import { promisify } from 'node:util';
import { describe, expect, it } from 'vitest';
import { KNOWN_FAULTS } from '../fuzz/known.ts';
import { REGRESSIONS_DIR, loadSeeds, minimise, type FuzzFailure } from '../fuzz/fuzz.ts';
import { makeCase } from '../fuzz/mutate.ts';
import { checkCase, traceFaults } from '../fuzz/pipeline.ts';
import { buildSceneWith } from '../../src/scene-lang/index.ts';
import { bufferSize } from '../../src/scene-lang/scene-graph.ts';
import { packScene } from '../../src/tracer/index.ts';
import { sceneViews } from '../../src/tracer/pack/packed-scene.ts';
import { ItemField } from '../../src/tracer/layout.ts';
import { REPO_ROOT } from '../support/shared.ts';

const run = promisify(execFile);
const ROUND_PROCESS = join(REPO_ROOT, 'tests/fuzz/round-process.ts');
/** Runs cases in a child process, so that each case's time is the code's own (see round-process.ts). */
async function failuresInChild(...args: string[]): Promise<FuzzFailure[]> {
  const { stdout } = await run(process.execPath, ['--import', 'tsx', ROUND_PROCESS, ...args], { cwd: REPO_ROOT, maxBuffer: 64 * 1024 * 1024 });
  return JSON.parse(stdout.trim().split('\n').pop()!) as FuzzFailure[];
}
const ROUND_SEED = 1;
const ROUND_CASES = 10_000;

const describeFailure = (f: FuzzFailure) => `case ${f.index} (${f.fault.kind}): ${f.fault.detail.split('\n')[0]}`;

describe('the fuzzer', () => {
  it(`runs a fixed-seed round of ${ROUND_CASES} cases without a fault`, async () => {
    const failures = await failuresInChild(String(ROUND_SEED), String(ROUND_CASES));
    const unexplained = failures.filter((failure) => !KNOWN_FAULTS.some((known) => known.explains(failure)));
    expect(unexplained.map(describeFailure)).toEqual([]);
  });

  it('makes the same case from the same seed and index, and different ones otherwise', () => {
    const seeds = loadSeeds();
    expect(makeCase(seeds, 5, 17)).toBe(makeCase(seeds, 5, 17));
    const distinct = new Set(Array.from({ length: 50 }, (_, i) => makeCase(seeds, 5, i)));
    expect(distinct.size).toBeGreaterThan(45);
  });

  it('minimises a failing case to the lines that make it fail', async () => {
    // A stand-in check: "fails" while the text still holds both marker lines.
    const text = ['a', 'KEEP-1', 'b', 'c', 'KEEP-2', 'd', 'e'].join('\n');
    const check = (candidate: string) =>
      candidate.includes('KEEP-1') && candidate.includes('KEEP-2') ? { kind: 'throw' as const, detail: 'stand-in' } : null;
    expect(await minimise(text, 'throw', check)).toBe('KEEP-1\nKEEP-2');
  });

  it('finds a camera ray whose colour is NaN before clamping, in any tile (fault injection)', () => {
    // No scene text makes a NaN today (the fuzzer's finds are fixed, tests/fuzz/regressions/), so
    // the fault is injected behind the compiler's back: the packed colour of the one item is NaN,
    // which the tile clamps to a plausible 0.
    const text = 'global {\n width 6\n height 4\n sampling adaptive\n}\nitem {\n type plane\n coords 0 0 -10\n color 808080\n}\n';
    const scene = buildSceneWith(text, new Map(), new Map()).scene!;
    const sound = packScene(scene);
    expect(traceFaults(sound, bufferSize(scene))).toBeNull();
    const poisoned = packScene(scene);
    sceneViews(poisoned).items[ItemField.Color + 1] = Number.NaN;
    const fault = traceFaults(poisoned, bufferSize(scene));
    expect(fault?.kind).toBe('colour');
    expect(fault?.detail).toMatch(/^\d+ camera rays? of the tile \(0, 0\)–\(6, 4\) of pass \d had a colour that is not finite before clamping: the first camera ray of sample \(\d, \d\) returned \(\S+, NaN, \S+\)$/);
  });

  it.each(readdirSync(REGRESSIONS_DIR).filter((f) => f.endsWith('.rt')))('regression scene %s passes', async (file) => {
    expect((await failuresInChild('--scenes', join(REGRESSIONS_DIR, file))).map((f) => f.fault)).toEqual([]);
  });

  // it.fails: these pass while the fault is there; when src/tracer fixes it, they fail, and the
  // scene moves to tests/fuzz/regressions/ and its entry leaves KNOWN_FAULTS.
  if (KNOWN_FAULTS.length > 0) {
    it.fails.each(KNOWN_FAULTS.map((known) => [known.name, known]))('known tracer fault %s still needs its fix', (_, known) => {
      expect(checkCase(known.scene)).toBeNull();
    });
  }
});
