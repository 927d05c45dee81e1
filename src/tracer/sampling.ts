/**
 * Where a sample's camera rays go (`global.sampling`, the layout's `SamplingTag`): the JavaScript
 * definition, which the kernel (`kernel/assembly/index.ts`) repeats operation for operation.
 *
 * Positions are in buffer coordinates: the sample at buffer (x, y) covers [x, x + 1) × [y, y + 1).
 * `corner` puts its first ray on the integer corner (x, y) and its `highdef n` random rays within
 * half a sample of it, as the 2012 program did; every other strategy places its rays inside the
 * sample's square, which is the pixel (a buffer cell, for drafts).
 */

import { samplingGridSide } from '../scene-lang/scene-graph.ts';
import { mix32 } from './hash.ts';
import { Header, JITTER_SECOND_AXIS_SALT, SamplingTag } from './layout.ts';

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

/**
 * Places the rays of a scene's samples. The seed and k are fields, not arguments, so that per-ray
 * calls pass only small integers (a double passed to a call V8 does not inline is boxed).
 */
export class RayPlacer {
  /** The buffer position `place` wrote last: x, y. */
  readonly position = new Float64Array(2);
  private readonly seed: number;

  constructor(
    /** k. */
    readonly grid: number,
    seed: number,
  ) {
    this.seed = seed | 0;
  }

  /**
   * Writes the buffer position of ray `ray` (0 ≤ ray < rays) of sample (x, y) under strategy
   * `tag` into `position`. Adaptive sampling asks for `Middle` in passes 32…1 and `Jittered` when
   * it refines.
   */
  place(tag: SamplingTag, x: number, y: number, ray: number): void {
    const out = this.position;
    const grid = this.grid;
    switch (tag) {
      case SamplingTag.Corner:
        if (ray === 0) {
          out[0] = x;
          out[1] = y;
        } else {
          this.jitter(x, y, ray);
          out[0] = x + out[0];
          out[1] = y + out[1];
        }
        return;
      case SamplingTag.Grid: {
        const column = ray % grid;
        const row = (ray - column) / grid;
        out[0] = x + (column + 0.5) / grid;
        out[1] = y + (row + 0.5) / grid;
        return;
      }
      case SamplingTag.Random:
        this.jitter(x, y, ray);
        out[0] = x + (out[0] + 0.5);
        out[1] = y + (out[1] + 0.5);
        return;
      case SamplingTag.Jittered: {
        const column = ray % grid;
        const row = (ray - column) / grid;
        this.jitter(x, y, ray);
        out[0] = x + (column + (out[0] + 0.5)) / grid;
        out[1] = y + (row + (out[1] + 0.5)) / grid;
        return;
      }
      default:
        // Middle, and adaptive's first ray.
        out[0] = x + 0.5;
        out[1] = y + 0.5;
    }
  }

  /**
   * Writes a uniform offset in [−0.5, 0.5) per axis into `position`, from the scene seed, the
   * sample and the ray's index: the same numbers whoever traces the sample. (Each is a multiple
   * of 2^−32, so adding 0.5 to it, or a small whole number, is exact.)
   */
  private jitter(x: number, y: number, ray: number): void {
    const h = mix32(this.seed ^ mix32(x + mix32(y + mix32(ray))));
    this.position[0] = (mix32(h) >>> 0) / 4294967296 - 0.5;
    this.position[1] = (mix32(h ^ JITTER_SECOND_AXIS_SALT) >>> 0) / 4294967296 - 0.5;
  }
}
