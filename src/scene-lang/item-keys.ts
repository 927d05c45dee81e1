/**
 * What an item block's keys give, as one row of the scene's item columns: read through the key
 * table, or copied from another row (a cached template, a group's copy).
 */

import { KEYS, SHAPE_TYPES, keysOf } from './keys.ts';
import type { SceneItems, Vec3 } from './scene-graph.ts';
import { defaultsOf } from './block-reader.ts';
import { EntryFlag, ParsedBlock, keyIdOf, type Block } from './ast.ts';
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

/** An item key's slot: its id less the first item key's (the item keys lie together in the table). */
const FIRST_ITEM_KEY = KEYS.findIndex((spec) => spec.block === 'item');
const ITEM_KEY_COUNT = keysOf('item').length;
if (KEYS.slice(FIRST_ITEM_KEY, FIRST_ITEM_KEY + ITEM_KEY_COUNT).some((spec) => spec.block !== 'item') || ITEM_KEY_COUNT > 31) {
  throw new Error('the item keys must lie together in the key table, and fit the bits of a 32-bit mask');
}
/** Numbers a slot holds: the most any item key takes (`limits`). */
const SLOT_WIDTH = 6;
const slotOf = (key: string): number => keyIdOf('item', key) - FIRST_ITEM_KEY;

/** The item keys an item's row is read from, by slot (bit `1 << slot` of `ItemBlockScan.given`). */
export const ITEM_SLOT = {
  type: slotOf('type'), radius: slotOf('radius'), color: slotOf('color'), color2: slotOf('color2'), texCut: slotOf('tex_cut'),
  texColourCut: slotOf('tex_color_cut'), reflect: slotOf('reflect'), opacity: slotOf('opacity'), brightness: slotOf('brightness'),
  intensity: slotOf('intensity'), refractIndex: slotOf('refract_index'), emit: slotOf('emit'), emitPower: slotOf('emit_power'),
  roughness: slotOf('roughness'), limits: slotOf('limits'), checkerboard: slotOf('checkerboard'), texRep: slotOf('tex_rep'),
  texCoef: slotOf('tex_coef'), pnoise: slotOf('pnoise'), pnoiseFreq: slotOf('pnoise_freq'), pnoiseOctave: slotOf('pnoise_octave'),
  pnoisePers: slotOf('pnoise_pers'), smooth: slotOf('smooth'), coords: slotOf('coords'), rot: slotOf('rot'), scale: slotOf('scale'),
  groupId: slotOf('group_id'), portalId: slotOf('portal_id'), tex: slotOf('tex'), mesh: slotOf('mesh'),
} as const;
const S = ITEM_SLOT;
/** Each slot's first number in `ItemBlockScan.values`. */
const R = S.radius * SLOT_WIDTH, C = S.color * SLOT_WIDTH, C2 = S.color2 * SLOT_WIDTH, CUT = S.texCut * SLOT_WIDTH;
const CUT_COLOUR = S.texColourCut * SLOT_WIDTH, REFLECT = S.reflect * SLOT_WIDTH, OPACITY = S.opacity * SLOT_WIDTH;
const BRIGHTNESS = S.brightness * SLOT_WIDTH, INTENSITY = S.intensity * SLOT_WIDTH, REFRACT = S.refractIndex * SLOT_WIDTH;
const EMIT = S.emit * SLOT_WIDTH, EMIT_POWER = S.emitPower * SLOT_WIDTH, ROUGHNESS = S.roughness * SLOT_WIDTH;
const LIMITS = S.limits * SLOT_WIDTH, CHECKER = S.checkerboard * SLOT_WIDTH, TEX_REP = S.texRep * SLOT_WIDTH;
const TEX_COEF = S.texCoef * SLOT_WIDTH, NOISE = S.pnoise * SLOT_WIDTH, NOISE_FREQ = S.pnoiseFreq * SLOT_WIDTH;
const NOISE_OCTAVES = S.pnoiseOctave * SLOT_WIDTH, NOISE_PERS = S.pnoisePers * SLOT_WIDTH, SMOOTH = S.smooth * SLOT_WIDTH;
const COORDS = S.coords * SLOT_WIDTH, ROT = S.rot * SLOT_WIDTH, SCALE = S.scale * SLOT_WIDTH;
const GROUP = S.groupId * SLOT_WIDTH, PORTAL_ID = S.portalId * SLOT_WIDTH;
const bit = (slot: number) => 1 << slot;

