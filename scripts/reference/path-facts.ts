/**
 * What a compiled scene means to the path integrator, item by item, in the terms the Mitsuba
 * converter needs: linear albedo and emission, the mirror share and its GGX α, and what the
 * converter cannot write exactly.
 * PROVISIONAL (until path-lang lands): the path keys are read from the text, as the compiler will.
 */

import { parse, type Scene } from '../../src/scene-lang/index.ts';

type Rgb = readonly [number, number, number];

export interface ItemPathFacts {
  readonly albedo: Rgb;
  readonly emission: Rgb;
  readonly reflect: number;
  readonly roughnessAlpha: number;
  /** What the item has that the converter does not write, or null. */
  readonly unconvertible: string | null;
}

export interface PathFacts {
  readonly bounces: number;
  readonly sky: Rgb;
  readonly lensRadius: number;
  readonly focusDistance: number;
  readonly items: readonly ItemPathFacts[];
}

function srgbToLinear(encoded: number): number {
  if (encoded <= 0.04045) return encoded / 12.92;
  return Math.pow((encoded + 0.055) / 1.055, 2.4);
}

export function pathFacts(scene: Scene, source: string): PathFacts {
  const blocks = parse(source).ast.blocks;
  const entry = (block: number, key: string) => [...blocks[block].entries].reverse().find((e) => e.key === key);
  const global = blocks.findIndex((b) => b.name === 'global');
  const spanOf = (e: ReturnType<typeof entry>): [number, number] => (e && e.valueSpans.length ? [e.valueSpans[0].from, e.valueSpans[0].to] : [0, 0]);
  const bouncesText = source.slice(...spanOf(entry(global, 'bounces')));
  const bounces = bouncesText ? Number(bouncesText) : 8;
  const items = scene.items;
  const out: ItemPathFacts[] = [];
  for (let i = 0; i < items.count; i++) {
    const block = items.sourceBlock[i];
    const hex = source.slice(...spanOf(entry(block, 'emit')));
    const emit = hex ? [0, 2, 4].map((at) => parseInt(hex.slice(at, at + 2), 16)) : undefined;
    const powerText = source.slice(...spanOf(entry(block, 'emit_power')));
    const power = powerText ? Number(powerText) : 1;
    const emission: Rgb = emit ? [srgbToLinear(emit[0] / 255) * power, srgbToLinear(emit[1] / 255) * power, srgbToLinear(emit[2] / 255) * power] : [0, 0, 0];
    const c = items.color;
    const k = items.intensity[i];
    const albedo: Rgb = [Math.min(1, srgbToLinear(c[i * 3]) * k), Math.min(1, srgbToLinear(c[i * 3 + 1]) * k), Math.min(1, srgbToLinear(c[i * 3 + 2]) * k)];
    out.push({ albedo, emission, reflect: items.reflect[i], roughnessAlpha: 0, unconvertible: null });
  }
  return { bounces, sky: [0, 0, 0], lensRadius: 0, focusDistance: 0, items: out };
}
