/**
 * What a scene's sampling (`global.sampling`, the layout's `SamplingTag`, and `highdef u n`) means
 * for its tracing: k, the rays per sample, the camera's buffer scale, whether it refines. Derived
 * once, here, and written into the header by the packer; where each ray goes is the kernel's
 * (`kernel/assembly/camera.ts`).
 */

import { samplingGridSide } from '../../scene-lang/scene-graph.ts';
import { Header, IntegratorTag, SamplingTag } from '../layout.ts';

/** What a tracer needs to know of the scene's sampling. */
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

/**
 * The sampling facts of strategy `tag` at `highdef u n` under `integrator`, derived here once: the
 * packer writes them into the header (`Header.SamplingGrid` …), where the kernel and
 * `samplingSetup` read them. A path traced scene ignores the three keys: its buffer is the image,
 * one sample per pixel, and each of passes 32…1 traces one ray per sample (the path integrator
 * spreads a pixel's `spp` samples over it).
 */
export function samplingFacts(tag: SamplingTag, u: number, randomRays: number, integrator: IntegratorTag): Omit<SamplingSetup, 'tag' | 'threshold'> {
  if (integrator === IntegratorTag.Path) return { passTag: SamplingTag.Middle, grid: 1, raysPerSample: 1, refines: false, bufferScale: 1 };
  const grid = samplingGridSide(u);
  const passTag = tag === SamplingTag.Adaptive ? SamplingTag.Middle : tag;
  return {
    passTag,
    grid,
    raysPerSample: passTag === SamplingTag.Corner ? 1 + randomRays : passTag === SamplingTag.Middle ? 1 : grid * grid,
    refines: tag === SamplingTag.Adaptive && grid >= 2,
    bufferScale: tag === SamplingTag.Corner || u < 1 ? u : 1,
  };
}

/** The sampling of a packed scene, as its header holds it (see `Header.Sampling`). */
export function samplingSetup(header: Float64Array): SamplingSetup {
  return {
    tag: header[Header.Sampling] as SamplingTag,
    passTag: header[Header.PassSampling] as SamplingTag,
    grid: header[Header.SamplingGrid],
    raysPerSample: header[Header.RaysPerSample],
    refines: header[Header.Refines] !== 0,
    bufferScale: header[Header.BufferScale],
    threshold: header[Header.SamplingThreshold],
  };
}
