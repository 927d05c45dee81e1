/**
 * Splitting a render across processes or machines: `--shard I/N` traces every N-th tile of the
 * frame's plan (from the I-th), into a part file (`part-file.ts`), and a merge paints every
 * part's tiles into one buffer. Tiles trace the same wherever and in whatever order they are
 * traced, so the merged image is byte for byte the whole render's.
 *
 * A path traced scene is split by samples instead: shard I of N accumulates, over the whole
 * frame, its share of each pixel's samples (`shardSamples`), and a merge adds the parts' exact
 * sums (`PathAccumulator.addFrame`), which is again the whole render's image byte for byte.
 */

import {
  PathAccumulator,
  SAMPLE_BYTES,
  SampleImage,
  exposureScale,
  imageSize,
  isPathTraced,
  planAccumulation,
  planTiles,
  refinesEdges,
  sampleBufferSize,
  sampleCount,
  samplesPerPixel,
  supersampling,
  type PackedScene,
  type Tile,
} from '../tracer/index.ts';
import { planScene, type TilePool } from '../workers/tile-pool.ts';
import { PartKind, readPart, rendererDigest, sceneDigest, writePart, type Part, type PartHeader, type PartTile } from './part-file.ts';
import type { RgbaImage } from './png.ts';
import { resolveImage } from './render-image.ts';
import { traceOnPool, type TraceOptions } from './render-file.ts';

/** One shard of N: `index` from 1 to `count`. */
export interface Shard {
  readonly index: number;
  readonly count: number;
}

/** The most shards a frame is cut into (far more than machines anyone spreads one image over). */
export const MAX_SHARDS = 10_000;

/** Reads `I/N` (1 ≤ I ≤ N ≤ MAX_SHARDS), or says why it is not a shard. */
export function parseShard(text: string): Shard | string {
  const match = /^(\d+)\/(\d+)$/.exec(text.trim());
  const why = `--shard expects I/N, shard I of N, with 1 ≤ I ≤ N ≤ ${MAX_SHARDS} (as 2/4), got ${JSON.stringify(text)}`;
  if (!match) return why;
  const index = Number(match[1]);
  const count = Number(match[2]);
  if (count < 1 || count > MAX_SHARDS || index < 1 || index > count) return why;
  return { index, count };
}

/** Whether tile `planIndex` of the plan is the shard's: every N-th tile, which spreads each pass's cost. */
export const isShardTile = (planIndex: number, shard: Shard) => planIndex % shard.count === shard.index - 1;

/** The samples per pixel [first, end) shard `shard` of a path traced render of `spp` traces: the N shares are as even as whole samples allow. */
export function shardSamples(shard: Shard, spp: number): [number, number] {
  return [Math.floor(((shard.index - 1) * spp) / shard.count), Math.floor((shard.index * spp) / shard.count)];
}

/** Traces the shard's tiles of `packed` (a path traced scene's: its share of the samples) and returns its part file's bytes. */
export async function renderShard(pool: TilePool, packed: PackedScene, shard: Shard, options: Pick<TraceOptions, 'onProgress' | 'onWorkerError'> = {}) {
  if (isPathTraced(packed)) return renderSampleShard(pool, packed, shard, options);
  const plan = planScene(packed);
  const indexOf = new Map<Tile, number>(plan.map((tile, i) => [tile, i]));
  const mine = plan.filter((_, i) => isShardTile(i, shard));
  const tiles: PartTile[] = [];
  const stats = await traceOnPool(pool, packed, {
    ...options,
    tiles: mine,
    // The pool hands back the very tile objects it was given.
    onTile: (tile, samples) => tiles.push({ index: indexOf.get(tile)!, samples }),
  });
  tiles.sort((a, b) => a.index - b.index);
  const bytes = writePart({ header: { ...frameHeader(packed, shard), kind: PartKind.Tiles, planTiles: plan.length, sampleRange: [0, 0] }, tiles });
  return { bytes, tiles: mine.length, planTiles: plan.length, stats, sampleRange: null };
}

