/**
 * rt-render as a CI tool, through `runCli` in-process with fake streams: many scenes to a folder,
 * `check` against goldens (every exit status, each tolerance at its edges, a missing golden, a
 * size mismatch, --update, the report and JUnit XML), the progress line, and bad arguments.
 */

import { existsSync, mkdirSync, mkdtempSync, readFileSync, readdirSync, rmSync, statSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { runCli } from '../../src/cli/run-cli.ts';
import { expandScenePaths } from '../../src/cli/scene-paths.ts';
import { ProgressLine, progressText, MAX_REDRAWS_PER_SECOND } from '../../src/cli/progress.ts';
import { decodePng, encodePng } from '../../src/node/png.ts';

interface Run {
  code: number;
  stdout: string;
  stderr: string;
}

async function cli(args: string[], tty = false): Promise<Run> {
  let stdout = '';
  let stderr = '';
  const code = await runCli(args, {
    stdout: { write: (text: string) => (stdout += text) },
    stderr: { write: (text: string) => (stderr += text), isTTY: tty, columns: 200 },
  });
  return { code, stdout, stderr };
}

const root = mkdtempSync(join(tmpdir(), 'rt-cli-ci-'));
const scenes = join(root, 'scenes');
mkdirSync(scenes);
/** A small scene: a lit sphere over a plane, `width × height`. */
const scene = (width: number, height: number, colour = 'FF8040') =>
  `global {\n width ${width}\n height ${height}\n}\neye {\n coords 0 -200 60\n}\nlight {\n coords -100 -100 200\n}\nitem {\n type sphere\n radius 40\n coords 0 0 40\n color ${colour}\n}\nitem {\n type plane\n color 3060A0\n}\n`;
writeFileSync(join(scenes, 'ball.rt'), scene(40, 30));
writeFileSync(join(scenes, 'wide.rt'), scene(48, 20, '20C040'));
writeFileSync(join(scenes, 'tiny.rt'), scene(8, 6));
mkdirSync(join(root, 'empty'));
const broken = join(root, 'broken.rt');
writeFileSync(broken, 'item {\n type torus\n}\n');
const W = ['--workers', '2'];

/** Goldens made by rendering the scenes; each test edits its own copy. */
async function goldens(name: string): Promise<string> {
  const folder = join(root, name);
  expect((await cli([scenes, '--out-dir', folder, '-q', ...W])).code).toBe(0);
  return folder;
}

/** Changes `count` pixels of a PNG by `delta` on the red channel (clamped to stay a change). */
function editPixels(file: string, count: number, delta: number): void {
  const image = decodePng(readFileSync(file));
  const data = new Uint8Array(image.data);
  for (let p = 0; p < count; p++) {
    const i = p * 4;
    data[i] = data[i] + delta <= 255 ? data[i] + delta : data[i] - delta;
  }
  writeFileSync(file, encodePng({ ...image, data }));
}

describe('rt-render SCENE… --out-dir DIR', () => {
  it('renders a folder, a glob and files on one pool, each to DIR/NAME.png, the same bytes as one at a time', async () => {
    const out = join(root, 'out-folder');
    const result = await cli([scenes, '--out-dir', out, ...W]);
    expect(result.code).toBe(0);
    expect(readdirSync(out).sort()).toEqual(['ball.png', 'tiny.png', 'wide.png']);
    const lines = result.stdout.trim().split('\n');
    expect(lines.slice(0, 3).map((line) => line.split(':')[0])).toEqual(['ball', 'tiny', 'wide'].map((n) => join(out, `${n}.png`)));
    expect(lines[3]).toMatch(new RegExp(`^3 scenes in \\d+\\.\\d\\d s: 3 written to ${out}$`));
    const single = join(root, 'single-ball.png');
    expect((await cli([join(scenes, 'ball.rt'), '-o', single, ...W])).code).toBe(0);
    expect(readFileSync(single).equals(readFileSync(join(out, 'ball.png')))).toBe(true);
    const globbed = join(root, 'out-glob');
    const glob = await cli([join(scenes, 't*.rt'), join(scenes, 'wide.rt'), '--out-dir', globbed, ...W]);
    expect(glob.code).toBe(0);
    expect(readdirSync(globbed).sort()).toEqual(['tiny.png', 'wide.png']);
    // A character class, and a glob that names a folder (its scenes).
    const classes = await cli([join(scenes, '[bt]*.rt'), '--out-dir', join(root, 'out-class'), ...W]);
    expect(classes.code).toBe(0);
    expect(readdirSync(join(root, 'out-class')).sort()).toEqual(['ball.png', 'tiny.png']);
    const folders = await cli([join(root, 'sc?nes'), '--out-dir', join(root, 'out-folders'), ...W]);
    expect(readdirSync(join(root, 'out-folders')).sort()).toEqual(['ball.png', 'tiny.png', 'wide.png']);
    expect(folders.code).toBe(0);
    const deep = await cli([join(root, '**', 'ball.rt'), '--out-dir', join(root, 'out-deep'), ...W]);
    expect(deep.code).toBe(0);
    expect(readdirSync(join(root, 'out-deep'))).toEqual(['ball.png']);
  });

  it('takes from a glob only .rt files, as from a folder, but a file named outright of any extension', async () => {
    const mixed = join(root, 'mixed');
    mkdirSync(join(mixed, 'inner'), { recursive: true });
    for (const name of ['a.rt', 'notes.txt', 'b.rt.bak', 'c.rt', join('inner', 'd.rt'), join('inner', 'e.png')]) writeFileSync(join(mixed, name), scene(8, 6));
    expect(await expandScenePaths([join(mixed, '*')])).toEqual([join(mixed, 'a.rt'), join(mixed, 'c.rt'), join(mixed, 'inner', 'd.rt')]);
    expect(await expandScenePaths([join(mixed, '**', '*')])).toEqual([join(mixed, 'a.rt'), join(mixed, 'c.rt'), join(mixed, 'inner', 'd.rt')]);
    expect(await expandScenePaths([join(mixed, '*.txt')])).toEqual({ error: `no scene matches ${join(mixed, '*.txt')}` });
    expect(await expandScenePaths([join(mixed, 'notes.txt')])).toEqual([join(mixed, 'notes.txt')]);
    expect(await expandScenePaths([mixed])).toEqual([join(mixed, 'a.rt'), join(mixed, 'c.rt')]);
  });

  it('exits 1 when a scene has errors, after trying every scene, and says which', async () => {
    const out = join(root, 'out-broken');
    const result = await cli([join(scenes, 'ball.rt'), broken, join(root, 'absent.rt'), join(scenes, 'wide.rt'), '--out-dir', out, ...W]);
    expect(result.code).toBe(1);
    expect(readdirSync(out).sort()).toEqual(['ball.png', 'wide.png']);
    expect(result.stderr).toContain(`${broken}: 1 error; nothing rendered`);
    expect(result.stderr).toContain(`${join(root, 'absent.rt')}: error: cannot read the scene`);
    expect(result.stdout).toContain(`4 scenes in `);
    expect(result.stdout).toContain(`: 2 written to ${out}, 2 not (${broken}, ${join(root, 'absent.rt')})`);
  });

  it('prints each scene\'s diagnostics at its turn, though the next scene is read while one renders', async () => {
    // One log of both streams, in the order written.
    const log: string[] = [];
    const warned = join(root, 'warned.rt');
    writeFileSync(warned, scene(16, 12).replace(' width 16', ' width 16\n shine 3'));
    const code = await runCli([join(scenes, 'ball.rt'), broken, warned, join(scenes, 'wide.rt'), '--out-dir', join(root, 'out-order'), ...W], {
      stdout: { write: (text: string) => log.push(...text.trimEnd().split('\n').map((line) => `out ${line}`)) },
      stderr: { write: (text: string) => log.push(...text.trimEnd().split('\n').map((line) => `err ${line}`)), isTTY: false },
    });
    expect(code).toBe(1);
    const place = (start: string) => log.findIndex((line) => line.startsWith(start));
    const order = [
      place(`out ${join(root, 'out-order', 'ball.png')}:`),
      place(`err ${broken}:2:`),
      place(`err ${broken}: 1 error; nothing rendered`),
      place(`err ${warned}:3:`),
      place(`out ${join(root, 'out-order', 'warned.png')}:`),
      place(`out ${join(root, 'out-order', 'wide.png')}:`),
      place('out 4 scenes in '),
    ];
    expect(order.every((at) => at >= 0), log.join('\n')).toBe(true);
    expect([...order].sort((a, b) => a - b)).toEqual(order);
    // The check prints them in the same places, before each scene's verdict.
    log.length = 0;
    await runCli(['check', join(scenes, 'ball.rt'), warned, '--golden', join(root, 'out-order'), ...W], {
      stdout: { write: (text: string) => log.push(...text.trimEnd().split('\n').map((line) => `out ${line}`)) },
      stderr: { write: (text: string) => log.push(...text.trimEnd().split('\n').map((line) => `err ${line}`)), isTTY: false },
    });
    const checked = [place(`out pass ${join(scenes, 'ball.rt')}`), place(`err ${warned}:3:`), place(`out pass ${warned}`)];
    expect(checked.every((at) => at >= 0), log.join('\n')).toBe(true);
    expect([...checked].sort((a, b) => a - b)).toEqual(checked);
  });

  it('says nothing but problems with --quiet', async () => {
    const result = await cli([scenes, '--out-dir', join(root, 'out-quiet'), '-q', ...W]);
    expect(result).toEqual({ code: 0, stdout: '', stderr: '' });
  });
});

describe('bad arguments exit 2 with a message and the usage', () => {
  const cases: [string[], string][] = [
    [[join(scenes, 'ball.rt'), join(scenes, 'wide.rt'), '-o', 'x.png'], '-o names one file, but 2 scenes were given'],
    [[scenes, '-o', 'x.png', '--out-dir', 'd'], 'give -o FILE (one scene) or --out-dir DIR, not both'],
    [[join(scenes, 'ball.rt')], 'no output given: add -o OUT.png (one scene) or --out-dir DIR'],
    [[join(scenes, 'nothing-*.rt'), '--out-dir', 'd'], `no scene matches ${join(scenes, 'nothing-*.rt')}`],
    [[join(root, 'empty'), '--out-dir', 'd'], `${join(root, 'empty')} is a folder with no .rt file in it`],
    [[join(scenes, 'ball.rt'), '--shard', '5/4', '-o', 'p.bin'], '--shard expects I/N, shard I of N, with 1 ≤ I ≤ N ≤ 10000 (as 2/4), got "5/4"'],
    [[join(scenes, 'ball.rt'), '--shard', '1/4'], 'no output given: add -o PART.bin'],
    [[scenes, '--shard', '1/4', '--out-dir', 'd'], '--shard renders one scene\'s share into one part file'],
    [[scenes, '--shard', '1/4', '-o', 'p.bin'], '--shard renders one scene, but 3 scenes were given'],
    [['check', scenes], 'no golden folder given: add --golden DIR'],
    [['check', scenes, '--golden', 'g', '--threshold', '256'], '--threshold expects a number from 0 to 255, got "256"'],
    [['check', scenes, '--golden', 'g', '--threshold', '-1'], '--threshold expects a number from 0 to 255, got "-1"'],
    [['check', scenes, '--golden', 'g', '--max-diff-pixels', '1.5'], '--max-diff-pixels expects a whole number'],
    [['check', scenes, '--golden', 'g', '--max-diff-ratio', '1.01'], '--max-diff-ratio expects a number from 0 to 1, got "1.01"'],
    [['check', scenes, '--golden', 'g', '--max-diff-pixels', '3', '--max-diff-ratio', '0.1'], 'give --max-diff-pixels or --max-diff-ratio, not both'],
    [['check', scenes, '--golden', 'g', '--out-dir', 'd'], '--out-dir is an option of rt-render, not of rt-render check'],
    [[scenes, '--out-dir', 'd', '--golden', 'g'], '--golden is an option of rt-render check, not of rt-render'],
    [['merge', '-o', 'x.png'], 'no part files given'],
    [['merge', 'p.bin'], 'no output given: add -o OUT.png'],
    [[scenes, '--out-dir=d', '--quiet=yes'], '--quiet takes no value'],
    [['merge', 'p.bin', '-o', 'x.png', '--workers', '2'], '--workers is an option of rt-render and rt-render check, not of rt-render merge'],
  ];
  it.each(cases)('%j', async (args, message) => {
    const result = await cli(args[0] === 'merge' ? args : [...args, ...W]);
    expect(result.stderr).toContain(message);
    expect(result.code).toBe(2);
    expect(result.stdout).toBe('');
  });

  it('refuses two scenes of one name, which would write one PNG', async () => {
    mkdirSync(join(root, 'other'), { recursive: true });
    writeFileSync(join(root, 'other', 'ball.rt'), scene(8, 8));
    const result = await cli([scenes, join(root, 'other'), '--out-dir', join(root, 'clash'), ...W]);
    expect(result.code).toBe(2);
    expect(result.stderr).toContain(`${join(scenes, 'ball.rt')} and ${join(root, 'other', 'ball.rt')} have the same name`);
    expect(existsSync(join(root, 'clash'))).toBe(false);
  });

  it('shows each command\'s usage, from the table of options, with --help', async () => {
    for (const [args, first, option] of [
      [['--help'], 'usage: rt-render SCENE.rt -o OUT.png', '--out-dir DIR'],
      [['check', '--help'], 'usage: rt-render check SCENE… --golden DIR', '--max-diff-ratio R'],
      [['merge', '-h'], 'usage: rt-render merge PART… -o OUT.png', '-o, --output FILE'],
    ] as const) {
      const result = await cli([...args]);
      expect(result.code).toBe(0);
      expect(result.stdout.startsWith(first)).toBe(true);
      expect(result.stdout).toContain(option);
    }
  });
});

describe('rt-render check', () => {
  it('exits 0 when every scene equals its golden, and prints a line per scene and the totals', async () => {
    const golden = await goldens('golden-equal');
    const result = await cli(['check', scenes, '--golden', golden, ...W]);
    expect(result.stderr).toBe('');
    expect(result.code).toBe(0);
    expect(result.stdout).toContain(`pass ${join(scenes, 'ball.rt')}: 0 pixels of 1200 over the threshold (at most 0 pixels)`);
    expect(result.stdout).toMatch(/\n3 scenes checked in \d+\.\d\d s: 3 passed, 0 failed\n$/);
  });

  it('holds --threshold at its edge: a change of d fails at d − 1 and passes at d', async () => {
    const golden = await goldens('golden-threshold');
    editPixels(join(golden, 'ball.png'), 1, 5);
    const strict = await cli(['check', join(scenes, 'ball.rt'), '--golden', golden, '--threshold', '4', ...W]);
    expect(strict.code).toBe(1);
    expect(strict.stderr).toContain(`FAIL ${join(scenes, 'ball.rt')}: 1 pixel differs by more than 4 (up to 5); at most 0 pixels may`);
    const loose = await cli(['check', join(scenes, 'ball.rt'), '--golden', golden, '--threshold', '5', ...W]);
    expect(loose.code).toBe(0);
    // A fractional threshold: 4.5 lets 4 through, not 5.
    expect((await cli(['check', join(scenes, 'ball.rt'), '--golden', golden, '--threshold', '4.5', ...W])).code).toBe(1);
  });

  it('holds --max-diff-pixels and --max-diff-ratio at their edges', async () => {
    const golden = await goldens('golden-count');
    editPixels(join(golden, 'ball.png'), 12, 40); // 12 of 1200 pixels: a ratio of 0.01
    const ball = join(scenes, 'ball.rt');
    const run = (...extra: string[]) => cli(['check', ball, '--golden', golden, ...extra, ...W]);
    expect((await run()).code).toBe(1);
    expect((await run('--max-diff-pixels', '11')).code).toBe(1);
    expect((await run('--max-diff-pixels', '12')).code).toBe(0);
    expect((await run('--max-diff-ratio', '0.0099')).code).toBe(1);
    expect((await run('--max-diff-ratio', '0.01')).code).toBe(0);
    expect((await run('--max-diff-ratio', '1')).code).toBe(0);
    // The threshold and the count together: changes of 40 are within a threshold of 40.
    expect((await run('--threshold', '40')).code).toBe(0);
    const failing = await run('--max-diff-pixels', '11');
    expect(failing.stderr).toContain('12 pixels differ by more than 0 (up to 40); at most 11 pixels may');
  });

  it('fails a missing golden and a golden of another size with their own messages, and writes the report and JUnit XML', async () => {
    const golden = await goldens('golden-report');
    writeFileSync(join(golden, 'wide.png'), readFileSync(join(golden, 'tiny.png')));
    editPixels(join(golden, 'ball.png'), 1, 1);
    const missing = join(golden, 'tiny.png');
    const tinyBytes = readFileSync(missing);
    rmSync(missing);
    const report = join(root, 'report');
    const junit = join(root, 'results', 'junit.xml');
    const result = await cli(['check', scenes, broken, '--golden', golden, '--report', report, '--junit', junit, ...W]);
    expect(result.code).toBe(1);
    expect(result.stderr).toContain(`FAIL ${join(scenes, 'tiny.rt')}: no golden image at ${missing}; run with --update to write it`);
    expect(result.stderr).toContain(`FAIL ${join(scenes, 'wide.rt')}: the image is 48×20, but its golden ${join(golden, 'wide.png')} is 8×6`);
    expect(result.stderr).toContain(`FAIL ${join(scenes, 'ball.rt')}: 1 pixel differs by more than 0 (up to 1)`);
    expect(result.stderr).toContain(`FAIL ${broken}: the scene has 1 error; nothing rendered`);
    expect(result.stderr).toContain(`4 scenes checked in `);
    expect(result.stderr).toContain(`: 0 passed, 4 failed (ball, tiny, wide, broken); report: ${join(report, 'index.html')}`);
    // Each failure's images: all three where there is a golden of the same size.
    expect(readdirSync(report).sort()).toEqual(['ball-actual.png', 'ball-diff.png', 'ball-expected.png', 'index.html', 'tiny-actual.png', 'wide-actual.png', 'wide-expected.png']);
    const diff = decodePng(readFileSync(join(report, 'ball-diff.png')));
    const red = [...Array(diff.width * diff.height).keys()].filter((p) => diff.data[p * 4] === 255 && diff.data[p * 4 + 1] === 0 && diff.data[p * 4 + 2] === 0);
    expect(red).toEqual([0]); // the one changed pixel, in red; the rest a dimmed copy
    const golden0 = decodePng(readFileSync(join(golden, 'ball.png')));
    expect(diff.data[4]).toBe(Math.trunc((golden0.data[4] + golden0.data[5] + golden0.data[6]) / 9));
    const html = readFileSync(join(report, 'index.html'), 'utf8');
    for (const file of ['ball-actual.png', 'ball-expected.png', 'ball-diff.png', 'tiny-actual.png']) expect(html).toContain(`src="${file}"`);
    // JUnit: one test case per scene, failures with their message and figures.
    const xml = readFileSync(junit, 'utf8');
    expect(xml).toMatch(/^<\?xml version="1.0" encoding="UTF-8"\?>\n<testsuites name="rt-render check" tests="4" failures="3" errors="1" skipped="0" time="[\d.]+">/);
    const cases = [...xml.matchAll(/<testcase classname="rt-render check" name="([^"]+)" file="([^"]+)" time="[\d.]+"/g)].map((m) => [m[1], m[2]]);
    expect(cases).toEqual([
      ['ball', join(scenes, 'ball.rt')],
      ['tiny', join(scenes, 'tiny.rt')],
      ['wide', join(scenes, 'wide.rt')],
      ['broken', broken],
    ]);
    expect(xml).toContain('<failure message="1 pixel differs by more than 0 (up to 1); at most 0 pixels may" type="image-mismatch">differing pixels: 1 of 1200 (0.0833%)');
    expect(xml).toContain(`<error message="the scene has 1 error; nothing rendered" type="scene-error">`);
    expect(xml).toContain('first differing pixel: x 0, y 0 (from the top left)');
    expect(xml).toContain('[[ATTACHMENT|ball-diff.png]]');
    writeFileSync(missing, tinyBytes);
    // A second run drops the images of scenes that pass now.
    expect((await cli(['check', join(scenes, 'tiny.rt'), '--golden', golden, '--report', report, ...W])).code).toBe(0);
    expect(readdirSync(report).filter((f) => f.startsWith('tiny-'))).toEqual([]);
    expect(readdirSync(report)).toContain('ball-diff.png'); // not checked this time: left alone
    // A golden that is not a PNG is a failure that says so.
    writeFileSync(join(golden, 'wide.png'), 'not a PNG');
    const unreadable = await cli(['check', join(scenes, 'wide.rt'), '--golden', golden, ...W]);
    expect(unreadable.code).toBe(1);
    expect(unreadable.stderr).toContain(`FAIL ${join(scenes, 'wide.rt')}: the golden ${join(golden, 'wide.png')} is not a PNG that can be read (`);
  });

  it('writes the goldens that are missing or fail with --update, and leaves the passing ones alone', async () => {
    const golden = await goldens('golden-update');
    editPixels(join(golden, 'ball.png'), 3, 9);
    rmSync(join(golden, 'tiny.png'));
    const before = statSync(join(golden, 'wide.png')).mtimeMs;
    const result = await cli(['check', scenes, '--golden', golden, '--update', ...W]);
    expect(result.code).toBe(0);
    expect(result.stdout).toContain(`updated ${join(scenes, 'ball.rt')}: golden written to ${join(golden, 'ball.png')} (3 pixels differ`);
    expect(result.stdout).toContain(`updated ${join(scenes, 'tiny.rt')}: golden written to ${join(golden, 'tiny.png')} (no golden image`);
    expect(result.stdout).toContain(`pass ${join(scenes, 'wide.rt')}`);
    expect(result.stdout).toContain('3 scenes checked in ');
    expect(result.stdout).toContain(': 1 passed, 0 failed, 2 goldens written');
    expect(statSync(join(golden, 'wide.png')).mtimeMs).toBe(before);
    expect((await cli(['check', scenes, '--golden', golden, ...W])).code).toBe(0);
    // A new golden folder is made.
    expect((await cli(['check', join(scenes, 'tiny.rt'), '--golden', join(root, 'new-goldens'), '--update', ...W])).code).toBe(0);
    expect(existsSync(join(root, 'new-goldens', 'tiny.png'))).toBe(true);
  });
});

describe('the progress line', () => {
  it('reads pass, share, rays per second and time left', () => {
    expect(progressText('[2/24] ball.rt', { pass: 2, passes: 6, done: 0.25, rays: 3_000_000 }, 1000)).toBe('[2/24] ball.rt  pass 3/6   25%  3.00 M rays/s  3.0 s left');
    expect(progressText('x.rt', { pass: 5, passes: 6, done: 1, rays: 900 }, 2000)).toBe('x.rt  pass 6/6  100%  450 rays/s  done');
  });

  it(`is redrawn in place at most ${MAX_REDRAWS_PER_SECOND} times a second, cut to the terminal, and erased before other output`, () => {
    let now = 0;
    const written: string[] = [];
    const line = new ProgressLine({ write: (text) => written.push(text), now: () => now, columns: () => 30 });
    line.begin('scene.rt');
    for (let ms = 0; ms <= 1000; ms += 10) {
      now = ms;
      line.update({ pass: 0, passes: 6, done: ms / 2000, rays: ms });
    }
    expect(written.length).toBe(MAX_REDRAWS_PER_SECOND + 1); // at 0, 100, …, 1000 ms
    for (const text of written) {
      expect(text.startsWith('\r\x1b[K')).toBe(true);
      expect(text.length - 4).toBeLessThanOrEqual(29);
    }
    line.clear();
    expect(written.at(-1)).toBe('\r\x1b[K');
    line.clear();
    expect(written.length).toBe(MAX_REDRAWS_PER_SECOND + 2); // nothing to erase the second time
  });

  it('shows on a terminal (the scene count first for a batch), not elsewhere, not with --quiet, and always with --progress', async () => {
    const args = [scenes, '--out-dir', join(root, 'out-progress'), ...W];
    const onTerminal = await cli(args, true);
    expect(onTerminal.code).toBe(0);
    expect(onTerminal.stderr).toMatch(/\r\x1b\[K\[1\/3\] ball\.rt {2}pass \d\/6 +\d+% {2}\S+ (\S+ )?rays\/s {2}/);
    expect(onTerminal.stderr).toContain('[3/3] wide.rt');
    // Erased before each summary line, so none lands inside it.
    expect(onTerminal.stderr.endsWith('\r\x1b[K')).toBe(true);
    expect((await cli(args, false)).stderr).toBe('');
    expect((await cli([...args, '--quiet'], true)).stderr).toBe('');
    expect((await cli([...args, '--progress'], false)).stderr).toContain('[2/3] tiny.rt  pass');
  });
});
