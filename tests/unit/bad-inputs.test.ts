/**
 * Every row of the bad-input catalogue (tests/catalogue/bad-inputs.ts, docs/bad-inputs.md) in the
 * CLI, run in-process through `runCli`: the located message, exit code 1 and no file written for
 * an error; the warning and a complete PNG for a warning; never a stack trace.
 */

import { existsSync, mkdirSync, mkdtempSync, readdirSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { runCli } from '../../src/cli/run-cli.ts';
import { decodePng } from '../../src/node/png.ts';
import { BAD_INPUTS, TEXTURE_FOLDER, type Expected } from '../catalogue/bad-inputs.ts';
import { REPO_ROOT } from '../support/shared.ts';

async function cli(args: string[]): Promise<{ code: number; stdout: string; stderr: string }> {
  let stdout = '';
  let stderr = '';
  const code = await runCli(args, { stdout: { write: (t: string) => (stdout += t) }, stderr: { write: (t: string) => (stderr += t) } });
  return { code, stdout, stderr };
}

/** The line of stderr that reports `expected` for `file`, or undefined. */
function reported(stderr: string, file: string, expected: Expected): string | undefined {
  const place = expected.line === null ? '' : `:${expected.line}:${expected.column}`;
  const prefix = `${file}${place}: ${expected.severity}: `;
  return stderr.split('\n').find((line) => {
    if (!line.startsWith(prefix)) return false;
    const message = line.slice(prefix.length);
    return typeof expected.message === 'string' ? message.startsWith(expected.message) : expected.message.test(message);
  });
}

describe('the bad-input catalogue in the CLI', () => {
  it.each(BAD_INPUTS.filter((row) => row.cli).map((row) => [row.id, row] as const))('%s', async (_, row) => {
    const expected = row.cli!;
    // A project-like layout: the scene in scenes/, its textures under public/textures/.
    const root = mkdtempSync(join(tmpdir(), `rt-bad-${row.id}-`));
    const scene = join(root, 'scenes', 'scene.rt');
    const textures = join(root, 'public', 'textures');
    mkdirSync(join(textures, TEXTURE_FOLDER), { recursive: true });
    mkdirSync(dirname(scene), { recursive: true });
    writeFileSync(scene, row.sceneBytes ? row.sceneBytes() : row.scene);
    for (const [name, bytes] of Object.entries(row.files ?? {})) writeFileSync(join(textures, TEXTURE_FOLDER, name), bytes());
    const output = join(root, 'out', 'image.png');
    mkdirSync(dirname(output));

    const result = await cli([scene, '-o', output, '--workers', '1', '--textures', textures]);

    expect(reported(result.stderr, scene, expected), `stderr was:\n${result.stderr.slice(0, 2000)}`).toBeDefined();
    expect(result.stderr).not.toMatch(/\n\s+at /); // no stack trace
    if (expected.severity === 'error') {
      expect(result.code).toBe(1);
      expect(result.stderr).toContain(`${scene}: `);
      expect(readdirSync(dirname(output))).toEqual([]); // no PNG, no temporary file
    } else {
      expect(result.code).toBe(0);
      expect(decodePng(readFileSync(output)).width).toBeGreaterThan(0);
      expect(readdirSync(dirname(output))).toEqual(['image.png']);
    }
  });
});

describe('textures and output in the CLI', () => {
  const root = mkdtempSync(join(tmpdir(), 'rt-cli-files-'));
  const project = join(root, 'project');
  mkdirSync(join(project, 'scenes'), { recursive: true });
  mkdirSync(join(project, 'shared-textures'), { recursive: true });
  writeFileSync(join(project, 'shared-textures', 'words.png'), 'not an image, but readable');
  const scene = join(project, 'scenes', 'scene.rt');
  writeFileSync(scene, 'global {\n width 8\n height 8\n}\nitem {\n type plane\n tex ../shared-textures/words.png\n}\n');

  it('reads a texture outside the scene’s folder only from a folder named with --textures', async () => {
    const refused = await cli([scene, '-o', join(root, 'a.png'), '--workers', '1']);
    expect(refused.stderr).toContain('outside the folders textures are read from');
    const allowed = await cli([scene, '-o', join(root, 'b.png'), '--workers', '1', '--textures', join(project, 'shared-textures')]);
    // Read this time: the file is reached, and found not to be an image.
    expect(allowed.stderr).toContain('it is neither a PNG nor a JPEG file');
    expect(allowed.stderr).not.toContain('outside the folders');
  });

  it('refuses a texture reached through a symbolic link out of the allowed folders', async () => {
    const { symlinkSync } = await import('node:fs');
    const link = join(project, 'scenes', 'linked.png');
    if (!existsSync(link)) symlinkSync(join(REPO_ROOT, 'package.json'), link);
    const linked = join(project, 'scenes', 'linked.rt');
    writeFileSync(linked, 'global {\n width 8\n height 8\n}\nitem {\n type plane\n tex linked.png\n}\n');
    const result = await cli([linked, '-o', join(root, 'c.png'), '--workers', '1']);
    expect(result.stderr).toContain('outside the folders textures are read from');
  });

  it('names a linked texture folder and its target, and says how to allow it', async () => {
    const { realpathSync, symlinkSync } = await import('node:fs');
    // A scene folder whose tex/ is a link to a folder elsewhere, as shared asset folders are.
    const elsewhere = join(root, 'elsewhere', 'tex');
    mkdirSync(elsewhere, { recursive: true });
    writeFileSync(join(elsewhere, 'earth.png'), 'not an image, but readable');
    const sceneDir = join(root, 'linked-scene');
    mkdirSync(sceneDir, { recursive: true });
    if (!existsSync(join(sceneDir, 'tex'))) symlinkSync(elsewhere, join(sceneDir, 'tex'));
    const linked = join(sceneDir, 'earth.rt');
    writeFileSync(linked, 'global {\n width 8\n height 8\n}\nitem {\n type plane\n tex tex/earth.png\n}\n');
    const target = realpathSync(elsewhere);
    const refused = await cli([linked, '-o', join(root, 'd.png'), '--workers', '1']);
    expect(refused.stderr).toContain(
      `${linked}:7:6: warning: tex: cannot use "tex/earth.png": tex is a link to ${target}, outside the folders textures are read from (${sceneDir}); allow it with --textures ${target}`,
    );
    // The advice works: with that folder allowed the file is read (and found not to be an image).
    const allowed = await cli([linked, '-o', join(root, 'd.png'), '--workers', '1', '--textures', target]);
    expect(allowed.stderr).toContain('it is neither a PNG nor a JPEG file');
  });

  it('writes nothing, not even a temporary file, when the PNG cannot be written', async () => {
    const good = join(root, 'good.rt');
    writeFileSync(good, 'global {\n width 8\n height 8\n}\nitem {\n type sphere\n}\n');
    const result = await cli([good, '-o', join(root, 'no-such-folder', 'x.png'), '--workers', '1']);
    expect(result.code).toBe(1);
    expect(result.stderr).toMatch(/x\.png: cannot write the PNG: ENOENT/);
    expect(readdirSync(root).filter((name) => name.endsWith('.tmp'))).toEqual([]);
  });

  it('replaces an existing PNG only with a complete one', async () => {
    const good = join(root, 'replace.rt');
    writeFileSync(good, 'global {\n width 8\n height 6\n}\nitem {\n type sphere\n}\n');
    const output = join(root, 'replace.png');
    writeFileSync(output, 'the previous image');
    const broken = join(root, 'broken.rt');
    writeFileSync(broken, 'item {\n type torus\n}\n');
    expect((await cli([broken, '-o', output, '--workers', '1'])).code).toBe(1);
    expect(readFileSync(output, 'utf8')).toBe('the previous image');
    expect((await cli([good, '-o', output, '--workers', '1'])).code).toBe(0);
    expect(decodePng(readFileSync(output))).toMatchObject({ width: 8, height: 6 });
    expect(readdirSync(root).filter((name) => name.endsWith('.tmp'))).toEqual([]);
  });
});