/** The header fields of a part of `packed`'s frame, whatever its kind. */
function frameHeader(packed: PackedScene, shard: Shard) {
  const buffer = sampleBufferSize(packed);
  const shown = imageSize(packed);
  return {
    index: shard.index,
    count: shard.count,
    sceneDigest: sceneDigest(packed),
    rendererDigest: rendererDigest(),
    width: shown.width,
    height: shown.height,
    bufferWidth: buffer.width,
    bufferHeight: buffer.height,
    supersample: supersampling(packed),
    refines: refinesEdges(packed),
  };
}

/** A path traced shard: its share of every pixel's samples, accumulated over the whole frame into a part of sums. */
async function renderSampleShard(pool: TilePool, packed: PackedScene, shard: Shard, options: Pick<TraceOptions, 'onProgress' | 'onWorkerError'>) {
  const { width, height } = sampleBufferSize(packed);
  const range = shardSamples(shard, samplesPerPixel(packed));
  const mine = planAccumulation(width, height, range[0], range[1]);
  const accumulator = new PathAccumulator(width, height, exposureScale(packed));
  const stats = await traceOnPool(pool, packed, { ...options, tiles: mine, onPathTile: (tile, sums) => accumulator.add(tile, sums) });
  const bytes = writePart({
    header: { ...frameHeader(packed, shard), kind: PartKind.Samples, planTiles: 0, sampleRange: range },
    exposureScale: accumulator.exposureScale,
    sums: accumulator.sums,
  });
  return { bytes, tiles: mine.length, planTiles: mine.length, stats, sampleRange: range };
}

/** A part file as the merge is given it: a name for messages, and its bytes. */
export interface PartInput {
  readonly name: string;
  readonly bytes: Uint8Array;
}

/** The fields of a header every part of one frame shares, with how a mismatch is told. */
const FRAME_FIELDS: readonly { readonly differs: (a: PartHeader, b: PartHeader) => boolean; readonly say: (h: PartHeader) => string; readonly what: string }[] = [
  { what: 'another kind of part', differs: (a, b) => a.kind !== b.kind, say: (h) => (h.kind === PartKind.Tiles ? 'tiles' : 'sample ranges') },
  { what: 'another renderer version', differs: (a, b) => a.rendererDigest !== b.rendererDigest, say: (h) => `renderer ${h.rendererDigest.slice(0, 12)}` },
  { what: 'another scene', differs: (a, b) => a.sceneDigest !== b.sceneDigest, say: (h) => `${h.width}×${h.height}, scene ${h.sceneDigest.slice(0, 12)}` },
  {
    what: 'another size',
    differs: (a, b) => a.width !== b.width || a.height !== b.height || a.bufferWidth !== b.bufferWidth || a.bufferHeight !== b.bufferHeight || a.supersample !== b.supersample,
    say: (h) => `${h.width}×${h.height} (traced at ${h.bufferWidth}×${h.bufferHeight})`,
  },
  { what: 'another plan', differs: (a, b) => a.refines !== b.refines || a.planTiles !== b.planTiles, say: (h) => `${h.planTiles} tiles${h.refines ? ', refined' : ''}` },
  { what: 'another shard count', differs: (a, b) => a.count !== b.count, say: (h) => `cut into ${h.count}` },
];

/**
 * Assembles parts into the frame's image, or says which part is wrong and how: unreadable, of
 * another frame (scene, size, renderer, shard count), repeated, missing, or with tiles that do
 * not fit. Parts may come in any order.
 */
