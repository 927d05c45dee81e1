/**
 * What an item block's keys give, as one row of the scene's item columns: read through the key
 * table, or copied from another row (a cached template, a group's copy).
 */

import { SHAPE_TYPES } from './keys.ts';
import { newSceneItems, type SceneItems, type Vec3 } from './scene-graph.ts';
import { BlockReader } from './block-reader.ts';
import { keyIdsOf, type KeyId } from './ast.ts';
import { itemPlacement } from './placement.ts';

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

/** The item keys `readItemKeys` and the template gathering read, by key id. */
const itemKeyIds = keyIdsOf('item');
const idOf = (key: string): KeyId => itemKeyIds.get(key)!;
export const ITEM_KEY = {
  type: idOf('type'), radius: idOf('radius'), color: idOf('color'), color2: idOf('color2'), texCut: idOf('tex_cut'),
  texColourCut: idOf('tex_color_cut'), reflect: idOf('reflect'), opacity: idOf('opacity'), brightness: idOf('brightness'),
  intensity: idOf('intensity'), refractIndex: idOf('refract_index'), emit: idOf('emit'), emitPower: idOf('emit_power'),
  roughness: idOf('roughness'), limits: idOf('limits'), checkerboard: idOf('checkerboard'), texRep: idOf('tex_rep'),
  texCoef: idOf('tex_coef'), pnoise: idOf('pnoise'), pnoiseFreq: idOf('pnoise_freq'), pnoiseOctave: idOf('pnoise_octave'),
  pnoisePers: idOf('pnoise_pers'), smooth: idOf('smooth'), coords: idOf('coords'), rot: idOf('rot'), scale: idOf('scale'),
  groupId: idOf('group_id'), portalId: idOf('portal_id'), tex: idOf('tex'), mesh: idOf('mesh'),
} as const;
const K = ITEM_KEY;

/** Whether the block gives key `id`, or the table's default is to be read (no `absent` row). */
function given(reader: BlockReader, absent: SceneItems | null, id: KeyId): boolean {
  return absent === null || reader.given(id);
}

/**
 * Writes what an item's keys give (all but its transforms, texture, partner and origin) as row
 * `row` of `target`; keys the block does not give are copied from row 0 of `absent` (or, when it
 * is null, read from the table's defaults).
 */
export function readItemKeys(reader: BlockReader, shape: number, mentions: number, absent: SceneItems | null, target: SceneItems, row: number): void {
  target.shape[row] = shape;
  target.radius[row] = given(reader, absent, K.radius) ? reader.valueOf(K.radius) : absent!.radius[0];
  const ownColour = given(reader, absent, K.color);
  const ownColour2 = reader.given(K.color2);
  const cutsColour = mentions & Mentions.TextureCut && reader.valueOf(K.texCut) === 1 && mentions & Mentions.TextureColourCut;
  for (let k = 0; k < 3; k++) {
    const channel = ownColour ? reader.valueOf(K.color, k) / 255 : absent!.color[k];
    target.color[row * 3 + k] = channel;
    target.color2[row * 3 + k] = ownColour2 ? reader.valueOf(K.color2, k) / 255 : 1 - channel;
    target.colourKey[row * 3 + k] = cutsColour ? reader.valueOf(K.texColourCut, k) : 0;
  }
  target.hasColourKey[row] = cutsColour ? 1 : 0;
  target.reflect[row] = given(reader, absent, K.reflect) ? reader.valueOf(K.reflect) / 100 : absent!.reflect[0];
  target.opacity[row] = given(reader, absent, K.opacity) ? reader.valueOf(K.opacity) / 100 : absent!.opacity[0];
  target.brightness[row] = given(reader, absent, K.brightness) ? reader.valueOf(K.brightness) / 100 : absent!.brightness[0];
  target.intensity[row] = given(reader, absent, K.intensity) ? reader.valueOf(K.intensity) / 100 : absent!.intensity[0];
  target.refractIndex[row] = mentions & Mentions.RefractIndex ? reader.valueOf(K.refractIndex) : 0;
  // An item emits only where it gives emit; emit_power alone is warned of and has no effect.
  const emits = reader.given(K.emit);
  for (let k = 0; k < 3; k++) target.emission[row * 3 + k] = emits ? reader.valueOf(K.emit, k) / 255 : 0;
  target.emissionPower[row] = emits ? reader.valueOf(K.emitPower) : 0;
  target.roughness[row] = given(reader, absent, K.roughness) ? reader.valueOf(K.roughness) / 100 : absent!.roughness[0];
  const ownLimits = given(reader, absent, K.limits);
  for (let k = 0; k < 6; k++) target.limits[row * 6 + k] = ownLimits ? reader.valueOf(K.limits, k) : absent!.limits[k];
  target.checkerSize[row] = reader.given(K.checkerboard) ? reader.valueOf(K.checkerboard) : 0;
  target.textureRepeat[row] = given(reader, absent, K.texRep) ? (reader.valueOf(K.texRep) === 1 ? 1 : 0) : absent!.textureRepeat[0];
  target.textureScale[row] = given(reader, absent, K.texCoef) ? reader.valueOf(K.texCoef) : absent!.textureScale[0];
  target.noiseMode[row] = given(reader, absent, K.pnoise) ? reader.valueOf(K.pnoise) : absent!.noiseMode[0];
  target.noiseFrequency[row] = given(reader, absent, K.pnoiseFreq) ? reader.valueOf(K.pnoiseFreq) : absent!.noiseFrequency[0];
  target.noiseOctaves[row] = given(reader, absent, K.pnoiseOctave) ? reader.valueOf(K.pnoiseOctave) : absent!.noiseOctaves[0];
  target.noisePersistence[row] = given(reader, absent, K.pnoisePers) ? reader.valueOf(K.pnoisePers) : absent!.noisePersistence[0];
  // Only a mesh has vertex normals to interpolate (on another shape the key is warned of and has no effect).
  target.smooth[row] = shape === MESH && (given(reader, absent, K.smooth) ? reader.valueOf(K.smooth) === 1 : absent!.smooth[0] === 1) ? 1 : 0;
}

/** Scratch of `readItemPlacement`: the coords and rot an item gives. */
const givenCoords = [0, 0, 0];
const givenRot = [0, 0, 0];

/** Writes the item's local transform (`coords`, `rot`, `scale`; `absent`'s where it gives none) into `out`. */
export function readItemPlacement(reader: BlockReader, absent: { readonly coords: Vec3; readonly rot: Vec3 }, out: Float64Array): void {
  const coords = reader.given(K.coords) ? readVec3(reader, K.coords, givenCoords) : absent.coords;
  const rot = reader.given(K.rot) ? readVec3(reader, K.rot, givenRot) : absent.rot;
  itemPlacement(out, coords, rot, reader.given(K.scale) ? reader.valueOf(K.scale) : 1);
}

function readVec3(reader: BlockReader, id: KeyId, out: number[]): Vec3 {
  for (let k = 0; k < 3; k++) out[k] = reader.valueOf(id, k);
  return out as unknown as Vec3;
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