/**
 * The table's defaults of the item keys, slot by slot, as the numbers they parse to; 0 for a key
 * without one (which is read only where the block gives it).
 */
const DEFAULT_VALUES = new Float64Array(ITEM_KEY_COUNT * SLOT_WIDTH);
for (let slot = 0; slot < ITEM_KEY_COUNT; slot++) {
  const id = FIRST_ITEM_KEY + slot;
  if (KEYS[id].defaultText != null) defaultsOf(id).forEach((n, k) => (DEFAULT_VALUES[slot * SLOT_WIDTH + k] = n));
}

// Module-level copies of imported bindings the loops read (a per-file TypeScript loader turns each
// read of an import into a getter call).
const VALID = EntryFlag.Valid;
const Parsed = ParsedBlock;

/**
 * One item block's keys as the row of the item columns reads them: which keys the block gives (its
 * last valid entry of each), their numbers (the table's default for a key it does not give) and its
 * type. One scan is pointed at block after block, in one pass over each block's entry rows, so a
 * compile of many items makes nothing per item.
 */
export class ItemBlockScan {
  /** Bit `1 << slot` (see `ITEM_SLOT`) for each key the block gives a valid entry of. */
  given = 0;
  /** The shape's name (`type`), or null when the block gives none. */
  shapeName: string | null = null;
  /** Per slot, `SLOT_WIDTH` numbers: the last valid entry's, else the table's default. */
  private readonly values = new Float64Array(DEFAULT_VALUES);

  /** Reads `block`, an item block, in place of the block read before. */
  read(block: Block): this {
    const values = this.values;
    // Only the slots the last block gave differ from the defaults.
    for (let slot = 0, given = this.given; given !== 0; slot++, given >>>= 1) {
      if (given & 1) for (let k = slot * SLOT_WIDTH; k < slot * SLOT_WIDTH + SLOT_WIDTH; k++) values[k] = DEFAULT_VALUES[k];
    }
    this.given = 0;
    this.shapeName = null;
    if (block instanceof Parsed) {
      const { columns, firstEntry, entryCount } = block;
      const { keyId, flags, firstNumber, numberCount, numbers } = columns;
      // Later entries over earlier ones: the last valid entry counts.
      for (let row = firstEntry; row < firstEntry + entryCount; row++) {
        const id = keyId[row];
        if (id < 0 || (flags[row] & VALID) === 0) continue;
        const slot = id - FIRST_ITEM_KEY;
        this.given |= 1 << slot;
        const from = firstNumber[row];
        const count = numberCount[row];
        for (let k = 0; k < count; k++) values[slot * SLOT_WIDTH + k] = numbers[from + k];
        if (slot === S.type) this.shapeName = columns.strings[columns.textIndex[row]];
      }
      return this;
    }
    for (const entry of block.entries) {
      const id = keyIdOf('item', entry.key);
      if (id < 0 || !entry.valid) continue;
      const slot = id - FIRST_ITEM_KEY;
      this.given |= 1 << slot;
      entry.numbers.forEach((n, k) => (values[slot * SLOT_WIDTH + k] = n));
      if (slot === S.type) this.shapeName = entry.text;
    }
    return this;
  }

  /** Whether the block gives the key of `slot`. */
  gives(slot: number): boolean {
    return (this.given & (1 << slot)) !== 0;
  }

  /** Number `k` of the key of `slot`: the block's last valid entry's, else the table's default. */
  value(slot: number, k = 0): number {
    return this.values[slot * SLOT_WIDTH + k];
  }

