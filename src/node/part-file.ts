/**
 * Part files: one shard's share of a render (`rt-render SCENE --shard I/N -o part.bin`), which
 * `rt-render merge` assembles. A small versioned binary format of our own, defined only here:
 *
 *   offset  bytes  field (integers little-endian)
 *        0      8  magic "RTPART\r\n" (a text transfer that rewrites line ends breaks it visibly)
 *        8      4  format version (PART_FORMAT_VERSION)
 *       12      4  kind: 1 tiles (a share of the frame's tiles), 2 samples (a range of samples per pixel)
 *       16      4  shard index, from 1
 *       20      4  shard count
 *       24     32  scene digest: SHA-256 of the packed scene's bytes (textures and meshes included)
 *       56     32  renderer digest (`rendererDigest`): parts of two builds that may trace differently do not mix
 *       88      4  width, 4 height: the shown image, in pixels
 *       96      4  buffer width, 4 buffer height: the traced buffer, in samples
 *      104      8  supersampling (float64, `supersampling`: buffer samples per pixel along an axis)
 *      112      4  flags: bit 0, the plan ends with the adaptive refine pass
 *      116      4  kind 1: tiles in the whole plan; kind 2: first sample of the range
 *      120      4  kind 1: 0; kind 2: end of the range (exclusive)
 *      124      4  payload length in bytes
 *      128      …  payload
 *      end     32  SHA-256 of every byte before it (a truncated or damaged part is refused)
 *
 * Kind 1's payload is, per tile of the shard, its index in the plan (u32), the length of its
 * samples (u32) and the samples (3 bytes each, `forEachSample` order): exactly what the workers return, so a merge paints them as
 * the whole render does. Kind 2's, a path traced render's share of the samples per pixel, is the
 * scene's exposure scale (float64, 2^`exposure`) and then, per buffer pixel (the image's), the
 * `PATH_SUM_FIELDS` sums over the range's samples (`PathSumField`, float64 each): exact, so the
 * parts of one frame add up to the whole render's sums (`PathAccumulator.addFrame`).
 */

import { createHash } from 'node:crypto';
import { PASS_SIZES, PLAN_VERSION, RESOLVE_VERSION, TILE_SAMPLES } from '../tracer/index.ts';
import { PATH_SUM_FIELDS, REFINE_TILE_SIDE } from '../tracer/layout.ts';
import { KERNEL_WASM_SIMD } from '../tracer/kernel/generated/kernel-wasm.ts';

/** The first bytes of every part file. */
export const PART_MAGIC = 'RTPART\r\n';
/** Bumped whenever the layout above changes; a reader refuses any other version. */
export const PART_FORMAT_VERSION = 2;
/** The kinds of share a part may hold. */
export const PartKind = { Tiles: 1, Samples: 2 } as const;
export type PartKind = (typeof PartKind)[keyof typeof PartKind];

const HEADER_BYTES = 128;
const DIGEST_BYTES = 32;
const FLAG_REFINES = 1;
/** A tile's index in the plan and the length of its samples, before them (two u32). */
const TILE_ENTRY_BYTES = 8;
/** Bytes per buffer pixel of a sample range: `PATH_SUM_FIELDS` float64 sums. */
const SUM_BYTES = PATH_SUM_FIELDS * 8;
/** Before them, the exposure scale (float64). */
const EXPOSURE_BYTES = 8;

/** What a part says about the frame and its place in it. */
export interface PartHeader {
  readonly kind: PartKind;
  /** From 1 to `count`. */
  readonly index: number;
  readonly count: number;
  /** Hex SHA-256 digests of the packed scene and of the renderer. */
  readonly sceneDigest: string;
  readonly rendererDigest: string;
  readonly width: number;
  readonly height: number;
  readonly bufferWidth: number;
  readonly bufferHeight: number;
  readonly supersample: number;
  readonly refines: boolean;
  /** Kind 1: the tiles of the whole plan. Kind 2: the range [first, end) of samples per pixel. */
  readonly planTiles: number;
  readonly sampleRange: readonly [number, number];
}

/** A tile of a kind-1 part: its index in the frame's plan and its samples. */
export interface PartTile {
  readonly index: number;
  readonly samples: Uint8Array;
}

/** A part: its header and its share, tiles or sums by its kind. */
export type Part =
  | { readonly header: PartHeader & { readonly kind: typeof PartKind.Tiles }; readonly tiles: readonly PartTile[] }
  | { readonly header: PartHeader & { readonly kind: typeof PartKind.Samples }; readonly exposureScale: number; readonly sums: Float64Array };

