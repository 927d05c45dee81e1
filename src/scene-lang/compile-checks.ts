/**
 * The compiler's checks of meaning that change nothing in the scene: the limits of `highdef` and
 * `sampling`, and warnings where a key has no effect or the tracer would leave something out.
 */

import type { SceneAst } from './ast.ts';
import type { DiagnosticSink } from './diagnostics.ts';
import { MAX_RANDOM_RAYS, MAX_SAMPLING_GRID, MAX_TREE_RAYS, type IntegratorName, type SamplingStrategy } from './keys.ts';
import { bufferSize, samplingGridSide, type SceneItems } from './scene-graph.ts';
import type { BlockReader } from './block-reader.ts';
import { Mentions, PORTAL } from './item-keys.ts';
import type { ItemTemplates } from './item-templates.ts';

/** The side of the square of samples one render may trace at most (`MAX_TRACED_SAMPLES`). */
export const MAX_TRACED_SAMPLES_SIDE = 8192;

/** The most samples one render may trace (8192² — about 200 MB of 8-bit RGB samples). */
export const MAX_TRACED_SAMPLES = MAX_TRACED_SAMPLES_SIDE * MAX_TRACED_SAMPLES_SIDE;

/** The limit as messages name it: `67108864 (8192×8192)`. */
export const TRACED_SAMPLES_LIMIT_TEXT = `${MAX_TRACED_SAMPLES} (${MAX_TRACED_SAMPLES_SIDE}×${MAX_TRACED_SAMPLES_SIDE})`;

/**
 * Warns where `refract_index` cannot bend anything: on an opaque item (opacity 100 and no
 * texture, whose texels might let light through) and on a portal, whose rays go out of its partner.
 * Each template once, where it is first drawn.
 */
export function warnOfIdleRefraction(
  items: SceneItems,
  templates: ItemTemplates,
  templateOfRow: Int32Array,
  readerOf: (template: number) => BlockReader,
  sink: DiagnosticSink,
): void {
  if (!(templates.mentioned & Mentions.RefractIndex)) return;
  const seen = new Uint8Array(templates.count);
  for (let row = 0; row < items.count; row++) {
    const t = templateOfRow[row];
    if (!(templates.mentions[t] & Mentions.RefractIndex) || seen[t]) continue;
    seen[t] = 1;
    const why =
      items.shape[row] === PORTAL
        ? 'a portal: rays through it go out of its partner, unbent'
        : items.opacity[row] >= 1 && items.texture[row] < 0
          ? 'an opaque item (opacity 100): no light goes through it to bend; give it an opacity below 100'
          : null;
    if (why === null) continue;
    const entry = readerOf(t).entry('refract_index')!;
    sink.warning(entry.span.from, entry.span.to, `refract_index has no effect on ${why}`);
  }
}

/**
 * A ray that meets an item that both reflects and lets light through (partly opaque, textured,
 * or a portal) splits in two, so with such items a camera ray's tree may double at every bounce.
 * Past `MAX_TREE_RAYS` the tracer stops splitting; say so where the depth allows it.
 */
export function warnOfDeepRayTrees(global: BlockReader, ast: SceneAst, items: SceneItems, sink: DiagnosticSink): void {
  const bounces = global.number('max_reflect');
  // A tree split at every one of its levels holds 2^(bounces + 1) − 2 secondary rays.
  if (2 ** (bounces + 1) - 2 <= MAX_TREE_RAYS) return;
  let splitting = 0;
  // A refracting item splits what it lets through into a bent ray and a Fresnel reflection.
  const splits = (i: number) =>
    (items.reflect[i] > 0 || items.refractIndex[i] > 0) && (items.opacity[i] < 1 || items.texture[i] >= 0 || items.shape[i] === PORTAL);
  while (splitting < items.count && !splits(splitting)) splitting++;
  if (splitting === items.count) return;
  const itemSpan = ast.blocks[items.sourceBlock[splitting]].nameSpan;
  const at = global.entry('max_reflect')?.span ?? itemSpan;
  sink.warning(
    at.from,
    at.to,
    `with max_reflect ${bounces}, rays that meet items which both reflect and let light through (the item at line ${sink.lineOf(itemSpan.from)}) ` +
      `can split into up to 2^${bounces} rays per pixel; the tracer stops each pixel's tree at ${MAX_TREE_RAYS} rays, so the deepest reflections there are left out`,
  );
}

