/**
 * Shards and their part files: the format read back as written and refused when damaged, and
 * the merge of a scene's shards, in any order, byte for byte the whole render; a missing,
 * repeated or mismatched part is an error that names it.
 */

import { createHash } from 'node:crypto';
import { join } from 'node:path';
import { afterAll, describe, expect, it } from 'vitest';
import { loadSceneFile } from '../../src/node/load-scene.ts';
import { createNodePool } from '../../src/node/node-pool.ts';
import { encodePng } from '../../src/node/png.ts';
import { PATH_SUM_FIELDS } from '../../src/tracer/layout.ts';
import { PART_FORMAT_VERSION, PartKind, readPart, rendererDigest, writePart, type Part } from '../../src/node/part-file.ts';
import { renderOnPool } from '../../src/node/render-file.ts';
import { isShardTile, mergeParts, parseShard, renderShard } from '../../src/node/shards.ts';
import { planScene } from '../../src/workers/tile-pool.ts';
import { REPO_ROOT } from '../support/shared.ts';

const pool = createNodePool(2);
afterAll(() => pool.close());

const header = {
  kind: PartKind.Tiles,
  index: 2,
  count: 3,
  sceneDigest: 'ab'.repeat(32),
  rendererDigest: rendererDigest(),
  width: 4,
  height: 2,
  bufferWidth: 8,
  bufferHeight: 4,
  supersample: 2,
  refines: true,
  planTiles: 7,
  sampleRange: [0, 0] as [number, number],
} as const;

/** A part's bytes with its checksum made again after an edit (a forged part, not a damaged one). */
function reseal(bytes: Uint8Array, edit: (view: DataView) => void): Uint8Array {
  const copy = bytes.slice();
  edit(new DataView(copy.buffer));
  const read = readPart(copy);
  if (!('error' in read) || !read.error.includes('checksum')) return copy;
  copy.set(createHash('sha256').update(copy.subarray(0, copy.length - 32)).digest(), copy.length - 32);
  return copy;
}

describe('part files', () => {
  it('read back as written, for tiles and for sample ranges', () => {
    const tiles: Part = { header, tiles: [{ index: 1, samples: new Uint8Array([1, 2, 3]) }, { index: 4, samples: new Uint8Array([4, 5, 6, 7, 8, 9]) }] };
    const read = readPart(writePart(tiles));
    expect(read).toEqual(tiles);
    const sums: Part = { header: { ...header, kind: PartKind.Samples, planTiles: 0, sampleRange: [16, 32] }, exposureScale: 0.5, sums: new Float64Array(8 * 4 * PATH_SUM_FIELDS).map((_, i) => i / 3) };
    expect(readPart(writePart(sums))).toEqual(sums);
  });

  it('are refused when they are not parts, of another version, cut short or damaged', () => {
    const bytes = writePart({ header, tiles: [{ index: 1, samples: new Uint8Array([1, 2, 3]) }] });
    expect(readPart(new TextEncoder().encode('PNG and more bytes than a header, surely, many more bytes than that, yes'))).toEqual({ error: expect.stringContaining('not a part file') });
    expect(readPart(bytes.subarray(0, bytes.length - 1))).toEqual({ error: expect.stringContaining('cut short') });
    expect(readPart(bytes.subarray(0, 50))).toEqual({ error: expect.stringContaining('cut short') });
    const damaged = bytes.slice();
    damaged[130] ^= 1;
    expect(readPart(damaged)).toEqual({ error: 'its checksum does not match: the file is damaged' });
    const newer = bytes.slice();
    new DataView(newer.buffer).setUint32(8, PART_FORMAT_VERSION + 1, true);
    expect(readPart(newer)).toEqual({ error: `part format version ${PART_FORMAT_VERSION + 1}, but this rt-render reads version ${PART_FORMAT_VERSION}` });
  });
});

describe('--shard I/N', () => {
  it('reads I/N from 1/1 up, and refuses anything else', () => {
    expect(parseShard('2/4')).toEqual({ index: 2, count: 4 });
    expect(parseShard('1/1')).toEqual({ index: 1, count: 1 });
    for (const bad of ['0/4', '5/4', '2', '2/0', '-1/4', 'a/b', '1.5/4', '1/10001', '']) expect(parseShard(bad), bad).toMatch(/^--shard expects I\/N/);
  });

  it('gives every tile of the plan to exactly one shard', () => {
    for (const count of [1, 3, 4]) {
      for (let tile = 0; tile < 50; tile++) {
        expect([...Array(count).keys()].filter((i) => isShardTile(tile, { index: i + 1, count })).length).toBe(1);
      }
    }
  });
});

