/**
 * The path integrator against a reference renderer: the Cornell box (`scenes/cornell-box.rt`)
 * rendered by the project at 256 samples per pixel must agree with Mitsuba 3's converged image of
 * the same scene (`tests/data/reference/`, made as its README says) within 2% on the mean of
 * every 32×32 block, per channel, wherever the reference's block mean is above 0.05 (linear).
 *
 * The reference goes through the project's own display step first (× 2^exposure, clamped to
 * [0, 1], sRGB-encoded and rounded to 8 bits, by `PathAccumulator`), and both are decoded from
 * those bytes to linear: the comparison is of like with like, so neither the clamp of the
 * emitting panel's pixels nor the 8-bit rounding of dark ones counts as a disagreement.
 */

import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { loadSceneFile } from '../../src/node/load-scene.ts';
import { renderWithWorkers } from '../../src/node/render-file.ts';
import { srgbToLinear } from '../../src/tracer/colour-space.ts';
import { exposureScale, PathAccumulator, setSamplesPerPixel } from '../../src/tracer/index.ts';
import { LUMINANCE_BLUE, LUMINANCE_GREEN, LUMINANCE_RED, PATH_SUM_FIELDS, PathSumField } from '../../src/tracer/layout.ts';
import { mitsubaScene } from '../../scripts/reference/mitsuba-scene.ts';
import { compareBlocks } from '../support/block-agreement.ts';
import { readPfm, type LinearImage } from '../support/pfm.ts';
import { REPO_ROOT } from '../support/shared.ts';

const SCENE = join(REPO_ROOT, 'scenes/cornell-box.rt');
const REFERENCE_DIR = join(REPO_ROOT, 'tests/data/reference');
const SAMPLES_PER_PIXEL = 256;
const WORKERS = 2;
const BLOCK_SIDE = 32;
/** Linear block means at or below this are not compared: a relative error there says little. */
const DARKEST_BLOCK = 0.05;
const TOLERANCE = 0.02;
/** 256 × 65 536 samples take about a minute and a half on two quiet cores; a loaded machine, several times that. */
const RENDER_TIMEOUT_MS = 600_000;

/** Display bytes (`stride` per pixel, R, G, B first) → linear RGB, undoing the exposure. */
function linearOfBytes(width: number, height: number, bytes: Uint8Array, stride: number, exposure: number): LinearImage {
  const out = new Float32Array(width * height * 3);
  for (let pixel = 0; pixel < width * height; pixel++) {
    for (let c = 0; c < 3; c++) out[pixel * 3 + c] = srgbToLinear(bytes[pixel * stride + c] / 255) / exposure;
  }
  return { width, height, rgb: out };
}

/** The reference as the project would show it: exposed as the kernel exposes samples, then through `PathAccumulator`'s display step (one sample per pixel). */
function displayedReference(reference: LinearImage, exposure: number): Uint8Array {
  const accumulator = new PathAccumulator(reference.width, reference.height, exposure);
  const sums = new Float64Array(reference.width * reference.height * PATH_SUM_FIELDS);
  for (let pixel = 0; pixel < reference.width * reference.height; pixel++) {
    const [r, g, b] = [reference.rgb[pixel * 3] * exposure, reference.rgb[pixel * 3 + 1] * exposure, reference.rgb[pixel * 3 + 2] * exposure];
    const at = pixel * PATH_SUM_FIELDS;
    sums[at + PathSumField.Red] = r;
    sums[at + PathSumField.Green] = g;
    sums[at + PathSumField.Blue] = b;
    sums[at + PathSumField.LuminanceSquared] = (LUMINANCE_RED * r + LUMINANCE_GREEN * g + LUMINANCE_BLUE * b) ** 2;
  }
  accumulator.addFrame(sums, 1);
  const bytes = new Uint8Array(reference.width * reference.height * 3);
  accumulator.writeImage(bytes);
  return bytes;
}

describe('the Cornell box against Mitsuba 3', () => {
  it('is the scene the committed Mitsuba scene was converted from (else convert and render the reference again, as its README says)', async () => {
    const loaded = await loadSceneFile(SCENE);
    expect(loaded.diagnostics).toEqual([]);
    const converted = mitsubaScene(loaded.scene!, loaded.packed!, loaded.source, {}, 'cornell-box');
    expect(converted.xml).toBe(readFileSync(join(REFERENCE_DIR, 'cornell-box.xml'), 'utf8'));
  });

  it(`agrees at ${SAMPLES_PER_PIXEL} spp within ${TOLERANCE * 100}% on every ${BLOCK_SIDE}×${BLOCK_SIDE} block brighter than ${DARKEST_BLOCK}, per channel`, async () => {
    const loaded = await loadSceneFile(SCENE);
    const packed = loaded.packed!;
    setSamplesPerPixel(packed, SAMPLES_PER_PIXEL);
    const exposure = exposureScale(packed);
    const rendered = (await renderWithWorkers(packed, WORKERS)).image;
    const reference = readPfm(readFileSync(join(REFERENCE_DIR, 'cornell-box.pfm')));
    const shown = linearOfBytes(rendered.width, rendered.height, rendered.data, 4, exposure);
    const expected = linearOfBytes(reference.width, reference.height, displayedReference(reference, exposure), 3, exposure);
    const agreement = compareBlocks(shown, expected, BLOCK_SIDE, DARKEST_BLOCK, TOLERANCE);
    // At least half of the 64 blocks' 192 channels are bright enough: a comparison of a handful would prove little.
    expect(agreement.compared).toBeGreaterThanOrEqual(96);
    const report = agreement.disagreements
      .slice(0, 12)
      .map((d) => `block (${d.x}, ${d.y}) ${d.channel}: ${d.rendered.toFixed(4)} against ${d.reference.toFixed(4)} (${(d.relative * 100).toFixed(2)}%)`);
    expect(
      report,
      `${agreement.disagreements.length} of ${agreement.compared} block channels off by more than ${TOLERANCE * 100}% ` +
        `(worst ${(agreement.worst * 100).toFixed(2)}%, mean signed ${(agreement.meanRelative * 100).toFixed(2)}%)`,
    ).toEqual([]);
  }, RENDER_TIMEOUT_MS);
});

describe('the block comparison', () => {
  const reference = readPfm(readFileSync(join(REFERENCE_DIR, 'cornell-box.pfm')));
  const scaled = (factor: number): LinearImage => ({ ...reference, rgb: reference.rgb.map((v) => v * factor) });

  it('accepts the reference against itself, and within the tolerance', () => {
    expect(compareBlocks(reference, reference, BLOCK_SIDE, DARKEST_BLOCK, TOLERANCE).disagreements).toEqual([]);
    expect(compareBlocks(scaled(1.019), reference, BLOCK_SIDE, DARKEST_BLOCK, TOLERANCE).disagreements).toEqual([]);
  });

  it('finds every compared block of an image 3% too bright or too dark', () => {
    for (const factor of [1.03, 0.97]) {
      const agreement = compareBlocks(scaled(factor), reference, BLOCK_SIDE, DARKEST_BLOCK, TOLERANCE);
      expect(agreement.compared).toBeGreaterThanOrEqual(96);
      expect(agreement.disagreements.length).toBe(agreement.compared);
    }
  });
});
