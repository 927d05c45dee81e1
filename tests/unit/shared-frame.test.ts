/**
 * The shared frame the page's workers paint (`src/tracer/image/shared-frame.ts`): painted tile by
 * tile by `FramePainter`, in pass order or any other, it holds exactly the bytes the page's own
 * painting gave (`SampleImage.paintTile` per tile, `resolvePixels` of the whole image), after
 * every pass and at the end, for every kind of supersampling, the refine pass and path tracing,
 * and the item ids the page painted; and a render it was taken from paints nothing into it.
 */

import { describe, expect, it } from 'vitest';
import {
  PathAccumulator,
  PixelItemIds,
  SAMPLE_BYTES,
  SampleImage,
  createTileTracer,
  exposureScale,
  imageSize,
  isPathTile,
  isPathTraced,
  resolvePixels,
  sampleBufferSize,
  sampleCount,
  supersampling,
  type PackedScene,
  type Tile,
} from '../../src/tracer/index.ts';
import { PATH_SUM_FIELDS } from '../../src/tracer/layout.ts';
import { FramePainter, claimFrame, createFrameMemory, releaseFrame, resolvePathFrame, sharedItemIds, type SharedFrame } from '../../src/tracer/image/shared-frame.ts';
import { planScene } from '../../src/workers/tile-pool.ts';
import type { FromWorker } from '../../src/workers/protocol.ts';
import { createTraceWorker } from '../../src/workers/trace-worker-core.ts';
import { buildClean } from '../support/scenes.ts';
import { smallCornellBox } from '../support/small-cornell-box.ts';

/** Two spheres and a checkered plane at `width × height`, with `global` keys added. */
function scene(width: number, height: number, global = ''): string {
  return (
    `global {\n width ${width}\n height ${height}\n distscreen ${width}\n${global}}\n` +
    'eye {\n coords -300 0 60\n}\nlight {\n coords -100 150 300\n}\n' +
    'item {\n type sphere\n coords 0 -40 40\n radius 40\n color E04020\n reflect 40\n}\n' +
    'item {\n type sphere\n coords 60 70 30\n radius 30\n color 2060E0\n}\n' +
    'item {\n type plane\n coords 0 0 -1\n color FFFFFF\n color2 202020\n checkerboard 20\n}\n'
  );
}

/** Each scene's tiles and what the tracer gives for them (3 bytes per sample, or a path tile's sums), and their item ids (none past a path's sample 0). */
function traceAll(packed: PackedScene): { tile: Tile; result: Uint8Array | Float64Array; ids: Int32Array }[] {
  const tracer = createTileTracer(packed);
  return planScene(packed).map((tile) => {
    if (isPathTile(tile)) {
      const sums = new Float64Array(sampleCount(tile) * PATH_SUM_FIELDS);
      const ids = new Int32Array(tile.firstSample === 0 ? sampleCount(tile) : 0);
      tracer.tracePathTile(tile, tile.firstSample, tile.endSample, sums, tile.firstSample === 0 ? ids : undefined);
      return { tile, result: sums, ids };
    }
    const samples = new Uint8Array(sampleCount(tile) * SAMPLE_BYTES);
    const ids = new Int32Array(sampleCount(tile));
    tracer.traceTile(tile, samples, ids);
    return { tile, result: samples, ids };
  });
}

/** The page's own painting: each tile painted as it comes, the whole image resolved (RGBA). */
class PagePainting {
  readonly image: SampleImage;
  readonly itemIds: PixelItemIds;
  private readonly accumulator: PathAccumulator | null;
  private readonly width: number;
  private readonly height: number;

  constructor(private readonly packed: PackedScene) {
    const buffer = sampleBufferSize(packed);
    ({ width: this.width, height: this.height } = imageSize(packed));
    this.image = new SampleImage(buffer.width, buffer.height);
    this.itemIds = new PixelItemIds(this.width, this.height, supersampling(packed));
    this.accumulator = isPathTraced(packed) ? new PathAccumulator(buffer.width, buffer.height, exposureScale(packed)) : null;
  }

