/**
 * The kernel's probes on the host: one world ray's nearest hit, with what shading knows of it
 * (`KernelProbe.probe`), a sample's first camera ray (picking), and one camera ray's colour. For
 * tools, picking and tests: each answer is a new object, which is fine at a ray per pointer move
 * or per assertion, not per traced sample.
 */

import { CAST_RAY_FIELDS, Header, PROBE_FIELDS, ProbeField, RAY_FIELDS, RayField } from '../layout.ts';
import { sceneViews, type PackedScene } from '../pack/packed-scene.ts';
import type { RayCounts } from '../tile-tracer.ts';
import { defaultEngine, type TraceEngine } from './engine.ts';
import { KernelInstance } from './kernel.ts';

/** What a probe reports of a hit. */
export interface Probe {
  /** Index of the item in the packed scene (drawn order: ungrouped items, then group copies). */
  readonly item: number;
  /** Distance along the (unit) world ray. */
  readonly t: number;
  readonly point: readonly [number, number, number];
  readonly objectPoint: readonly [number, number, number];
  /** Unit world normal. */
  readonly normal: readonly [number, number, number];
  /** For a mesh item: the packed triangle hit (leaf order), and its vertices' barycentric weights; else −1 and zeros. */
  readonly triangle: number;
  readonly weights: readonly [number, number, number];
  /** Per light, the share of it the hit point sees as shading's shadow rays see it: 1 or 0, or a disc's visible fraction. */
  readonly lights: readonly number[];
}

/** A world ray: origin, unit direction. */
export type Ray = readonly [number, number, number, number, number, number];

const F64_BYTES = 8;

/** Probes one packed scene through a kernel instance of its own. */
export class KernelProbe {
  private readonly instance: KernelInstance;
  private readonly lightCount: number;
  /** The ray area, then the answer area, in the kernel's memory. */
  private readonly raysAt: number;
  private readonly answersAt: number;

  constructor(packed: PackedScene, engine: TraceEngine = defaultEngine()) {
    const lightCount = sceneViews(packed).header[Header.LightCount];
    // A ray, then an answer: its fields and a share per light.
    const bytes = (RAY_FIELDS + PROBE_FIELDS + lightCount) * F64_BYTES;
    this.instance = new KernelInstance(packed, bytes, engine);
    this.lightCount = lightCount;
    this.raysAt = this.instance.freeAt;
    this.answersAt = this.raysAt + RAY_FIELDS * F64_BYTES;
  }

  /** The kernel's memory as numbers (taken afresh: a grown shared memory has a new buffer). */
  private numbers(): Float64Array {
    return new Float64Array(this.instance.memory.buffer);
  }

  /** The nearest hit along the world ray (o, d), d of unit length, or null for a miss. */
  probe(ox: number, oy: number, oz: number, dx: number, dy: number, dz: number): Probe | null {
    this.writeRay(ox, oy, oz, dx, dy, dz);
    if (!this.instance.kernel.probe(this.raysAt, this.answersAt)) return null;
    return this.readAnswer(this.answersAt / F64_BYTES);
  }

  /**
   * The first camera ray of buffer sample (x, y): the ray whose item a tile's ids record and
   * picking reports (the corner ray, or the first the scene's sampling places).
   */
  firstRay(x: number, y: number): Ray {
    this.instance.kernel.aimFirstRay(x, y, this.raysAt);
    const n = this.numbers();
    const at = this.raysAt / F64_BYTES;
    return [n[at], n[at + 1], n[at + 2], n[at + 3], n[at + 4], n[at + 5]];
  }

  /**
   * Traces the world ray (o, d), d of unit length, as a camera ray: its colour (unclamped) and the
   * rays its tree traced, by kind.
   */
  trace(ox: number, oy: number, oz: number, dx: number, dy: number, dz: number): { colour: [number, number, number]; rays: RayCounts } {
    this.writeRay(ox, oy, oz, dx, dy, dz);
    this.instance.kernel.resetRayCounts();
    this.instance.kernel.traceRay(this.raysAt, this.answersAt);
    const n = this.numbers();
    const at = this.answersAt / F64_BYTES;
    return { colour: [n[at], n[at + 1], n[at + 2]], rays: this.instance.rayCounts() };
  }

  private writeRay(ox: number, oy: number, oz: number, dx: number, dy: number, dz: number): void {
    const n = this.numbers();
    const at = this.raysAt / F64_BYTES;
    n[at + RayField.Origin] = ox;
    n[at + RayField.Origin + 1] = oy;
    n[at + RayField.Origin + 2] = oz;
    n[at + RayField.Direction] = dx;
    n[at + RayField.Direction + 1] = dy;
    n[at + RayField.Direction + 2] = dz;
  }

  /** The answer at number `at` of the kernel's memory, as a `Probe`. */
  private readAnswer(at: number): Probe {
    const n = this.numbers();
    const triple = (field: number): [number, number, number] => [n[at + field], n[at + field + 1], n[at + field + 2]];
    return {
      item: n[at + ProbeField.Item],
      t: n[at + ProbeField.T],
      point: triple(ProbeField.Point),
      objectPoint: triple(ProbeField.ObjectPoint),
      normal: triple(ProbeField.Normal),
      triangle: n[at + ProbeField.Triangle],
      weights: triple(ProbeField.Weights),
      lights: Array.from(n.subarray(at + ProbeField.LightShares, at + ProbeField.LightShares + this.lightCount)),
    };
  }
}

/**
 * Casts batches of world rays through the kernel with no shading (`castRays` of
 * `assembly/probe.ts`): the intersection work alone, for benchmarks against other tracers on the
 * very same rays. One kernel instance with room for `capacity` rays and their answers.
 */
export class KernelRayCaster {
  private readonly instance: KernelInstance;
  private readonly raysAt: number;
  private readonly answersAt: number;

  constructor(packed: PackedScene, readonly capacity: number, engine: TraceEngine = defaultEngine()) {
    this.instance = new KernelInstance(packed, capacity * (CAST_RAY_FIELDS + 1) * F64_BYTES, engine);
    this.raysAt = this.instance.freeAt;
    this.answersAt = this.raysAt + capacity * CAST_RAY_FIELDS * F64_BYTES;
  }

  /** Writes `rays` (`CAST_RAY_FIELDS` numbers each, at most `capacity` rays) into the kernel's memory for `cast`. */
  load(rays: Float64Array): number {
    const count = rays.length / CAST_RAY_FIELDS;
    if (!Number.isInteger(count) || count > this.capacity) throw new Error(`a cast holds at most ${this.capacity} rays of ${CAST_RAY_FIELDS} numbers, not ${rays.length} numbers`);
    new Float64Array(this.instance.memory.buffer, this.raysAt, rays.length).set(rays);
    return count;
  }

  /**
   * Casts the first `count` rays `load` wrote: nearest-hit queries (`shadow` false; each answer
   * the hit's distance, or −1) or shadow rays' any-hit queries (1 blocked, 0 clear).
   */
  cast(count: number, shadow: boolean): void {
    this.instance.kernel.castRays(this.raysAt, count, shadow ? 1 : 0, this.answersAt);
  }

  /** The answers of the last `cast` of `count` rays (a copy). */
  answers(count: number): Float64Array {
    return new Float64Array(this.instance.memory.buffer, this.answersAt, count).slice();
  }
}
