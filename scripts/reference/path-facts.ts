/**
 * What a scene means to the path integrator, read from its packed form: the very numbers the
 * kernel reads (linear albedo and emission, GGX α, each light's radiant intensity, the sky, the
 * lens, the bounces), so the Mitsuba converter repeats none of the packer's formulas.
 */

import { Header, HEADER_FIELDS, IntegratorTag, ITEM_STRIDE, ItemField, LIGHT_STRIDE, LightField } from '../../src/tracer/layout.ts';
import type { PackedScene } from '../../src/tracer/index.ts';

type Rgb = readonly [number, number, number];

export interface ItemPathFacts {
  readonly albedo: Rgb;
  readonly emission: Rgb;
  /** The share of mirror or glossy reflection. */
  readonly reflect: number;
  /** GGX α of the reflective share; 0 for a perfect mirror. */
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
  /** The environment's linear radiance. */
  readonly sky: Rgb;
  readonly exposureScale: number;
  readonly lensRadius: number;
  readonly focusDistance: number;
  /** Per drawn item, in the scene graph's order. */
  readonly items: readonly ItemPathFacts[];
  readonly lights: readonly LightPathFacts[];
}

/** The path facts of a packed scene, or null when it is not path traced (`integrator path`). */
export function pathFacts(packed: PackedScene): PathFacts | null {
  const header = new Float64Array(packed.buffer, packed.byteOffset, HEADER_FIELDS);
  if (header[Header.Integrator] !== IntegratorTag.Path) return null;
  const records = new Float64Array(packed.buffer, packed.byteOffset + header[Header.ItemsAt], header[Header.ItemCount] * ITEM_STRIDE);
  const lightRecords = new Float64Array(packed.buffer, packed.byteOffset + header[Header.LightsAt], header[Header.LightCount] * LIGHT_STRIDE);
  const rgb = (values: Float64Array, at: number): Rgb => [values[at], values[at + 1], values[at + 2]];
  const items: ItemPathFacts[] = [];
  for (let at = 0; at < records.length; at += ITEM_STRIDE) {
    items.push({
      albedo: rgb(records, at + ItemField.Albedo),
      emission: rgb(records, at + ItemField.Emission),
      reflect: records[at + ItemField.Reflect],
      roughnessAlpha: records[at + ItemField.Roughness],
    });
  }
  const lights: LightPathFacts[] = [];
  for (let at = 0; at < lightRecords.length; at += LIGHT_STRIDE) {
    lights.push({ intensity: rgb(lightRecords, at + LightField.RadiantIntensity), size: lightRecords[at + LightField.Size] });
  }
  return {
    samplesPerPixel: header[Header.SamplesPerPixel],
    bounces: header[Header.PathBounces],
    sky: rgb(header, Header.Sky),
    exposureScale: header[Header.ExposureScale],
    lensRadius: header[Header.LensRadius],
    focusDistance: header[Header.FocusDistance],
    items,
    lights,
  };
}