  /** The `Mentions` of the keys the block gives. */
  mentions(): number {
    const given = this.given;
    return (
      (given & bit(S.groupId) ? Mentions.GroupId : 0) |
      (given & bit(S.tex) ? Mentions.Texture : 0) |
      (given & bit(S.texCut) ? Mentions.TextureCut : 0) |
      (given & bit(S.texColourCut) ? Mentions.TextureColourCut : 0) |
      (given & bit(S.portalId) ? Mentions.PortalId : 0) |
      (given & bit(S.refractIndex) ? Mentions.RefractIndex : 0) |
      (given & bit(S.mesh) ? Mentions.MeshPath : 0) |
      (given & bit(S.smooth) ? Mentions.Smooth : 0)
    );
  }

  /** `group_id`, or 0 without one. */
  groupId(): number {
    return this.given & bit(S.groupId) ? this.values[GROUP] : 0;
  }

  /** `portal_id`, or 0 without one. */
  portalId(): number {
    return this.given & bit(S.portalId) ? this.values[PORTAL_ID] : 0;
  }

  /**
   * Writes what the item's keys give (all but its transforms, texture, partner and origin) as row
   * `row` of `target`, its shape being `shape`.
   */
  writeRow(shape: number, target: SceneItems, row: number): void {
    const v = this.values;
    const given = this.given;
    target.shape[row] = shape;
    target.radius[row] = v[R];
    const ownColour2 = (given & bit(S.color2)) !== 0;
    const cutsColour = given & bit(S.texCut) && v[CUT] === 1 && given & bit(S.texColourCut);
    for (let k = 0; k < 3; k++) {
      const channel = v[C + k] / 255;
      target.color[row * 3 + k] = channel;
      target.color2[row * 3 + k] = ownColour2 ? v[C2 + k] / 255 : 1 - channel;
      target.colourKey[row * 3 + k] = cutsColour ? v[CUT_COLOUR + k] : 0;
    }
    target.hasColourKey[row] = cutsColour ? 1 : 0;
    target.reflect[row] = v[REFLECT] / 100;
    target.opacity[row] = v[OPACITY] / 100;
    target.brightness[row] = v[BRIGHTNESS] / 100;
    target.intensity[row] = v[INTENSITY] / 100;
    target.refractIndex[row] = given & bit(S.refractIndex) ? v[REFRACT] : 0;
    // An item emits only where it gives emit; emit_power alone is warned of and has no effect.
    const emits = (given & bit(S.emit)) !== 0;
    for (let k = 0; k < 3; k++) target.emission[row * 3 + k] = emits ? v[EMIT + k] / 255 : 0;
    target.emissionPower[row] = emits ? v[EMIT_POWER] : 0;
    target.roughness[row] = v[ROUGHNESS] / 100;
    for (let k = 0; k < 6; k++) target.limits[row * 6 + k] = v[LIMITS + k];
    target.checkerSize[row] = given & bit(S.checkerboard) ? v[CHECKER] : 0;
    target.textureRepeat[row] = v[TEX_REP] === 1 ? 1 : 0;
    target.textureScale[row] = v[TEX_COEF];
    target.noiseMode[row] = v[NOISE];
    target.noiseFrequency[row] = v[NOISE_FREQ];
    target.noiseOctaves[row] = v[NOISE_OCTAVES];
    target.noisePersistence[row] = v[NOISE_PERS];
    // Only a mesh has vertex normals to interpolate (on another shape the key is warned of and has no effect).
    target.smooth[row] = shape === MESH && v[SMOOTH] === 1 ? 1 : 0;
  }

  /** Writes the item's local transform (`coords`, `rot`, `scale`, the table's defaults where it gives none) into `out`. */
  writePlacement(out: Float64Array): void {
    const v = this.values;
    for (let k = 0; k < 3; k++) {
      coords[k] = v[COORDS + k];
      rot[k] = v[ROT + k];
    }
    itemPlacement(out, coords as unknown as Vec3, rot as unknown as Vec3, v[SCALE]);
  }
}

/** Scratch of `writePlacement`: the coords and rot an item gives. */
const coords = [0, 0, 0];
const rot = [0, 0, 0];

/** Copies what `ItemBlockScan.writeRow` writes from row `from` of `source` to row `to` of `target`. */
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
