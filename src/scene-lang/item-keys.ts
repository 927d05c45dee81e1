/**
 * What an item block's keys give, as one row of the scene's item columns: read through the key
 * table, or copied from another row (a cached template, a group's copy).
 */

import { SHAPE_TYPES } from './keys.ts';
import { newSceneItems, type SceneItems, type Vec3 } from './scene-graph.ts';
import { BlockReader } from './block-reader.ts';

/** Index in `SHAPE_TYPES` of a portal (as `SceneItems.shape` holds it). */
export const PORTAL = SHAPE_TYPES.indexOf('portal');
/** Index in `SHAPE_TYPES` of a mesh. */
export const MESH = SHAPE_TYPES.indexOf('mesh');
/** Each shape's index in `SHAPE_TYPES`, by its name. */
export const SHAPE_INDEX = new Map<string, number>(SHAPE_TYPES.map((name, index) => [name, index]));

/** Keys an item block gives whose entries later checks need (bits of `ItemTemplates.mentions`). */
export const enum Mentions {
  GroupId = 1,
  Texture = 2,
  TextureCut = 4,
  TextureColourCut = 8,
  PortalId = 16,
  RefractIndex = 32,
  MeshPath = 64,
  Smooth = 128,
}

/**
 * What an item block without keys (but its type) gives, read once through the key table: an
 * absent key is copied from here, which is cheaper than asking the table for it again.
 */
let keylessItem: { readonly row: SceneItems; readonly coords: Vec3; readonly rot: Vec3 } | null = null;

/** The row and transforms of an item block that gives no key but its type (read on first use). */
export function keyless(): NonNullable<typeof keylessItem> {
  if (!keylessItem) {
    const reader = new BlockReader('item', []);
    const row = newSceneItems(1);
    readItemKeys(reader, 0, 0, null, row, 0);
    keylessItem = { row, coords: reader.vec3('coords'), rot: reader.vec3('rot') };
  }
  return keylessItem;
}

/** Whether the block gives `key`, or the table's default is to be read (no `absent` row). */
function given(reader: BlockReader, absent: SceneItems | null, key: string): boolean {
  return absent === null || reader.has(key);
}

/**
 * Writes what an item's keys give (all but its transforms, texture, partner and origin) as row
 * `row` of `target`; keys the block does not give are copied from row 0 of `absent` (or, when it
 * is null, read from the table's defaults).
 */
export function readItemKeys(reader: BlockReader, shape: number, mentions: number, absent: SceneItems | null, target: SceneItems, row: number): void {
  target.shape[row] = shape;
  target.radius[row] = given(reader, absent, 'radius') ? reader.number('radius') : absent!.radius[0];
  const color = given(reader, absent, 'color') ? reader.colour('color') : absent!.color;
  const color2: ArrayLike<number> = reader.has('color2') ? reader.colour('color2') : [1 - color[0], 1 - color[1], 1 - color[2]];
  const cutsColour = mentions & Mentions.TextureCut && reader.number('tex_cut') === 1 && mentions & Mentions.TextureColourCut;
  const colourKey = cutsColour ? reader.numbers('tex_color_cut') : null;
  for (let k = 0; k < 3; k++) {
    target.color[row * 3 + k] = color[k];
    target.color2[row * 3 + k] = color2[k];
    target.colourKey[row * 3 + k] = colourKey ? colourKey[k] : 0;
  }
  target.hasColourKey[row] = colourKey ? 1 : 0;
  target.reflect[row] = given(reader, absent, 'reflect') ? reader.fraction('reflect') : absent!.reflect[0];
  target.opacity[row] = given(reader, absent, 'opacity') ? reader.fraction('opacity') : absent!.opacity[0];
  target.brightness[row] = given(reader, absent, 'brightness') ? reader.fraction('brightness') : absent!.brightness[0];
  target.intensity[row] = given(reader, absent, 'intensity') ? reader.fraction('intensity') : absent!.intensity[0];
  target.refractIndex[row] = mentions & Mentions.RefractIndex ? reader.number('refract_index') : 0;
  // An item emits only where it gives emit; emit_power alone is warned of and has no effect.
  const emission = reader.has('emit') ? reader.colour('emit') : null;
  for (let k = 0; k < 3; k++) target.emission[row * 3 + k] = emission ? emission[k] : 0;
  target.emissionPower[row] = emission ? reader.number('emit_power') : 0;
  target.roughness[row] = given(reader, absent, 'roughness') ? reader.fraction('roughness') : absent!.roughness[0];
  const limits = given(reader, absent, 'limits') ? reader.numbers('limits') : absent!.limits;
  for (let k = 0; k < 6; k++) target.limits[row * 6 + k] = limits[k];
  target.checkerSize[row] = reader.has('checkerboard') ? reader.number('checkerboard') : 0;
  target.textureRepeat[row] = given(reader, absent, 'tex_rep') ? (reader.number('tex_rep') === 1 ? 1 : 0) : absent!.textureRepeat[0];
  target.textureScale[row] = given(reader, absent, 'tex_coef') ? reader.number('tex_coef') : absent!.textureScale[0];
  target.noiseMode[row] = given(reader, absent, 'pnoise') ? reader.number('pnoise') : absent!.noiseMode[0];
  target.noiseFrequency[row] = given(reader, absent, 'pnoise_freq') ? reader.number('pnoise_freq') : absent!.noiseFrequency[0];
  target.noiseOctaves[row] = given(reader, absent, 'pnoise_octave') ? reader.number('pnoise_octave') : absent!.noiseOctaves[0];
  target.noisePersistence[row] = given(reader, absent, 'pnoise_pers') ? reader.number('pnoise_pers') : absent!.noisePersistence[0];
  // Only a mesh has vertex normals to interpolate (on another shape the key is warned of and has no effect).
  target.smooth[row] = shape === MESH && (given(reader, absent, 'smooth') ? reader.number('smooth') === 1 : absent!.smooth[0] === 1) ? 1 : 0;
}

/** Copies what `readItemKeys` writes from row `from` of `source` to row `to` of `target`. */
export function copyItemKeys(source: SceneItems, from: number, target: SceneItems, to: number): void {
  target.shape[to] = source.shape[from];
  target.radius[to] = source.radius[from];
  for (let k = 0; k < 3; k++) {
    target.color[to * 3 + k] = source.color[from * 3 + k];
    target.color2[to * 3 + k] = source.color2[from * 3 + k];
    target.colourKey[to * 3 + k] = source.colourKey[from * 3 + k];
  }
  target.hasColourKey[to] = source.hasColourKey[from];
  target.reflect[to] = source.reflect[from];
  target.opacity[to] = source.opacity[from];
  target.brightness[to] = source.brightness[from];
  target.intensity[to] = source.intensity[from];
  target.refractIndex[to] = source.refractIndex[from];
  for (let k = 0; k < 3; k++) target.emission[to * 3 + k] = source.emission[from * 3 + k];
  target.emissionPower[to] = source.emissionPower[from];
  target.roughness[to] = source.roughness[from];
  for (let k = 0; k < 6; k++) target.limits[to * 6 + k] = source.limits[from * 6 + k];
  target.checkerSize[to] = source.checkerSize[from];
  target.textureRepeat[to] = source.textureRepeat[from];
  target.textureScale[to] = source.textureScale[from];
  target.noiseMode[to] = source.noiseMode[from];
  target.noiseFrequency[to] = source.noiseFrequency[from];
  target.noiseOctaves[to] = source.noiseOctaves[from];
  target.noisePersistence[to] = source.noisePersistence[from];
  target.smooth[to] = source.smooth[from];
}
