/**
 * How long a render will take, said before it starts, so that a click that asks for minutes is
 * told so (with Stop at hand) instead of looking stuck. Two sources, the better one first:
 *
 * - the last finished render of the same scene on this page: its milliseconds per traced sample,
 *   times the samples now asked for (what an edit-and-render loop mostly is);
 * - otherwise a model: rays per sample from the scene's numbers (random rays, lights, whether
 *   rays can bounce) at the rays per second this machine last measured (kept across reloads).
 */

import type { RenderCostFacts } from '../tracer/index.ts';

/** A render this long or longer is announced before it starts. */
export const ANNOUNCED_RENDER_MS = 10_000;

/** Rays per second assumed before this machine has measured any (the two-core machine's figure). */
const DEFAULT_RAYS_PER_SECOND = 2e6;

/**
 * Rays per sample, modelled: each camera ray (1 + n per sample for `highdef u n`, more or fewer
 * with other sampling: `cameraRaysPerSample`) sends its shadow rays at its hit (one per point
 * light, `samples` per disc light), and where rays bounce, about one secondary ray per camera ray
 * does the same again; two where items refract (the bent ray and its Fresnel reflection).
 */
export function modelledRaysPerSample(shape: RenderCostFacts): number {
  if (shape.pathBounces !== null) return PATH_RAYS_PER_EVENT * (1 + Math.min(shape.pathBounces, PATH_TYPICAL_BOUNCES));
  const secondaries = shape.bounces && shape.maxBounces > 0 ? (shape.refracts ? 2 : 1) : 0;
  return shape.cameraRaysPerSample * (1 + shape.shadowRaysPerHit) * (1 + secondaries);
}

/**
 * A path traced sample, modelled: at each scattering event a continuation ray and a shadow ray
 * towards one light (next-event estimation), over at most `bounces` events; Russian roulette and
 * rays leaving the scene end most paths after a few, which `PATH_TYPICAL_BOUNCES` stands for.
 */
const PATH_RAYS_PER_EVENT = 2;
const PATH_TYPICAL_BOUNCES = 4;

interface Measured {
  readonly key: string;
  readonly msPerSample: number;
}

/** Where the machine's rate is kept (localStorage in the page; a map in tests). */
export interface RateStore {
  getItem(key: string): string | null;
  setItem(key: string, value: string): void;
}

const RATE_KEY = 'rt-studio.rays-per-second';

export class RenderEstimator {
  private last: Measured | null = null;

  constructor(private readonly store: RateStore | null) {}

  /** Milliseconds the render of scene `key` with `shape` will take, by the best source at hand. */
  estimateMs(key: string, shape: RenderCostFacts): number {
    if (this.last && this.last.key === key) return this.last.msPerSample * shape.samples;
    return (shape.samples * modelledRaysPerSample(shape) * 1000) / this.raysPerSecond();
  }

  /** A finished render of scene `key`: `samples` traced with `rays` in `ms`. */
  record(key: string, samples: number, rays: number, ms: number): void {
    if (!(ms > 0) || samples <= 0) return;
    this.last = { key, msPerSample: ms / samples };
    // Tiny renders are mostly start-up; only a render of some length says how fast tracing is.
    if (rays > 0 && ms >= 200) {
      try {
        this.store?.setItem(RATE_KEY, String(Math.round((rays * 1000) / ms)));
      } catch {
        // Storage refused: the rate is kept for this page only, through `last`.
      }
    }
  }

  private raysPerSecond(): number {
    let stored: number | null = null;
    try {
      stored = Number(this.store?.getItem(RATE_KEY));
    } catch {
      stored = null;
    }
    return stored && stored > 0 ? stored : DEFAULT_RAYS_PER_SECOND;
  }
}
