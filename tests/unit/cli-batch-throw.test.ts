/**
 * A batch whose preparation of a scene throws (a bug, not bad input: bad input is reported and
 * the batch goes on): the PNGs of the scenes rendered before it are still written whole before
 * `runCli` returns, since the PNG thread is unref'd and the process may exit as soon as it does.
 */

import { mkdirSync, mkdtempSync, readFileSync, readdirSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it, vi } from 'vitest';
import { runCli } from '../../src/cli/run-cli.ts';
import { decodePng } from '../../src/node/png.ts';

/** The scene whose loading throws: `loadSceneText` is wrapped to throw for it alone. */
const EXPLODING = 'explodes';

vi.mock('../../src/node/load-scene.ts', async (importOriginal) => {
  const original = await importOriginal<typeof import('../../src/node/load-scene.ts')>();
  return {
    ...original,
    loadSceneText: (...args: Parameters<typeof original.loadSceneText>) => {
      if (args[1].includes(EXPLODING)) throw new Error('preparing the scene failed (injected)');
      return original.loadSceneText(...args);
    },
  };
});

const scene = (width: number, height: number) =>
  `global {\n width ${width}\n height ${height}\n}\neye {\n coords 0 -200 60\n}\nlight {\n coords -100 -100 200\n}\nitem {\n type sphere\n radius 40\n coords 0 0 40\n color FF8040\n}\nitem {\n type plane\n color 3060A0\n}\n`;

describe('a batch that throws while preparing a scene', () => {
  it('finishes writing the PNGs already rendered, then exits 1 with the error', async () => {
    const root = mkdtempSync(join(tmpdir(), 'rt-cli-throw-'));
    const scenes = join(root, 'scenes');
    mkdirSync(scenes);
    // Large enough that encoding takes a while after the render; c is prepared while b renders.
    writeFileSync(join(scenes, 'a.rt'), scene(320, 240));
    writeFileSync(join(scenes, 'b.rt'), scene(320, 240));
    writeFileSync(join(scenes, `c-${EXPLODING}.rt`), scene(8, 6));
    writeFileSync(join(scenes, 'd.rt'), scene(8, 6));
    const out = join(root, 'out');
    let stderr = '';
    const code = await runCli([scenes, '--out-dir', out, '--workers', '2', '-q'], {
      stdout: { write: () => true },
      stderr: { write: (text: string) => (stderr += text) },
    });
    expect(code).toBe(1);
    expect(stderr).toContain('preparing the scene failed (injected)');
    // Only finished files: a write goes to a temporary file renamed when complete.
    expect(readdirSync(out).sort()).toEqual(['a.png', 'b.png']);
    const single = join(root, 'single');
    expect(await runCli([join(scenes, 'a.rt'), join(scenes, 'b.rt'), '--out-dir', single, '--workers', '2', '-q'], { stdout: { write: () => true }, stderr: { write: () => true } })).toBe(0);
    for (const name of ['a.png', 'b.png']) {
      const written = readFileSync(join(out, name));
      expect(written.equals(readFileSync(join(single, name)))).toBe(true);
      const image = decodePng(written);
      expect([image.width, image.height]).toEqual([320, 240]);
    }
  }, 60_000);
});