/** Checks `highdef` (u and n) and the size of the traced image it makes. */
export function checkHighdef(
  global: BlockReader,
  supersample: number,
  randomRays: number,
  sampling: SamplingStrategy,
  integrator: IntegratorName,
  width: number,
  height: number,
  sink: DiagnosticSink,
): void {
  const entry = global.entry('highdef');
  const span = entry?.span ?? { from: 0, to: 0 };
  const at = (i: number) => entry?.valueSpans[i] ?? span;
  if (!(supersample > 0)) {
    sink.error(at(0).from, at(0).to, `highdef u must be greater than 0, got ${supersample}`);
    return;
  }
  // Pixels and samples must line up exactly: u is a whole number, or 1/u is.
  const whole = supersample >= 1 ? supersample : 1 / supersample;
  if (Math.abs(whole - Math.round(whole)) > 1e-9) {
    sink.error(
      at(0).from,
      at(0).to,
      supersample >= 1
        ? `highdef u above 1 must be a whole number (2, 3, …) so samples fill pixels evenly, got ${supersample}`
        : `highdef u below 1 must be 1/k (0.5, 0.25, …) so each sample fills whole pixels, got ${supersample}`,
    );
    return;
  }
  if (!Number.isInteger(randomRays) || randomRays < 0 || randomRays > MAX_RANDOM_RAYS) {
    sink.error(at(1).from, at(1).to, `highdef n (random rays per sample) must be a whole number from 0 to ${MAX_RANDOM_RAYS}, got ${randomRays}`);
  }
  const buffer = bufferSize({ width, height, supersample, sampling, integrator });
  if (buffer.width * buffer.height > MAX_TRACED_SAMPLES) {
    sink.error(
      at(0).from,
      at(0).to,
      `the image is traced at ${buffer.width}×${buffer.height} samples (width·u × height·u), more than the limit of ${TRACED_SAMPLES_LIMIT_TEXT}`,
    );
  }
}

/**
 * Checks what `sampling` makes of `highdef` (u and n are valid numbers by now, or already
 * reported): k×k rays per pixel are capped, n and u are said to have no effect where they have
 * none, and so is a threshold without adaptive sampling.
 */
export function checkSampling(global: BlockReader, supersample: number, randomRays: number, sampling: SamplingStrategy, sink: DiagnosticSink): void {
  const samplingEntry = global.entry('sampling');
  const highdef = global.entry('highdef');
  const threshold = global.entry('sampling_threshold');
  if (threshold && sampling !== 'adaptive') {
    sink.warning(threshold.span.from, threshold.span.to, `sampling_threshold has no effect with sampling ${sampling}: only sampling adaptive refines pixels`);
  }
  if (sampling === 'corner' || !(supersample > 0)) return;
  const k = samplingGridSide(supersample);
  if (highdef && randomRays > 0) {
    const at = highdef.valueSpans[1];
    sink.warning(at.from, at.to, `highdef n (random rays per sample) has no effect with sampling ${sampling}: it applies to sampling corner only`);
  }
  if (sampling !== 'middle' && k > MAX_SAMPLING_GRID) {
    const at = highdef!.valueSpans[0];
    sink.error(
      at.from,
      at.to,
      `with sampling ${sampling}, highdef u is k for k×k rays per pixel and may be at most ${MAX_SAMPLING_GRID} (${MAX_SAMPLING_GRID ** 2} rays), got ${supersample}`,
    );
  }
  if (sampling === 'middle' && highdef && supersample > 1) {
    const at = highdef.valueSpans[0];
    sink.warning(at.from, at.to, `highdef u above 1 has no effect with sampling middle: it traces one ray through each pixel's centre`);
  }
  if (sampling === 'adaptive' && k < 2 && samplingEntry) {
    sink.warning(
      samplingEntry.valueSpans[0].from,
      samplingEntry.valueSpans[0].to,
      `sampling adaptive refines pixels with k×k jittered rays for highdef k; with highdef ${supersample} nothing is refined (give highdef 2 or more)`,
    );
  }
}
