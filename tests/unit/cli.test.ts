/** The headless renderer as a user runs it: a child process with arguments, files and an exit code. */

import { execFile } from 'node:child_process';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { promisify } from 'node:util';
import { describe, expect, it } from 'vitest';
import { decodePng } from '../../src/node/png.ts';
import { REPO_ROOT } from '../support/shared.ts';

const run = promisify(execFile);
const TSX = join(REPO_ROOT, 'node_modules/.bin/tsx');
const CLI = join(REPO_ROOT, 'src/cli/render.ts');

async function render(args: string[]): Promise<{ code: number; stdout: string; stderr: string }> {
  try {
    const { stdout, stderr } = await run(TSX, [CLI, ...args], { cwd: REPO_ROOT });
    return { code: 0, stdout, stderr };
  } catch (error) {
    const failure = error as { code: number; stdout: string; stderr: string };
    return { code: failure.code, stdout: failure.stdout, stderr: failure.stderr };
  }
}

const work = mkdtempSync(join(tmpdir(), 'rt-cli-'));

describe('npm run render', () => {
  it('gives the same bytes for 1 and 3 workers', async () => {
    const scene = join(REPO_ROOT, 'scenes/portals.rt');
    // portals.rt's textures are in public/textures, outside its folder: allow them, so the scene is whole.
    const textures = ['--textures', join(REPO_ROOT, 'public/textures')];
    const one = await render([scene, '-o', join(work, 'one.png'), '--workers', '1', ...textures]);
    const three = await render([scene, '-o', join(work, 'three.png'), '--workers', '3', ...textures]);
    expect(one.stderr).toBe('');
    expect(one.code).toBe(0);
    expect(three.code).toBe(0);
    const bytesOne = readFileSync(join(work, 'one.png'));
    expect(readFileSync(join(work, 'three.png')).equals(bytesOne)).toBe(true);
    const image = decodePng(bytesOne);
    expect([image.width, image.height]).toEqual([480, 360]);
    expect(one.stdout).toMatch(/^.*one\.png: 480×360, 172800 samples, \d+ rays \(camera 172800, shadow \d+, reflected \d+, through \d+\), \d+ ms on 1 worker\n$/);
  });

  it('prints every diagnostic as FILE:LINE:COL and exits non-zero on errors', async () => {
    const scene = join(work, 'bad.rt');
    writeFileSync(scene, 'item {\n  type sphere\n  radius 1O\n}\nitem {\n  type torus\n  bump 3\n}\n');
    const result = await render([scene, '-o', join(work, 'bad.png')]);
    expect(result.code).toBe(1);
    expect(result.stderr.split('\n')).toEqual([
      `${scene}:3:10: error: radius expects 1 number, got "1O"`,
      `${scene}:6:8: error: type expects one of plane, sphere, cylinder, cone, portal, got "torus"`,
      `${scene}:7:3: warning: unknown key "bump" in item has no effect and is ignored`,
      `${scene}: 2 errors; nothing rendered`,
      '',
    ]);
  });

  it('prints warnings but still renders', async () => {
    const scene = join(work, 'warn.rt');
    writeFileSync(scene, 'global {\n width 8\n height 8\n}\nitem {\n  type plane\n  bump 3\n  tex nowhere.png\n}\n');
    const result = await render([scene, '-o', join(work, 'warn.png')]);
    expect(result.code).toBe(0);
    expect(result.stderr).toContain(`${scene}:7:3: warning: unknown key "bump"`);
    expect(result.stderr).toContain(`${scene}:8:7: warning: tex: cannot use "nowhere.png": no file at ${join(work, 'nowhere.png')}; the item keeps its colour`);
    expect(decodePng(readFileSync(join(work, 'warn.png'))).width).toBe(8);
  });

  it('explains bad arguments', async () => {
    expect((await render([])).stderr).toContain('no scene given');
    expect((await render(['x.rt'])).stderr).toContain('no output given: add -o OUT.png');
    const workers = await render(['x.rt', '-o', 'y.png', '--workers', 'many']);
    expect(workers.code).toBe(2);
    expect(workers.stderr).toContain('--workers expects a whole number from 1 to 256, got "many"');
    const missing = await render([join(work, 'absent.rt'), '-o', join(work, 'absent.png')]);
    expect(missing.code).toBe(1);
    expect(missing.stderr).toContain('cannot read the scene');
  });
});