export function mergeParts(inputs: readonly PartInput[]): { readonly image: RgbaImage; readonly shards: number } | { readonly error: string } {
  if (inputs.length === 0) return { error: 'no parts given' };
  const parts: { name: string; part: Part }[] = [];
  for (const input of inputs) {
    const part = readPart(input.bytes);
    if ('error' in part) return { error: `${input.name}: ${part.error}` };
    parts.push({ name: input.name, part });
  }
  // The frame is the one most parts are of (the first such part stands for it), so that a stale
  // part is the one named even when it comes first.
  const frameKey = (h: PartHeader) => FRAME_FIELDS.map((field) => field.say(h)).join('|');
  const counts = new Map<string, number>();
  for (const { part } of parts) counts.set(frameKey(part.header), (counts.get(frameKey(part.header)) ?? 0) + 1);
  const most = Math.max(...counts.values());
  const first = parts.find(({ part }) => counts.get(frameKey(part.header)) === most)!;
  for (const { name, part } of parts) {
    for (const field of FRAME_FIELDS) {
      if (field.differs(part.header, first.part.header)) {
        return { error: `${name}: ${field.what} (${field.say(part.header)}) than ${first.name} (${field.say(first.part.header)}); the parts of one render come from one scene and one build` };
      }
    }
  }
  const header = first.part.header;
  const byShard = new Map<number, string>();
  for (const { name, part } of parts) {
    const other = byShard.get(part.header.index);
    if (other === name) return { error: `${name}: given twice` };
    if (other !== undefined) return { error: `${name}: shard ${part.header.index}/${header.count} again (${other} is that shard too)` };
    byShard.set(part.header.index, name);
  }
  const missing: number[] = [];
  for (let index = 1; index <= header.count; index++) if (!byShard.has(index)) missing.push(index);
  if (missing.length > 0) {
    const listed = missing.length > 10 ? `${missing.slice(0, 10).join(', ')} and ${missing.length - 10} more` : missing.join(', ');
    return { error: `shard${missing.length === 1 ? '' : 's'} ${listed} of ${header.count} missing: the ${parts.length} parts given are shard${parts.length === 1 ? '' : 's'} ${[...byShard.keys()].sort((a, b) => a - b).join(', ')}` };
  }
  if (header.kind === PartKind.Samples) return mergeSampleParts(parts as { name: string; part: Extract<Part, { sums: unknown }> }[]);
  const plan = planTiles(header.bufferWidth, header.bufferHeight, header.refines);
  if (plan.length !== header.planTiles) return { error: `${first.name}: its frame has ${header.planTiles} tiles, but this rt-render cuts it into ${plan.length}` };
  const samplesOf: (Uint8Array | undefined)[] = new Array(plan.length);
  for (const { name, part } of parts) {
    const shard = { index: part.header.index, count: header.count };
    for (const tile of (part as Extract<Part, { tiles: unknown }>).tiles) {
      if (tile.index >= plan.length || !isShardTile(tile.index, shard)) return { error: `${name}: tile ${tile.index} is not one of shard ${shard.index}/${shard.count}'s` };
      if (samplesOf[tile.index]) return { error: `${name}: tile ${tile.index} is in the part twice` };
      const expected = sampleCount(plan[tile.index]) * SAMPLE_BYTES;
      if (tile.samples.length !== expected) return { error: `${name}: tile ${tile.index} has ${tile.samples.length} bytes of samples, not ${expected}` };
      samplesOf[tile.index] = tile.samples;
    }
  }
  for (let index = 0; index < plan.length; index++) {
    if (!samplesOf[index]) return { error: `${byShard.get((index % header.count) + 1)}: tile ${index} of its shard is missing` };
  }
  // In plan order, as the whole render paints them.
  const samples = new SampleImage(header.bufferWidth, header.bufferHeight);
  plan.forEach((tile, i) => samples.paintTile(tile, samplesOf[i]!));
  return { image: resolveImage(samples, header.supersample, header.width, header.height), shards: header.count };
}

/**
 * Adds up the parts of a path traced frame (all of one frame, each shard once): their sample
 * ranges must follow one another from sample 0, as `shardSamples` cuts them.
 */
function mergeSampleParts(parts: readonly { name: string; part: Extract<Part, { sums: unknown }> }[]): { readonly image: RgbaImage; readonly shards: number } | { readonly error: string } {
  const inOrder = [...parts].sort((a, b) => a.part.header.index - b.part.header.index);
  const { header } = inOrder[0].part;
  const accumulator = new PathAccumulator(header.bufferWidth, header.bufferHeight, inOrder[0].part.exposureScale);
  let next = 0;
  for (const { name, part } of inOrder) {
    const [first, end] = part.header.sampleRange;
    if (first !== next) return { error: `${name}: shard ${part.header.index}/${header.count} holds samples ${first} to ${end}, but the shards before it end at sample ${next}` };
    if (part.exposureScale !== accumulator.exposureScale) return { error: `${name}: another exposure (${part.exposureScale}) than ${inOrder[0].name} (${accumulator.exposureScale})` };
    accumulator.addFrame(part.sums, end - first);
    next = end;
  }
  const samples = new SampleImage(header.bufferWidth, header.bufferHeight);
  accumulator.writeImage(samples.samples);
  return { image: resolveImage(samples, header.supersample, header.width, header.height), shards: header.count };
}