  paint(tile: Tile, result: Uint8Array | Float64Array, ids: Int32Array): void {
    if (ids.length > 0) this.itemIds.paintTile(tile, ids);
    if (result instanceof Float64Array) {
      if (!isPathTile(tile)) throw new Error('sums of a tile that is not a path tile');
      const means = new Uint8Array(sampleCount(tile) * SAMPLE_BYTES);
      this.accumulator!.add(tile, result, means);
      this.image.paintTile(tile, means);
    } else {
      this.image.paintTile(tile, result);
    }
  }

  /** The shown image now; with `final`, a path render's means of all samples first (as `ProgressiveCanvas.finish`). */
  pixels(final = false): Uint8Array {
    if (final && this.accumulator) this.accumulator.writeImage(this.image.samples);
    const out = new Uint8Array(this.width * this.height * 4);
    resolvePixels(this.image, supersampling(this.packed), this.width, this.height, out);
    return out;
  }
}

/** A claimed frame for `packed`, with shared item ids. */
function frameFor(packed: PackedScene): SharedFrame {
  const { width, height } = imageSize(packed);
  const buffer = sampleBufferSize(packed);
  const memory = createFrameMemory(width, height, supersampling(packed), buffer.width, buffer.height);
  return claimFrame(memory, isPathTraced(packed) ? exposureScale(packed) : null, sharedItemIds(width, height, supersampling(packed)).ids);
}

/** Shown bytes that differ between two RGBA images. */
function differing(a: Uint8Array, b: Uint8Array): number {
  expect(a.length).toBe(b.length);
  let count = 0;
  for (let i = 0; i < a.length; i++) if (a[i] !== b[i]) count++;
  return count;
}

/** A fixed shuffle (a linear congruential generator), so a failure repeats. */
function shuffled<T>(items: readonly T[]): T[] {
  const out = [...items];
  let seed = 12345;
  for (let i = out.length - 1; i > 0; i--) {
    seed = (seed * 1103515245 + 12345) % 2 ** 31;
    const j = seed % (i + 1);
    [out[i], out[j]] = [out[j], out[i]];
  }
  return out;
}

const CASES: Record<string, string> = {
  // Wider and taller than a 32-pass tile (512 samples), so tiles meet inside the image.
  'highdef 1': scene(700, 540),
  // 3 samples a pixel: a pixel straddles tiles (their sides are not multiples of 3).
  'highdef 3': scene(200, 180, ' highdef 3\n'),
  'highdef 0.5 (a sample fills 2×2 pixels)': scene(301, 203, ' highdef 0.5\n'),
  'highdef 2, sampling adaptive (the refine pass)': scene(160, 120, ' highdef 2\n sampling adaptive\n'),
  'integrator path': smallCornellBox(80, 6, 2),
};

