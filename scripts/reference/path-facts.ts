/**
 * What a compiled scene means to the path integrator, item by item, in the terms the Mitsuba
 * converter needs: linear albedo and emission, the mirror share and its GGX α, the sky, the lens.
 * PROVISIONAL (until path-lang lands): the path keys are read from the text, as the compiler will.
 */

import { parse, type Scene } from '../../src/scene-lang/index.ts';

type Rgb = readonly [number, number, number];

export interface ItemPathFacts {
  readonly albedo: Rgb;
  /** The checkerboard's or noise's second albedo. */
  readonly albedo2: Rgb;
  readonly emission: Rgb;
  readonly reflect: number;
  readonly roughnessAlpha: number;
}

export interface LightPathFacts {
  /** Radiant intensity per steradian, linear RGB. */
  readonly intensity: Rgb;
  /** The disc's diameter; 0 for a point light. */
  readonly size: number;
}

export interface PathFacts {
  readonly samplesPerPixel: number;
  readonly bounces: number;
  readonly sky: Rgb;
  readonly exposureScale: number;
  readonly lensRadius: number;
  readonly focusDistance: number;
  readonly items: readonly ItemPathFacts[];
  readonly lights: readonly LightPathFacts[];
}

function srgbToLinear(encoded: number): number {
  if (encoded <= 0.04045) return encoded / 12.92;
  return Math.pow((encoded + 0.055) / 1.055, 2.4);
}

export function pathFacts(scene: Scene, source: string): PathFacts {
  const blocks = parse(source).ast.blocks;
  const valueOf = (block: number, key: string) => {
    if (block < 0) return '';
    const e = [...blocks[block].entries].reverse().find((entry) => entry.key === key);
    return e && e.valueSpans.length ? source.slice(e.valueSpans[0].from, e.valueSpans[0].to) : '';
  };
  const numberOf = (block: number, key: string, fallback: number) => (valueOf(block, key) ? Number(valueOf(block, key)) : fallback);
  const colourOf = (block: number, key: string, power: number): Rgb => {
    const hex = valueOf(block, key);
    if (!hex) return [0, 0, 0];
    const [r, g, b] = [0, 2, 4].map((at) => srgbToLinear(parseInt(hex.slice(at, at + 2), 16) / 255) * power);
    return [r, g, b];
  };
  const global = blocks.findIndex((b) => b.name === 'global');
  const eye = blocks.findIndex((b) => b.name === 'eye');
  const items = scene.items;
  const out: ItemPathFacts[] = [];
  for (let i = 0; i < items.count; i++) {
    const block = items.sourceBlock[i];
    const c = items.color;
    const k = items.intensity[i];
    const linear = (column: Float64Array): Rgb => [Math.min(1, srgbToLinear(column[i * 3]) * k), Math.min(1, srgbToLinear(column[i * 3 + 1]) * k), Math.min(1, srgbToLinear(column[i * 3 + 2]) * k)];
    const albedo = linear(c);
    const albedo2 = linear(items.color2);
    const roughness = numberOf(block, 'roughness', 0) / 100;
    out.push({ albedo, albedo2, emission: colourOf(block, 'emit', numberOf(block, 'emit_power', 1)), reflect: items.reflect[i], roughnessAlpha: roughness * roughness });
  }
  return {
    samplesPerPixel: numberOf(global, 'spp', 64),
    bounces: numberOf(global, 'bounces', 8),
    sky: colourOf(global, 'sky', numberOf(global, 'sky_power', 1)),
    exposureScale: 2 ** numberOf(global, 'exposure', 0),
    lensRadius: numberOf(eye, 'aperture', 0),
    focusDistance: numberOf(eye, 'focus', scene.distscreen),
    items: out,
    lights: scene.lights.map((light, k) => {
      const block = blocks.map((b, i) => (b.name === 'light' ? i : -1)).filter((i) => i >= 0)[k];
      const power = numberOf(block, 'power', 1);
      const intensity: Rgb = [srgbToLinear(light.color[0]) * power, srgbToLinear(light.color[1]) * power, srgbToLinear(light.color[2]) * power];
      return { intensity, size: light.size };
    }),
  };
}
