/**
 * The built bin as CI runs it, in separate processes: the progress line under a pseudo-terminal
 * (util-linux `script`) and not without one, and a render split into four shards run by GNU
 * parallel, merged into the bytes of the whole render. `.ci/run` installs `parallel` where it is
 * missing; elsewhere the shard test says it is skipped and why.
 */

import { execFile, execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, readdirSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { promisify } from 'node:util';
import { beforeAll, describe, expect, it } from 'vitest';
import { REPO_ROOT, inCI } from '../support/shared.ts';

const execute = promisify(execFile);
const BIN = join(REPO_ROOT, JSON.parse(readFileSync(join(REPO_ROOT, 'package.json'), 'utf8')).bin['rt-render']);
const work = mkdtempSync(join(tmpdir(), 'rt-cli-processes-'));
const SCENE = join(REPO_ROOT, 'scenes/sampling.rt');

/** Where a program is on PATH, or null. */
function which(program: string): string | null {
  for (const folder of (process.env.PATH ?? '').split(':')) if (folder && existsSync(join(folder, program))) return join(folder, program);
  return null;
}

async function run(file: string, args: string[]): Promise<{ code: number; stdout: string; stderr: string }> {
  try {
    const { stdout, stderr } = await execute(file, args, { cwd: REPO_ROOT });
    return { code: 0, stdout, stderr };
  } catch (error) {
    const failure = error as { code: number; stdout: string; stderr: string };
    return { code: failure.code, stdout: failure.stdout, stderr: failure.stderr };
  }
}

beforeAll(() => {
  execFileSync(process.execPath, [join(REPO_ROOT, 'scripts/node-build.js'), '--if-stale'], { cwd: REPO_ROOT, stdio: 'inherit' });
});

const script = which('script');
if (!script && inCI) throw new Error('CI=true but util-linux `script` is not installed');

describe.skipIf(!script)(`the progress line${script ? '' : ' (skipped: no `script` from util-linux)'}`, () => {
  it('is drawn in place on a terminal, and not at all when stderr is a pipe', async () => {
    const output = join(work, 'tty.png');
    // `script -q -e -c CMD /dev/null` runs CMD on a new pseudo-terminal and copies what it shows to stdout.
    const command = [process.execPath, BIN, SCENE, '-o', output, '--workers', '2'].map((a) => `'${a}'`).join(' ');
    const terminal = await run(script!, ['-q', '-e', '-c', command, '/dev/null']);
    expect(terminal.code).toBe(0);
    expect(terminal.stdout).toMatch(/\r\x1b\[Ksampling\.rt {2}pass [1-7]\/7 +\d+% {2}[\d.]+ [kMG]? ?rays\/s {2}/);
    // Erased before the summary line, which then stands alone.
    expect(terminal.stdout).toMatch(/\r\x1b\[K\S*tty\.png: 160×120, /);
    const piped = await run(process.execPath, [BIN, SCENE, '-o', join(work, 'pipe.png'), '--workers', '2']);
    expect(piped.code).toBe(0);
    expect(piped.stderr).toBe('');
    expect(piped.stdout).not.toContain('\x1b');
    expect(readFileSync(join(work, 'pipe.png')).equals(readFileSync(output))).toBe(true);
  });
});

const parallel = which('parallel');
if (!parallel && inCI) throw new Error('CI=true but GNU parallel is not installed (.ci/run installs it)');

describe.skipIf(!parallel)(`shards under GNU parallel${parallel ? '' : ' (skipped: GNU parallel is not installed; apt-get install parallel)'}`, () => {
  it('four shards as separate processes, merged in any order, are the bytes of one render; without one part the merge names it', async () => {
    const whole = join(work, 'whole.png');
    expect((await run(process.execPath, [BIN, SCENE, '-o', whole, '--workers', '2'])).code).toBe(0);
    const shards = await run(parallel!, ['--halt', 'now,fail=1', '-j', '4', process.execPath, BIN, SCENE, '--shard', '{}/4', '-o', join(work, 'part-{}.bin'), '--workers', '1', ':::', '1', '2', '3', '4']);
    expect(shards.stderr).toBe('');
    expect(shards.code).toBe(0);
    expect(readdirSync(work).filter((f) => f.startsWith('part-')).sort()).toEqual(['part-1.bin', 'part-2.bin', 'part-3.bin', 'part-4.bin']);
    const part = (i: number) => join(work, `part-${i}.bin`);
    const merged = join(work, 'merged.png');
    const result = await run(process.execPath, [BIN, 'merge', part(3), part(1), part(4), part(2), '-o', merged]);
    expect(result.stderr).toBe('');
    expect(result.code).toBe(0);
    expect(result.stdout).toMatch(/merged\.png: 160×120, merged from 4 shards in \d+ ms\n$/);
    expect(readFileSync(merged).equals(readFileSync(whole))).toBe(true);
    const incomplete = await run(process.execPath, [BIN, 'merge', part(4), part(1), part(2), '-o', join(work, 'incomplete.png')]);
    expect(incomplete.code).toBe(1);
    expect(incomplete.stderr).toBe('error: shard 3 of 4 missing: the 3 parts given are shards 1, 2, 4; nothing written\n');
    expect(existsSync(join(work, 'incomplete.png'))).toBe(false);
    const repeated = await run(process.execPath, [BIN, 'merge', part(1), part(2), part(3), part(4), part(2), '-o', join(work, 'repeated.png')]);
    expect(repeated.code).toBe(1);
    expect(repeated.stderr).toBe(`error: ${part(2)}: given twice; nothing written\n`);
  });
});