const sha256 = (...chunks: Uint8Array[]) => {
  const hash = createHash('sha256');
  for (const chunk of chunks) hash.update(chunk);
  return hash.digest();
};

/** The SHA-256 of a packed scene's bytes (hex). */
export function sceneDigest(packed: { readonly buffer: ArrayBufferLike; readonly byteOffset: number; readonly byteLength: number }): string {
  return sha256(new Uint8Array(packed.buffer, packed.byteOffset, packed.byteLength)).toString('hex');
}

/**
 * What decides a frame's tiles and their bytes, besides the kernel: the plan's constants, and the
 * versions of the plan (`planTiles`, `forEachSample`) and of painting and resolving
 * (`SampleImage`, `resolvePixels`), which `tests/unit/renderer-digest.test.ts` pins to their output.
 */
export function rendererFacts(): string {
  return JSON.stringify({ PASS_SIZES, TILE_SAMPLES, REFINE_TILE_SIDE, PLAN_VERSION, RESOLVE_VERSION });
}

/**
 * What decides how this build traces, cuts, paints and resolves a frame: its kernel and
 * `rendererFacts`. Two builds with the same digest give the same tiles and the same image from
 * them. The SIMD build stands for the kernel's one source (every machine makes it, whichever
 * engine it runs; the three engines give the same bytes), so parts traced by different engines
 * of one build merge.
 */
export function rendererDigest(): string {
  return sha256(...[KERNEL_WASM_SIMD, rendererFacts()].map((text) => new TextEncoder().encode(text))).toString('hex');
}

/** The bytes of a part file. */
export function writePart(part: Part): Uint8Array {
  const { header } = part;
  let payload: Uint8Array;
  if (part.header.kind === PartKind.Tiles) {
    const tiles = (part as Extract<Part, { tiles: unknown }>).tiles;
    const length = tiles.reduce((sum, tile) => sum + TILE_ENTRY_BYTES + tile.samples.length, 0);
    payload = new Uint8Array(length);
    const view = new DataView(payload.buffer);
    let offset = 0;
    for (const tile of tiles) {
      view.setUint32(offset, tile.index, true);
      view.setUint32(offset + 4, tile.samples.length, true);
      payload.set(tile.samples, offset + TILE_ENTRY_BYTES);
      offset += TILE_ENTRY_BYTES + tile.samples.length;
    }
  } else {
    const { sums, exposureScale } = part as Extract<Part, { sums: unknown }>;
    payload = new Uint8Array(EXPOSURE_BYTES + sums.length * 8);
    const view = new DataView(payload.buffer);
    view.setFloat64(0, exposureScale, true);
    sums.forEach((sum, i) => view.setFloat64(EXPOSURE_BYTES + i * 8, sum, true));
  }
  const bytes = new Uint8Array(HEADER_BYTES + payload.length + DIGEST_BYTES);
  const view = new DataView(bytes.buffer);
  bytes.set(new TextEncoder().encode(PART_MAGIC), 0);
  view.setUint32(8, PART_FORMAT_VERSION, true);
  view.setUint32(12, header.kind, true);
  view.setUint32(16, header.index, true);
  view.setUint32(20, header.count, true);
  bytes.set(Buffer.from(header.sceneDigest, 'hex'), 24);
  bytes.set(Buffer.from(header.rendererDigest, 'hex'), 56);
  view.setUint32(88, header.width, true);
  view.setUint32(92, header.height, true);
  view.setUint32(96, header.bufferWidth, true);
  view.setUint32(100, header.bufferHeight, true);
  view.setFloat64(104, header.supersample, true);
  view.setUint32(112, header.refines ? FLAG_REFINES : 0, true);
  const isTiles = header.kind === PartKind.Tiles;
  view.setUint32(116, isTiles ? header.planTiles : header.sampleRange[0], true);
  view.setUint32(120, isTiles ? 0 : header.sampleRange[1], true);
  view.setUint32(124, payload.length, true);
  bytes.set(payload, HEADER_BYTES);
  bytes.set(sha256(bytes.subarray(0, HEADER_BYTES + payload.length)), HEADER_BYTES + payload.length);
  return bytes;
}

