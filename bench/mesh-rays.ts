/**
 * The terrain frame's rays as bench/mesh.ts gives them to Embree, and our kernel's cast of them:
 * shared by bench/mesh.ts and bench/mesh-pair.ts (which casts them through two trees).
 */

import { KernelProbe, KernelRayCaster, sampleBufferSize, type PackedScene } from '../src/tracer/index.ts';
import { CAST_RAY_FIELDS, Header, LIGHT_STRIDE, LightField, SURFACE_OFFSET } from '../src/tracer/layout.ts';
import { sceneViews } from '../src/tracer/pack/packed-scene.ts';
import { timed } from './timing.ts';

/**
 * The frame's camera rays (one per buffer sample) and shadow rays (one per hit and light, as
 * `lightShare` of the kernel's integrator.ts makes them), `CAST_RAY_FIELDS` f64 numbers each.
 */
export function frameRays(packed: PackedScene): { camera: Float64Array; shadow: Float64Array } {
  const views = sceneViews(packed);
  const { width, height } = sampleBufferSize(packed);
  const probe = new KernelProbe(packed, 'simd');
  const lights = views.header[Header.LightCount];
  const camera = new Float64Array(width * height * CAST_RAY_FIELDS);
  const shadow = new Float64Array(width * height * CAST_RAY_FIELDS * lights);
  let cameraRays = 0;
  let shadowRays = 0;
  for (let y = 0; y < height; y++) {
    for (let x = 0; x < width; x++) {
      const ray = probe.firstRay(x, y);
      camera.set([...ray, Infinity], cameraRays++ * CAST_RAY_FIELDS);
      const hit = probe.probe(...ray);
      if (!hit) continue;
      for (let light = 0; light < lights; light++) {
        const at = light * LIGHT_STRIDE;
        const l = views.lights.subarray(at + LightField.Position, at + LightField.Position + 3);
        let tx = l[0] - hit.point[0], ty = l[1] - hit.point[1], tz = l[2] - hit.point[2];
        const distance = Math.sqrt(tx * tx + ty * ty + tz * tz);
        tx /= distance; ty /= distance; tz /= distance;
        const p = hit.point;
        shadow.set([p[0] + SURFACE_OFFSET * tx, p[1] + SURFACE_OFFSET * ty, p[2] + SURFACE_OFFSET * tz, tx, ty, tz, distance - SURFACE_OFFSET], shadowRays++ * CAST_RAY_FIELDS);
      }
    }
  }
  return { camera: camera.subarray(0, cameraRays * CAST_RAY_FIELDS), shadow: shadow.subarray(0, shadowRays * CAST_RAY_FIELDS) };
}

/** What a `KernelRayCaster` of either tree offers a cast. */
export interface RayCaster {
  load(rays: Float64Array): number;
  cast(count: number, shadow: boolean): void;
  answers(count: number): Float64Array;
}

/** One cast of the camera rays (nearest hit) then the shadow rays (any hit): wall and CPU ms, and the answers. */
export function castOnce(caster: RayCaster, camera: Float64Array, shadow: Float64Array) {
  const castAll = (rays: Float64Array, isShadow: boolean) => {
    const count = caster.load(rays);
    const cast = timed(() => caster.cast(count, isShadow));
    return { ...cast, answers: caster.answers(count) };
  };
  const cameraCast = castAll(camera, false);
  const shadowCast = castAll(shadow, true);
  return {
    cameraMs: cameraCast.wallMs,
    shadowMs: shadowCast.wallMs,
    cpuMs: cameraCast.cpuMs + shadowCast.cpuMs,
    cameraAnswers: cameraCast.answers,
    shadowAnswers: shadowCast.answers,
  };
}

/** A caster of this tree's kernel (simd) with room for the larger of the two batches. */
export function rayCaster(packed: PackedScene, camera: Float64Array, shadow: Float64Array): RayCaster {
  return new KernelRayCaster(packed, Math.max(camera.length, shadow.length) / CAST_RAY_FIELDS, 'simd');
}
