/**
 * The headless renderer as a user runs it: the built bin of package.json (rt-render) as a child
 * process, with arguments, files and an exit code.
 */

import { execFile, execFileSync } from 'node:child_process';
import { cpSync, mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { basename, dirname, join } from 'node:path';
import { promisify } from 'node:util';
import { beforeAll, describe, expect, it } from 'vitest';
import { decodePng } from '../../src/node/png.ts';
import { CORPUS_DIR, REPO_ROOT, corpusSkipReason } from '../support/shared.ts';

const execute = promisify(execFile);
const BIN = join(REPO_ROOT, JSON.parse(readFileSync(join(REPO_ROOT, 'package.json'), 'utf8')).bin['rt-render']);

interface Run {
  code: number;
  stdout: string;
  stderr: string;
}

/** Runs `file` as a program (a bin runs through its shebang), never throwing on a non-zero exit. */
async function run(file: string, args: string[]): Promise<Run> {
  try {
    const { stdout, stderr } = await execute(file, args, { cwd: REPO_ROOT });
    return { code: 0, stdout, stderr };
  } catch (error) {
    const failure = error as { code: number; stdout: string; stderr: string };
    return { code: failure.code, stdout: failure.stdout, stderr: failure.stderr };
  }
}

const render = (args: string[]) => run(BIN, args);

// The tests are of the sources as they are now, so an out-of-date build is rebuilt first.
beforeAll(() => {
  execFileSync(process.execPath, [join(REPO_ROOT, 'scripts/node-build.js'), '--if-stale'], { cwd: REPO_ROOT, stdio: 'inherit' });
});

const work = mkdtempSync(join(tmpdir(), 'rt-cli-'));

describe('rt-render', () => {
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
    expect(one.stdout).toMatch(/^.*one\.png: 480×360, 172800 samples, \d+ rays \(camera 172800, shadow \d+, reflected \d+, through \d+\), \d+ ms on 1 worker \((simd|scalar|js)\)\n$/);
  });

  it('prints every diagnostic as FILE:LINE:COL and exits non-zero on errors', async () => {
    const scene = join(work, 'bad.rt');
    writeFileSync(scene, 'item {\n  type sphere\n  radius 1O\n}\nitem {\n  type torus\n  bump 3\n}\n');
    const result = await render([scene, '-o', join(work, 'bad.png')]);
    expect(result.code).toBe(1);
    expect(result.stderr.split('\n')).toEqual([
      `${scene}:3:10: error: radius expects 1 number, got "1O"`,
      `${scene}:6:8: error: type expects one of plane, sphere, cylinder, cone, portal, mesh, got "torus"`,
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

  it('explains bad arguments and exits 2', async () => {
    const cases: [string[], string][] = [
      [[], 'no scene given'],
      [['x.rt'], 'no output given: add -o OUT.png'],
      [['x.rt', '-o', 'y.png', '--workers', 'many'], '--workers expects a whole number from 1 to 256, got "many"'],
      [['x.rt', '-o', 'y.png', '--colour'], 'unknown option --colour'],
      // Many scenes go to a folder (--out-dir), not to one file.
      [['x.rt', 'z.rt', '-o', 'y.png'], '-o names one file, but 2 scenes were given (x.rt, z.rt): use --out-dir DIR'],
      [['x.rt', '-o', 'y.png', '--engine', 'gpu'], '--engine expects one of simd, scalar, js, got "gpu"'],
      [['x.rt', '-o', 'y.png', '--engine'], '--engine expects NAME'],
    ];
    for (const [args, message] of cases) {
      const result = await render(args);
      expect(result.code, args.join(' ')).toBe(2);
      expect(result.stderr).toContain(message);
      expect(result.stdout).toBe('');
    }
  });

  it('exits 1 when the scene cannot be read', async () => {
    const missing = await render([join(work, 'absent.rt'), '-o', join(work, 'absent.png')]);
    expect(missing.code).toBe(1);
    expect(missing.stderr).toContain('cannot read the scene');
  });

  it('prints its usage under its own name with --help and exits 0', async () => {
    const help = await render(['--help']);
    expect(help.code).toBe(0);
    expect(help.stdout).toMatch(/^usage: rt-render SCENE\.rt -o OUT\.png \[--workers N\] \[--textures DIR\]… \[--engine NAME\]\n/);
    expect(help.stdout).toContain('npm run render -- SCENE.rt');
  });

  it('needs nothing beside its build: a copy outside the repository renders, without tsx or node_modules', async () => {
    const copy = join(mkdtempSync(join(tmpdir(), 'rt-bin-')), 'bin');
    cpSync(dirname(BIN), copy, { recursive: true });
    const scene = join(REPO_ROOT, 'scenes/portals.rt');
    const textures = join(REPO_ROOT, 'public/textures');
    const result = await run(join(copy, basename(BIN)), [scene, '-o', join(work, 'copy.png'), '--workers', '2', '--textures', textures]);
    expect(result.stderr).toBe('');
    expect(result.code).toBe(0);
    expect(decodePng(readFileSync(join(work, 'copy.png'))).width).toBe(480);
    // A batch too, which encodes its PNGs on a thread of its own (a chunk of the build).
    const batch = await run(join(copy, basename(BIN)), [join(REPO_ROOT, 'scenes/draft.rt'), join(REPO_ROOT, 'scenes/sampling.rt'), '--out-dir', join(work, 'copies'), '-q']);
    expect(batch).toEqual({ code: 0, stdout: '', stderr: '' });
    expect(decodePng(readFileSync(join(work, 'copies', 'sampling.png'))).width).toBe(160);
  });
});

describe('npm run render', () => {
  it('runs the same CLI as the bin', async () => {
    const help = await run(process.execPath, [join(REPO_ROOT, 'scripts/render.js'), '--help']);
    expect(help.code).toBe(0);
    expect(help.stdout).toBe((await render(['--help'])).stdout);
  });
});

/**
 * Scenes rendered whole by each engine through the bin: the meshes (the slab test's scalar twin),
 * and corpus scenes with pairs of planes and spheres, Perlin noise, portals and cut-out textures.
 * kernel.test.ts holds the engines to one another on every scene in-process; this is the path a
 * user takes, option, worker threads and PNG included.
 */
const ENGINE_SCENES = [
  join(REPO_ROOT, 'scenes/meshes.rt'),
  ...(corpusSkipReason() ? [] : ['ball.rt', 'perlin.rt', 'portal.rt', 'texturing_cut.rt'].map((name) => join(CORPUS_DIR, 'scenes', name))),
];

describe('rt-render --engine', () => {
  it.each(ENGINE_SCENES)('renders %s to the same PNG bytes and rays with simd, scalar and js', async (scene) => {
    const results = [];
    for (const engine of ['simd', 'scalar', 'js']) {
      const output = join(work, `${basename(scene, '.rt')}-${engine}.png`);
      const result = await render([scene, '-o', output, '--engine', engine, '--workers', '2', '--textures', join(REPO_ROOT, 'public')]);
      // (The corpus scenes have warnings: keys the 2012 program ignored too.)
      expect(result.stderr, engine).not.toMatch(/error|not drawn/);
      expect(result.code, engine).toBe(0);
      expect(result.stdout, engine).toContain(`(${engine})\n`);
      // The summary without its timing: sizes, samples and the rays of each kind.
      results.push({ png: readFileSync(output), rays: result.stdout.replace(/, \d+ ms on .*$/s, '').replace(/^.*?: /, '') });
    }
    expect(results[0].rays).toMatch(/camera [1-9]/);
    for (const other of results.slice(1)) {
      expect(other.rays).toBe(results[0].rays);
      expect(Buffer.compare(other.png, results[0].png)).toBe(0);
    }
  });
});