describe('merging shards', () => {
  // Adaptive refining (a seventh pass), supersampling at highdef 2 and a draft at highdef 0.5.
  const scenes = ['sampling', 'supersample', 'draft'];

  it.each(scenes)('%s: four shards merged in any order are the whole render, byte for byte', async (name) => {
    const loaded = await loadSceneFile(join(REPO_ROOT, 'scenes', `${name}.rt`));
    const packed = loaded.packed!;
    const whole = encodePng((await renderOnPool(pool, packed)).image);
    const parts: { name: string; bytes: Uint8Array }[] = [];
    for (let index = 1; index <= 4; index++) parts.push({ name: `part-${index}.bin`, bytes: (await renderShard(pool, packed, { index, count: 4 })).bytes });
    for (const order of [[0, 1, 2, 3], [3, 1, 0, 2], [2, 3, 1, 0]]) {
      const merged = mergeParts(order.map((i) => parts[i]));
      if ('error' in merged) throw new Error(merged.error);
      expect(encodePng(merged.image).equals(whole), order.join(',')).toBe(true);
    }
    expect(planScene(packed).length).toBeGreaterThan(4);
  });

  it('names a missing, repeated, damaged or mismatched part', async () => {
    const one = (await loadSceneFile(join(REPO_ROOT, 'scenes', 'draft.rt'))).packed!;
    const other = (await loadSceneFile(join(REPO_ROOT, 'scenes', 'sampling.rt'))).packed!;
    const parts: { name: string; bytes: Uint8Array }[] = [];
    for (let index = 1; index <= 3; index++) parts.push({ name: `part-${index}.bin`, bytes: (await renderShard(pool, one, { index, count: 3 })).bytes });
    expect(mergeParts([parts[0], parts[2]])).toEqual({ error: 'shard 2 of 3 missing: the 2 parts given are shards 1, 3' });
    expect(mergeParts([parts[0], parts[1], parts[1], parts[2]])).toEqual({ error: 'part-2.bin: given twice' });
    expect(mergeParts([parts[0], parts[1], { ...parts[1], name: 'copy.bin' }, parts[2]])).toEqual({ error: 'copy.bin: shard 2/3 again (part-2.bin is that shard too)' });
    expect(mergeParts([])).toEqual({ error: 'no parts given' });
    const damaged = { name: 'part-3.bin', bytes: parts[2].bytes.slice(0, 200) };
    expect(mergeParts([parts[0], parts[1], damaged])).toEqual({ error: expect.stringMatching(/^part-3\.bin: .*cut short/) });
    const foreign = { name: 'other-2.bin', bytes: (await renderShard(pool, other, { index: 2, count: 3 })).bytes };
    expect(mergeParts([parts[0], foreign, parts[2]])).toEqual({ error: expect.stringMatching(/^other-2\.bin: another scene \(160×120, scene [0-9a-f]{12}\) than part-1\.bin \(640×480, scene [0-9a-f]{12}\)/) });
    // The same size, another scene: only the digest of its packed bytes tells.
    const sameSize = { name: 'forged-2.bin', bytes: reseal(parts[1].bytes, (view) => view.setUint8(24, view.getUint8(24) ^ 0xff)) };
    expect(mergeParts([parts[0], sameSize, parts[2]])).toEqual({ error: expect.stringMatching(/^forged-2\.bin: another scene \(640×480, scene [0-9a-f]{12}\) than part-1\.bin/) });
    const otherBuild = { name: 'old-2.bin', bytes: reseal(parts[1].bytes, (view) => view.setUint8(56, view.getUint8(56) ^ 0xff)) };
    expect(mergeParts([parts[0], otherBuild, parts[2]])).toEqual({ error: expect.stringMatching(/^old-2\.bin: another renderer version/) });
    // A part of the right shard that lacks one of its tiles, or holds another shard's.
    const second = readPart(parts[1].bytes);
    if ('error' in second || !('tiles' in second)) throw new Error('part 2 does not read back');
    const short = { name: 'short-2.bin', bytes: writePart({ header: second.header, tiles: second.tiles.slice(1) }) };
    expect(mergeParts([parts[0], short, parts[2]])).toEqual({ error: `short-2.bin: tile ${second.tiles[0].index} of its shard is missing` });
    const stray = { name: 'stray-2.bin', bytes: writePart({ header: second.header, tiles: [...second.tiles, { index: 0, samples: new Uint8Array(3) }] }) };
    expect(mergeParts([parts[0], stray, parts[2]])).toEqual({ error: "stray-2.bin: tile 0 is not one of shard 2/3's" });
    // Parts of sample ranges must follow one another from sample 0.
    const range = (index: number, sampleRange: [number, number]) =>
      writePart({ header: { ...header, kind: PartKind.Samples, index, count: 2, planTiles: 0, sampleRange }, exposureScale: 1, sums: new Float64Array(8 * 4 * PATH_SUM_FIELDS) });
    expect(mergeParts([{ name: 'a.bin', bytes: range(1, [0, 8]) }, { name: 'b.bin', bytes: range(2, [9, 16]) }])).toEqual({ error: 'b.bin: shard 2/2 holds samples 9 to 16, but the shards before it end at sample 8' });
    expect(mergeParts([{ name: 'b.bin', bytes: range(2, [8, 16]) }, { name: 'a.bin', bytes: range(1, [0, 8]) }])).toMatchObject({ shards: 2, image: { width: 4, height: 2 } });
    // A stale part first in the list is still the one named.
    expect(mergeParts([foreign, parts[0], parts[1], parts[2]])).toEqual({ error: expect.stringMatching(/^other-2\.bin: another scene \(160×120, .*\) than part-1\.bin/) });
    const fourths = { name: 'part-2-of-4.bin', bytes: (await renderShard(pool, one, { index: 2, count: 4 })).bytes };
    expect(mergeParts([parts[0], fourths, parts[2]])).toEqual({ error: expect.stringMatching(/^part-2-of-4\.bin: another shard count \(cut into 4\) than part-1\.bin \(cut into 3\)/) });
  });
});
