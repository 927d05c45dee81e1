/**
 * The kernel's maths one call at a time on the host (`assembly/checks.ts`), for the unit tests
 * that hold it to the textbook: refraction and reflectance, the spread points of a disc light,
 * Perlin noise, where each sampling strategy places a sample's rays, and the sRGB transfer
 * functions as the kernel compiles them.
 */

import type { SamplingTag } from '../layout.ts';
import type { PackedScene } from '../pack/packed-scene.ts';
import { defaultEngine, type TraceEngine } from './engine.ts';
import { KernelInstance } from './kernel.ts';

/** Numbers the largest answer fills: a direction and a reflectance. */
const ANSWER_FIELDS = 4;
const F64_BYTES = 8;

/** The kernel's maths, with `packed` bound (its lattice is the noise's). */
export class KernelChecks {
  private readonly instance: KernelInstance;
  private readonly answerAt: number;

  constructor(packed: PackedScene, engine: TraceEngine = defaultEngine()) {
    this.instance = new KernelInstance(packed, ANSWER_FIELDS * F64_BYTES, engine);
    this.answerAt = this.instance.freeAt;
  }

  private answer(count: number): number[] {
    return Array.from(new Float64Array(this.instance.memory.buffer, this.answerAt, count));
  }

  /**
   * The unit ray d bent through the unit normal n (on d's side) from index n1 into n2: its
   * direction, or null under total internal reflection, and the Schlick reflectance.
   */
  refract(d: readonly number[], n: readonly number[], n1: number, n2: number): { direction: [number, number, number] | null; reflectance: number } {
    const transmits = this.instance.kernel.refractionOf(d[0], d[1], d[2], n[0], n[1], n[2], n1, n2, this.answerAt) !== 0;
    const [x, y, z, reflectance] = this.answer(4);
    return { direction: transmits ? [x, y, z] : null, reflectance };
  }

  /** Point `index` of `count` of the sunflower over the unit disc, turned by `rotation`: u, v. */
  discPoint(index: number, count: number, rotation: number): [number, number] {
    this.instance.kernel.discPointOf(index, count, rotation, this.answerAt);
    const [u, v] = this.answer(2);
    return [u, v];
  }

  /** Improved Perlin noise at (x, y, z). */
  noise(x: number, y: number, z: number): number {
    return this.instance.kernel.noiseAt(x, y, z);
  }

  /** The buffer position of ray `ray` of sample (x, y) under strategy `tag`, with k = `grid` and scene seed `seed`. */
  placeRay(tag: SamplingTag, grid: number, seed: number, x: number, y: number, ray: number): [number, number] {
    this.instance.kernel.placedRay(tag, grid, seed | 0, x, y, ray, this.answerAt);
    const [px, py] = this.answer(2);
    return [px, py];
  }

  /** `srgbToLinear` of `colour-space.ts`, as the kernel compiles it. */
  srgbToLinear(encoded: number): number {
    return this.instance.kernel.decodedSrgb(encoded);
  }

  /** `linearToSrgb` of `colour-space.ts`, as the kernel compiles it. */
  linearToSrgb(linear: number): number {
    return this.instance.kernel.encodedSrgb(linear);
  }

  /** The mesh walk's rounding of a ray's origin coordinate x to an f32 at most x (`f32Below`). */
  slabBoundBelow(x: number): number {
    return this.instance.kernel.slabBoundBelow(x);
  }

  /** The same to an f32 at least x (`f32Above`). */
  slabBoundAbove(x: number): number {
    return this.instance.kernel.slabBoundAbove(x);
  }
}