/** Reads a part file's bytes: the part, or why they are not one. */
export function readPart(bytes: Uint8Array): Part | { readonly error: string } {
  const magic = new TextEncoder().encode(PART_MAGIC);
  if (bytes.length < magic.length || magic.some((byte, i) => bytes[i] !== byte)) return { error: 'not a part file (it does not start with the part magic RTPART)' };
  if (bytes.length < HEADER_BYTES + DIGEST_BYTES) return { error: `a part file has at least ${HEADER_BYTES + DIGEST_BYTES} bytes, this one ${bytes.length}: it is cut short` };
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const version = view.getUint32(8, true);
  if (version !== PART_FORMAT_VERSION) return { error: `part format version ${version}, but this rt-render reads version ${PART_FORMAT_VERSION}` };
  const payloadLength = view.getUint32(124, true);
  if (bytes.length !== HEADER_BYTES + payloadLength + DIGEST_BYTES) {
    return { error: `the header promises ${HEADER_BYTES + payloadLength + DIGEST_BYTES} bytes, the file has ${bytes.length}: it is cut short or has bytes after its end` };
  }
  const end = HEADER_BYTES + payloadLength;
  if (!sha256(bytes.subarray(0, end)).equals(bytes.subarray(end))) return { error: 'its checksum does not match: the file is damaged' };
  const kind = view.getUint32(12, true);
  if (kind !== PartKind.Tiles && kind !== PartKind.Samples) return { error: `unknown kind of part ${kind}` };
  const hex = (offset: number) => Buffer.from(bytes.subarray(offset, offset + DIGEST_BYTES)).toString('hex');
  const header: PartHeader = {
    kind,
    index: view.getUint32(16, true),
    count: view.getUint32(20, true),
    sceneDigest: hex(24),
    rendererDigest: hex(56),
    width: view.getUint32(88, true),
    height: view.getUint32(92, true),
    bufferWidth: view.getUint32(96, true),
    bufferHeight: view.getUint32(100, true),
    supersample: view.getFloat64(104, true),
    refines: (view.getUint32(112, true) & FLAG_REFINES) !== 0,
    planTiles: kind === PartKind.Tiles ? view.getUint32(116, true) : 0,
    sampleRange: kind === PartKind.Samples ? [view.getUint32(116, true), view.getUint32(120, true)] : [0, 0],
  };
  if (header.count < 1 || header.index < 1 || header.index > header.count) return { error: `shard ${header.index}/${header.count} is not a shard` };
  const payload = bytes.subarray(HEADER_BYTES, end);
  if (kind === PartKind.Samples) {
    if (payload.length !== EXPOSURE_BYTES + header.bufferWidth * header.bufferHeight * SUM_BYTES) return { error: 'its sums do not fill its buffer' };
    if (!(header.sampleRange[0] <= header.sampleRange[1])) return { error: `its samples [${header.sampleRange[0]}, ${header.sampleRange[1]}) are no range` };
    const sums = new Float64Array(header.bufferWidth * header.bufferHeight * PATH_SUM_FIELDS);
    const sumView = new DataView(payload.buffer, payload.byteOffset, payload.byteLength);
    const exposureScale = sumView.getFloat64(0, true);
    for (let i = 0; i < sums.length; i++) sums[i] = sumView.getFloat64(EXPOSURE_BYTES + i * 8, true);
    return { header: header as PartHeader & { kind: typeof PartKind.Samples }, exposureScale, sums };
  }
  const tiles = readTiles(payload);
  if ('error' in tiles) return tiles;
  return { header: header as PartHeader & { kind: typeof PartKind.Tiles }, tiles };
}

/** A kind-1 payload's tiles: (index, length, samples) after one another. */
function readTiles(payload: Uint8Array): PartTile[] | { readonly error: string } {
  const view = new DataView(payload.buffer, payload.byteOffset, payload.byteLength);
  const tiles: PartTile[] = [];
  for (let offset = 0; offset < payload.length; ) {
    if (offset + TILE_ENTRY_BYTES > payload.length) return { error: 'its tiles end in the middle of a tile' };
    const index = view.getUint32(offset, true);
    const length = view.getUint32(offset + 4, true);
    if (offset + TILE_ENTRY_BYTES + length > payload.length) return { error: `tile ${index} is cut short` };
    tiles.push({ index, samples: payload.subarray(offset + TILE_ENTRY_BYTES, offset + TILE_ENTRY_BYTES + length) });
    offset += TILE_ENTRY_BYTES + length;
  }
  return tiles;
}

