/**
 * Path-integrator scenes for the kernel's tests, written straight into a packed scene's fields
 * (`layout.ts`): a scene built from text as a Whitted one, then switched to the path integrator
 * with the linear radiances, albedos and intensities set as given, so that the integrator is
 * tested apart from how the language's keys fill those fields.
 */

import { HEADER_FIELDS, Header, IntegratorTag, ITEM_STRIDE, ItemField, LIGHT_STRIDE, LightField, PATH_SUM_FIELDS, PathSumField } from '../../src/tracer/layout.ts';
import { REFINE_PASS, createTileTracer, sampleBufferSize, type PackedScene, type TraceEngine } from '../../src/tracer/index.ts';
import type { TextureLoad } from '../../src/scene-lang/index.ts';
import { buildClean } from './scenes.ts';
import { OPTICS_TEXTURE } from './kernel-cases.ts';

type Rgb = readonly [number, number, number];

/** The path fields of one drawn item (in drawn order); unset ones are 0 (for `albedo`, its Whitted colour's value is not read). */
export interface PathItem {
  albedo?: Rgb;
  albedo2?: Rgb;
  emission?: Rgb;
  roughness?: number;
}

export interface PathSettings {
  bounces?: number;
  sky?: Rgb;
  lensRadius?: number;
  focusDistance?: number;
  /** Per drawn item. */
  items?: readonly PathItem[];
  /** Per light: its radiant intensity (W/sr per channel). */
  lights?: readonly Rgb[];
}

/** `packed` switched to the path integrator with `settings` (in place), for convenience returned. */
export function asPathScene(packed: PackedScene, settings: PathSettings): PackedScene {
  const header = new Float64Array(packed.buffer, packed.byteOffset, HEADER_FIELDS);
  header[Header.Integrator] = IntegratorTag.Path;
  header[Header.PathBounces] = settings.bounces ?? 8;
  header.set(settings.sky ?? [0, 0, 0], Header.Sky);
  header[Header.ExposureScale] = 1;
  header[Header.LensRadius] = settings.lensRadius ?? 0;
  header[Header.FocusDistance] = settings.focusDistance ?? header[Header.Distscreen];
  const items = new Float64Array(packed.buffer, packed.byteOffset + header[Header.ItemsAt], header[Header.ItemCount] * ITEM_STRIDE);
  if ((settings.items ?? []).length > header[Header.ItemCount]) throw new Error(`${settings.items!.length} path items given for ${header[Header.ItemCount]} drawn items`);
  (settings.items ?? []).forEach((item, i) => {
    const at = i * ITEM_STRIDE;
    items.set(item.albedo ?? [0, 0, 0], at + ItemField.Albedo);
    items.set(item.albedo2 ?? [0, 0, 0], at + ItemField.Albedo2);
    items.set(item.emission ?? [0, 0, 0], at + ItemField.Emission);
    items[at + ItemField.Roughness] = item.roughness ?? 0;
  });
  const lights = new Float64Array(packed.buffer, packed.byteOffset + header[Header.LightsAt], header[Header.LightCount] * LIGHT_STRIDE);
  (settings.lights ?? []).forEach((intensity, i) => lights.set(intensity, i * LIGHT_STRIDE + LightField.RadiantIntensity));
  return packed;
}

/** `text` built (with `textures`) and switched to the path integrator with `settings`. */
export function pathScene(text: string, settings: PathSettings, textures?: Map<string, TextureLoad>): PackedScene {
  return asPathScene(buildClean(text, textures).packed, settings);
}

/**
 * The pass whose tiles visit every pixel of their rectangle: size 1, nothing skipped (the
 * accumulation pass of the progressive host has those too).
 */
export const EVERY_PIXEL_PASS = REFINE_PASS;

/** A whole frame's path sums: every pixel's samples [first, end), as one tile per 64×64 block. */
export function tracePathFrame(packed: PackedScene, first: number, end: number, engine?: TraceEngine) {
  const { width, height } = sampleBufferSize(packed);
  const tracer = createTileTracer(packed, engine);
  const sums = new Float64Array(width * height * PATH_SUM_FIELDS);
  const ids = new Int32Array(width * height);
  const tileSums = new Float64Array(64 * 64 * PATH_SUM_FIELDS);
  const tileIds = new Int32Array(64 * 64);
  for (let y0 = 0; y0 < height; y0 += 64) {
    for (let x0 = 0; x0 < width; x0 += 64) {
      const tile = { pass: EVERY_PIXEL_PASS, x0, y0, x1: Math.min(x0 + 64, width), y1: Math.min(y0 + 64, height) };
      tracer.tracePathTile(tile, first, end, tileSums, tileIds);
      const w = tile.x1 - x0;
      for (let y = y0; y < tile.y1; y++) {
        for (let x = x0; x < tile.x1; x++) {
          const k = (y - y0) * w + (x - x0);
          sums.set(tileSums.subarray(k * PATH_SUM_FIELDS, (k + 1) * PATH_SUM_FIELDS), (y * width + x) * PATH_SUM_FIELDS);
          ids[y * width + x] = tileIds[k];
        }
      }
    }
  }
  return { width, height, sums, ids, rays: tracer.rayCounts(), nonFinite: tracer.nonFiniteColours() };
}

