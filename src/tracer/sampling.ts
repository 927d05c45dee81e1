/**
 * Where a sample's camera rays go (`global.sampling`, the layout's `SamplingTag`): the JavaScript
 * definition, which the kernel (`kernel/assembly/index.ts`) repeats operation for operation.
 *
 * Positions are in buffer coordinates: the sample at buffer (x, y) covers [x, x + 1) × [y, y + 1).
 * `corner` puts its first ray on the integer corner (x, y) and its `highdef n` random rays within
 * half a sample of it, as the 2012 program did; every other strategy places its rays inside the
 * sample's square, which is the pixel (a buffer cell, for drafts).
 */

import { samplingGridSide } from '../scene-lang/scene.ts';
import { Header, SamplingTag } from './layout.ts';

/** What a tracer needs to know of the scene's sampling, read once from the header. */
export interface SamplingSetup {
  readonly tag: SamplingTag;
  /** Where the rays of passes 32…1 go: the strategy's own places, or for adaptive its centre ray (`Middle`). */
  readonly passTag: SamplingTag;
  /** k: rays per sample along each axis for grid, random, jittered and adaptive refinement. */
  readonly grid: number;
  /** Rays each sample of passes 32…1 traces: 1 + n (corner), 1 (middle, adaptive) or k² (the others). */
  readonly raysPerSample: number;
  /** Whether the adaptive refine pass runs (adaptive with k ≥ 2: one jittered ray would refine nothing). */
  readonly refines: boolean;
  /** Buffer samples per pixel along each axis, the camera's scale (`bufferScale`). */
  readonly bufferScale: number;
  /** `sampling_threshold`, in 8-bit steps. */
  readonly threshold: number;
}

/** The sampling of a packed scene, from its header (see `Header.Sampling`). */
export function samplingSetup(header: Float64Array): SamplingSetup {
  const tag = header[Header.Sampling] as SamplingTag;
  const u = header[Header.Supersample];
  const grid = samplingGridSide(u);
  const passTag = tag === SamplingTag.Adaptive ? SamplingTag.Middle : tag;
  const raysPerSample = passTag === SamplingTag.Corner ? 1 + header[Header.RandomRays] : passTag === SamplingTag.Middle ? 1 : grid * grid;
  return {
    tag,
    passTag,
    grid,
    raysPerSample,
    refines: tag === SamplingTag.Adaptive && grid >= 2,
    bufferScale: tag === SamplingTag.Corner || u < 1 ? u : 1,
    threshold: header[Header.SamplingThreshold],
  };
}
