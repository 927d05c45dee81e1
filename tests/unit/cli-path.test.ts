/**
 * rt-render on path traced scenes, through `runCli` in-process with fake streams: `spp` samples
 * per pixel (`--spp` overrides, its bounds checked), the noise printed, the same bytes on 1 and
 * 3 workers, shards of samples merged into the whole render's bytes, and `check --golden`.
 */

import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { runCli } from '../../src/cli/run-cli.ts';
import { decodePng } from '../../src/node/png.ts';
import { MAX_SAMPLES_PER_PIXEL } from '../../src/scene-lang/index.ts';
import { smallCornellBox } from '../support/small-cornell-box.ts';

async function cli(args: string[]): Promise<{ code: number; stdout: string; stderr: string }> {
  let stdout = '';
  let stderr = '';
  const code = await runCli(args, {
    stdout: { write: (text: string) => (stdout += text) },
    stderr: { write: (text: string) => (stderr += text), isTTY: false },
  });
  return { code, stdout, stderr };
}

const root = mkdtempSync(join(tmpdir(), 'rt-cli-path-'));
const scene = join(root, 'box.rt');
writeFileSync(scene, smallCornellBox(40, 6));
const whitted = join(root, 'plain.rt');
writeFileSync(whitted, 'global {\n width 8\n height 6\n}\nlight {\n coords 0 0 9\n}\nitem {\n type sphere\n}\n');

const bytesOf = (file: string) => readFileSync(file);

describe('rt-render --spp', () => {
  it.each([
    ['0', `--spp expects a whole number from 1 to ${MAX_SAMPLES_PER_PIXEL}, got "0"`],
    [String(MAX_SAMPLES_PER_PIXEL + 1), `--spp expects a whole number from 1 to ${MAX_SAMPLES_PER_PIXEL}, got "${MAX_SAMPLES_PER_PIXEL + 1}"`],
    ['2.5', '--spp expects a whole number'],
    ['many', '--spp expects a whole number'],
  ])('refuses --spp %s with exit 2', async (value, message) => {
    const result = await cli([scene, '-o', join(root, 'x.png'), '--spp', value]);
    expect(result.code).toBe(2);
    expect(result.stderr).toContain(message);
  });

  it('is in the usage of render and check, and not an option of merge', async () => {
    expect((await cli(['--help'])).stdout).toMatch(/--spp N\s+samples per pixel a path traced scene/);
    expect((await cli(['check', '--help'])).stdout).toContain('--spp N');
    expect((await cli(['merge', 'p.bin', '-o', 'x.png', '--spp', '4'])).stderr).toContain('--spp is an option of rt-render and rt-render check, not of rt-render merge');
  });

  it('says so when the scene is not path traced, and renders it as it is', async () => {
    const plain = await cli([whitted, '-o', join(root, 'plain.png'), '--workers', '1']);
    const withSpp = await cli([whitted, '-o', join(root, 'plain-spp.png'), '--workers', '1', '--spp', '8']);
    expect(withSpp.code).toBe(0);
    expect(withSpp.stderr).toContain(`${whitted}: warning: --spp is for path traced scenes (global integrator path); this one is not, so it renders as it is`);
    expect(plain.stdout).not.toContain('samples per pixel');
    expect(bytesOf(join(root, 'plain-spp.png')).equals(bytesOf(join(root, 'plain.png')))).toBe(true);
  });
});

describe('rt-render on a path traced scene', () => {
  it('renders spp samples per pixel, prints the noise, and gives the same bytes on 1 and 3 workers', async () => {
    const one = await cli([scene, '-o', join(root, 'one.png'), '--workers', '1']);
    const three = await cli([scene, '-o', join(root, 'three.png'), '--workers', '3']);
    expect(one.code).toBe(0);
    expect(three.code).toBe(0);
    expect(one.stdout).toMatch(/one\.png: 40×40, 6 samples per pixel, noise \d+\.\d\d%, 9600 samples, /);
    expect(bytesOf(join(root, 'three.png')).equals(bytesOf(join(root, 'one.png')))).toBe(true);
    // The noise is the same figure, worked out from the same sums.
    expect(three.stdout.match(/noise [^,]+/)![0]).toBe(one.stdout.match(/noise [^,]+/)![0]);
    const image = decodePng(bytesOf(join(root, 'one.png')));
    expect([image.width, image.height]).toEqual([40, 40]);
  });

  it('takes --spp over the scene\'s spp, and more samples are less noise', async () => {
    const few = await cli([scene, '-o', join(root, 'few.png'), '--workers', '2', '--spp', '2']);
    const many = await cli([scene, '-o', join(root, 'many.png'), '--workers', '2', '--spp', '32']);
    expect(few.stdout).toContain('2 samples per pixel');
    expect(many.stdout).toContain('32 samples per pixel');
    const noise = (text: string) => Number(/noise (\d+\.\d+)%/.exec(text)![1]);
    expect(noise(many.stdout)).toBeLessThan(noise(few.stdout) / 2);
    expect(bytesOf(join(root, 'many.png')).equals(bytesOf(join(root, 'few.png')))).toBe(false);
    // One sample per pixel has no variance to measure.
    const single = await cli([scene, '-o', join(root, 'single.png'), '--workers', '2', '--spp', '1']);
    expect(single.stdout).toContain('1 samples per pixel, noise not measurable');
  });

  it('merges shards of samples, in any order, into the whole render\'s bytes', async () => {
    const whole = await cli([scene, '-o', join(root, 'whole.png'), '--workers', '2', '--spp', '7']);
    expect(whole.code).toBe(0);
    const parts = [1, 2, 3].map((i) => join(root, `part-${i}.bin`));
    for (const [i, part] of parts.entries()) {
      const shard = await cli([scene, '--shard', `${i + 1}/3`, '-o', part, '--workers', '2', '--spp', '7']);
      expect(shard.code).toBe(0);
      expect(shard.stdout).toContain(`shard ${i + 1}/3 of ${scene}, samples ${[0, 2, 4][i]} to ${[2, 4, 7][i]} of every pixel's`);
    }
    const merged = await cli(['merge', parts[2], parts[0], parts[1], '-o', join(root, 'merged.png')]);
    expect(merged.code).toBe(0);
    expect(bytesOf(join(root, 'merged.png')).equals(bytesOf(join(root, 'whole.png')))).toBe(true);
    // A part of another spp is of another scene (its header differs), and is named.
    const other = join(root, 'part-other.bin');
    expect((await cli([scene, '--shard', '3/3', '-o', other, '--workers', '2', '--spp', '8'])).code).toBe(0);
    const mixed = await cli(['merge', parts[0], parts[1], other, '-o', join(root, 'mixed.png')]);
    expect(mixed.code).toBe(1);
    expect(mixed.stderr).toContain(`${other}: another scene`);
  });

  it('checks against a golden: written with --update, then passing byte for byte', async () => {
    const golden = join(root, 'golden');
    expect((await cli(['check', scene, '--golden', golden, '--update', '--workers', '2'])).code).toBe(0);
    const checked = await cli(['check', scene, '--golden', golden, '--workers', '3']);
    expect(checked.code).toBe(0);
    expect(checked.stdout).toContain(`pass ${scene}`);
    const noisier = await cli(['check', scene, '--golden', golden, '--workers', '2', '--spp', '3']);
    expect(noisier.code).toBe(1);
  });
});