/** Pixel (x, y)'s mean radiance over `samples` samples, from a frame's sums. */
export function meanRadiance(frame: { width: number; sums: Float64Array }, x: number, y: number, samples: number): Rgb {
  const at = (y * frame.width + x) * PATH_SUM_FIELDS;
  return [frame.sums[at + PathSumField.Red] / samples, frame.sums[at + PathSumField.Green] / samples, frame.sums[at + PathSumField.Blue] / samples];
}

/**
 * A Cornell-like box seen from its open side: white floor, ceiling and back wall, a red wall on
 * the left and a green one on the right, an emitting panel (a rectangle facing down) under the
 * ceiling and two diffuse spheres.
 */
export const cornellBox = (side: number) =>
  `global {\n width ${side}\n height ${side}\n distscreen ${side}\n}\neye {\n coords -140 0 0\n}\n` +
  'item {\n type plane\n coords 0 0 -50\n}\n' +
  'item {\n type plane\n coords 0 0 50\n}\n' +
  'item {\n type plane\n coords 50 0 0\n rot 0 90 0\n}\n' +
  'item {\n type plane\n coords 0 50 0\n rot 90 0 0\n}\n' +
  'item {\n type plane\n coords 0 -50 0\n rot 90 0 0\n}\n' +
  'item {\n type plane\n coords 0 0 49.9\n rot 180 0 0\n limits -15 15 -15 15 0 0\n}\n' +
  'item {\n type sphere\n coords 20 20 -32\n radius 18\n}\n' +
  'item {\n type sphere\n coords -10 -22 -35\n radius 15\n}\n';
export const CORNELL_BOX = cornellBox(48);
/** The panel's index among the box's drawn items. */
export const CORNELL_PANEL = 5;
const WHITE: Rgb = [0.73, 0.73, 0.73];
export const CORNELL_ITEMS: readonly PathItem[] = [
  { albedo: WHITE }, { albedo: WHITE }, { albedo: WHITE },
  { albedo: [0.63, 0.065, 0.05] }, { albedo: [0.14, 0.45, 0.09] },
  { emission: [17, 12, 4] }, { albedo: WHITE }, { albedo: WHITE },
];

/**
 * Every lobe and emitter at once, for the builds' agreement and the count of non-finite samples:
 * the box with a glass sphere (in a second, nested one), a glossy and a mirror sphere, a
 * see-through pane, a holed texture and a checkerboard, an emitting sphere, a point and a disc
 * light, a sky and a thin lens.
 */
export function everyLobeScene(side = 40): PackedScene {
  const text =
    cornellBox(side).replace('item {\n type sphere\n coords 20 20 -32\n radius 18\n}\n', '') +
    'light {\n coords -20 0 40\n}\nlight {\n coords 0 30 30\n size 8\n}\n' +
    'item {\n type sphere\n coords 20 20 -32\n radius 18\n opacity 0\n refract_index 1.5\n}\n' +
    'item {\n type sphere\n coords 20 20 -32\n radius 9\n opacity 20\n refract_index 1.33\n}\n' +
    'item {\n type sphere\n coords 25 -25 10\n radius 10\n reflect 100\n}\n' +
    'item {\n type sphere\n coords 0 0 -10\n radius 8\n reflect 70\n}\n' +
    'item {\n type plane\n coords -20 0 0\n rot 0 90 0\n opacity 40\n limits -10 10 -40 -20 0 0\n}\n' +
    'item {\n type sphere\n coords 30 0 30\n radius 6\n tex t.png\n tex_rep 1\n}\n' +
    'item {\n type plane\n coords 49 0 0\n rot 0 90 0\n checkerboard 10\n limits -30 30 -30 30 0 0\n}\n' +
    'item {\n type sphere\n coords -20 30 20\n radius 4\n}\n';
  const white: Rgb = [0.73, 0.73, 0.73];
  const items: PathItem[] = [
    ...CORNELL_ITEMS.slice(0, 6), { albedo: white },
    { albedo: white }, { albedo: white }, { albedo: white }, { albedo: white, roughness: 0.09 },
    { albedo: [0.2, 0.4, 0.8] }, { albedo: [0.5, 0.5, 0.5] }, { albedo: [0.9, 0.9, 0.9], albedo2: [0.05, 0.05, 0.05] },
    { emission: [40, 40, 60] },
  ];
  return pathScene(text, { items, lights: [[400, 400, 400], [300, 200, 100]], sky: [0.1, 0.2, 0.3], lensRadius: 2, focusDistance: 150 }, new Map([['t.png', OPTICS_TEXTURE]]));
}