describe('the shared frame', () => {
  it.each(Object.entries(CASES))('holds the page painting’s bytes after every pass and at the end, painted in pass order: %s', (_, text) => {
    const { packed } = buildClean(text);
    const traced = traceAll(packed);
    const page = new PagePainting(packed);
    const frame = frameFor(packed);
    const painter = new FramePainter(frame);
    for (const [index, { tile, result, ids }] of traced.entries()) {
      page.paint(tile, result, ids);
      expect(painter.paint(tile, result, ids)).toBe(true);
      const passEnds = index === traced.length - 1 || traced[index + 1].tile.pass !== tile.pass;
      if (passEnds) expect(differing(frame.pixels, page.pixels()), `after pass ${tile.pass}`).toBe(0);
    }
    if (frame.sums) resolvePathFrame(frame);
    const final = page.pixels(true);
    expect(differing(frame.pixels, final)).toBe(0);
    expect(Array.from(frame.itemIds!)).toEqual(Array.from(page.itemIds.ids));
    // A picture, not a blank: the comparison has something to tell apart.
    const colours = new Set<number>();
    for (let i = 0; i < final.length; i += 4) colours.add(final[i] | (final[i + 1] << 8) | (final[i + 2] << 16));
    expect(colours.size).toBeGreaterThan(50);
  });

  it.each(Object.entries(CASES))('ends on the same bytes painted in any order, as two workers deliver: %s', (_, text) => {
    const { packed } = buildClean(text);
    const traced = traceAll(packed);
    const page = new PagePainting(packed);
    for (const { tile, result, ids } of traced) page.paint(tile, result, ids);
    const frame = frameFor(packed);
    // Two painters on one frame, as two workers hold (each its own views of the memory).
    const painters = [new FramePainter(frame), new FramePainter(frame)];
    for (const [index, { tile, result, ids }] of shuffled(traced).entries()) painters[index % 2].paint(tile, result, ids);
    if (frame.sums) resolvePathFrame(frame);
    expect(differing(frame.pixels, page.pixels(true))).toBe(0);
    expect(Array.from(frame.itemIds!)).toEqual(Array.from(page.itemIds.ids));
  });

  it('paints nothing for a render it was taken from, and the next claim starts from nothing painted', () => {
    const { packed } = buildClean(CASES['highdef 1']);
    const traced = traceAll(packed);
    const frame = frameFor(packed);
    const stale = new FramePainter(frame);
    releaseFrame(frame);
    const before = frame.pixels.slice();
    expect(stale.paint(traced[0].tile, traced[0].result, traced[0].ids)).toBe(false);
    expect(differing(frame.pixels, before)).toBe(0);
    // The next render claims the same memory: the old render's painter still paints nothing.
    const next = claimFrame(frame, null);
    expect(next.token).not.toBe(frame.token);
    expect(stale.paint(traced[0].tile, traced[0].result, traced[0].ids)).toBe(false);
    expect(differing(frame.pixels, before)).toBe(0);
    const page = new PagePainting(packed);
    const painter = new FramePainter(next);
    for (const { tile, result, ids } of traced) {
      page.paint(tile, result, ids);
      painter.paint(tile, result, ids);
    }
    expect(differing(next.pixels, page.pixels())).toBe(0);
  });

  it('a worker given the frame paints its tiles there and answers with the ids but no samples', () => {
    const { packed } = buildClean(CASES['highdef 3']);
    const traced = traceAll(packed);
    const frame = frameFor(packed);
    const posted: FromWorker[] = [];
    const handle = createTraceWorker((message) => posted.push(message));
    handle({ type: 'scene', renderId: 1, packed, frame });
    for (const [jobId, { tile }] of traced.entries()) handle({ type: 'tile', renderId: 1, jobId, tile });
    const page = new PagePainting(packed);
    for (const { tile, result, ids } of traced) page.paint(tile, result, ids);
    expect(differing(frame.pixels, page.pixels())).toBe(0);
    expect(Array.from(frame.itemIds!)).toEqual(Array.from(page.itemIds.ids));
    expect(posted).toHaveLength(traced.length);
    for (const [jobId, message] of posted.entries()) {
      if (message.type !== 'tile-done') throw new Error(`job ${jobId}: ${message.type}`);
      expect([message.samples.length, message.ids.length]).toEqual([0, 0]);
      expect(message.report.msPaint).toBeGreaterThanOrEqual(0);
    }
    // The next render without a frame gets its samples in the messages again.
    handle({ type: 'scene', renderId: 2, packed: null });
    handle({ type: 'tile', renderId: 2, jobId: 0, tile: traced[0].tile });
    const last = posted.at(-1)!;
    expect(last.type === 'tile-done' && Array.from(last.samples)).toEqual(Array.from(traced[0].result));
    expect(last.type === 'tile-done' && Array.from(last.ids)).toEqual(Array.from(traced[0].ids));
  });
});
