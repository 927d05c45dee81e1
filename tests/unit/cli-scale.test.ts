/** rt-render --scale K and --width N: the built CLI as a user runs it (see image-resize.test.ts for the rule itself). */

import { execFile, execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { promisify } from 'node:util';
import { beforeAll, describe, expect, it } from 'vitest';
import { decodePng } from '../../src/node/png.ts';
import { REPO_ROOT } from '../support/shared.ts';

const execute = promisify(execFile);
const BIN = join(REPO_ROOT, JSON.parse(readFileSync(join(REPO_ROOT, 'package.json'), 'utf8')).bin['rt-render']);

async function render(args: string[]): Promise<{ code: number; stdout: string; stderr: string }> {
  try {
    const { stdout, stderr } = await execute(BIN, args, { cwd: REPO_ROOT });
    return { code: 0, stdout, stderr };
  } catch (error) {
    const failure = error as { code: number; stdout: string; stderr: string };
    return { code: failure.code, stdout: failure.stdout, stderr: failure.stderr };
  }
}

beforeAll(() => {
  execFileSync(process.execPath, [join(REPO_ROOT, 'scripts/node-build.js'), '--if-stale'], { cwd: REPO_ROOT, stdio: 'inherit' });
});

const work = mkdtempSync(join(tmpdir(), 'rt-cli-scale-'));
const scene = (width: number, height: number, distscreen: number) =>
  `global {\n width ${width}\n height ${height}\n distscreen ${distscreen}\n}\nlight {\n coords -10 5 10\n}\n` +
  'item {\n type sphere\n coords 10 0 0\n radius 3\n color E0322C\n}\nitem {\n type plane\n coords 0 0 -3\n checkerboard 2\n}\n';
const write = (name: string, text: string) => {
  const file = join(work, name);
  writeFileSync(file, text);
  return file;
};

describe('rt-render --scale and --width', () => {
  it('--scale 2 renders twice the size with the framing kept: the scene written at that size, byte for byte', async () => {
    const small = write('small.rt', scene(40, 30, 50));
    const big = write('big.rt', scene(80, 60, 100));
    const scaled = await render([small, '-o', join(work, 'scaled.png'), '--scale', '2', '--workers', '1']);
    expect(scaled.stderr).toBe('');
    expect(scaled.code).toBe(0);
    expect(scaled.stdout).toContain('scaled.png: 80×60, 4800 samples');
    expect((await render([big, '-o', join(work, 'big.png'), '--workers', '1'])).code).toBe(0);
    const a = decodePng(readFileSync(join(work, 'scaled.png')));
    const b = decodePng(readFileSync(join(work, 'big.png')));
    expect([a.width, a.height]).toEqual([80, 60]);
    expect(Buffer.from(a.data).equals(Buffer.from(b.data))).toBe(true);
  });

  it('--width N sets the width, the height following the aspect; --scale=K works as well', async () => {
    const small = write('aspect.rt', scene(40, 30, 50));
    expect((await render([small, '-o', join(work, 'w.png'), '--width', '100', '--workers', '1'])).code).toBe(0);
    const image = decodePng(readFileSync(join(work, 'w.png')));
    expect([image.width, image.height]).toEqual([100, 75]);
    expect((await render([small, '-o', join(work, 'half.png'), '--scale=0.5', '--workers', '1'])).code).toBe(0);
    const half = decodePng(readFileSync(join(work, 'half.png')));
    expect([half.width, half.height]).toEqual([20, 15]);
  });

  it('explains bad values and exits 2', async () => {
    const cases: [string[], string][] = [
      [['--scale', '0'], '--scale expects a number above 0 and at most 8192, got "0"'],
      [['--scale', '-2'], '--scale expects a number above 0 and at most 8192, got "-2"'],
      [['--scale', 'big'], '--scale expects a number above 0 and at most 8192, got "big"'],
      [['--scale'], '--scale expects K'],
      [['--width', '0'], '--width expects a whole number from 1 to 8192, got "0"'],
      [['--width', '8193'], '--width expects a whole number from 1 to 8192, got "8193"'],
      [['--width', '10.5'], '--width expects a whole number from 1 to 8192, got "10.5"'],
      [['--scale', '2', '--width', '100'], 'give --scale or --width, not both'],
    ];
    for (const [options, message] of cases) {
      const result = await render(['x.rt', '-o', 'y.png', ...options]);
      expect(result.code, options.join(' ')).toBe(2);
      expect(result.stderr).toContain(message);
      expect(result.stdout).toBe('');
    }
  });

  it('a size past the scene language\'s limits is that scene\'s error: exit 1, nothing written', async () => {
    const wide = write('wide.rt', scene(4000, 100, 50));
    const result = await render([wide, '-o', join(work, 'wide.png'), '--scale', '3']);
    expect(result.code).toBe(1);
    expect(result.stderr).toBe(
      `${wide}: error: 3× of the 4000×100 image is 12000×300 pixels; width and height must be from 1 to 8192 (here: a width of at most 8192); nothing rendered\n`,
    );
    expect(existsSync(join(work, 'wide.png'))).toBe(false);
  });

  it('lists both options in its help', async () => {
    const help = await render(['--help']);
    expect(help.stdout).toMatch(/--scale K +render at K times/);
    expect(help.stdout).toMatch(/--width N +render N pixels wide/);
  });
});
