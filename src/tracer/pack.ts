/**
 * Packs a scene graph into one buffer in the layout of `layout.ts`: what the tracer reads per ray,
 * and what crosses to workers (a transferable or shared buffer; no classes, no closures).
 */

import type { Scene, SceneItem, ShapeType } from '../scene-lang/index.ts';
import { MAX_TREE_RAYS, bufferSize } from '../scene-lang/index.ts';
import { buildBvh } from './bvh.ts';
import {
  HEADER_FIELDS,
  Header,
  ITEM_STRIDE,
  ItemField,
  LATTICE_BYTES,
  LIGHT_STRIDE,
  LightField,
  NODE_STRIDE,
  PAIR_STRIDE,
  PairField,
  PairKind,
  ShapeTag,
  TEXTURE_STRIDE,
  TextureField,
} from './layout.ts';
import type { PackedScene } from './packed-scene.ts';
import { LATTICE_HASH } from './perlin.ts';

const TAG_OF_SHAPE: Record<ShapeType, ShapeTag> = {
  plane: ShapeTag.Plane,
  sphere: ShapeTag.Sphere,
  cylinder: ShapeTag.Cylinder,
  cone: ShapeTag.Cone,
  portal: ShapeTag.Portal,
};

/** Gives the buffer and the (8-aligned) offset to write a scene of `byteLength` bytes at. */
export type SceneAllocator = (byteLength: number) => { buffer: ArrayBuffer | SharedArrayBuffer; byteOffset: number };

export interface PackOptions {
  /** Where to write the scene: by default a new ArrayBuffer of its length. */
  readonly allocate?: SceneAllocator;
  /**
   * False lists every item as unbounded, so each ray tests them all in drawn order: the plain
   * loop that tests hold the hierarchy against. Default true.
   */
  readonly hierarchy?: boolean;
}

const newBuffer: SceneAllocator = (byteLength) => ({ buffer: new ArrayBuffer(byteLength), byteOffset: 0 });

/** Rounds a byte count up to the 8-byte boundary every section starts on. */
const align8 = (bytes: number) => Math.ceil(bytes / 8) * 8;
/** The pairs start on a 16-byte boundary too, where the kernel's vector loads are aligned. */
const align16 = (bytes: number) => Math.ceil(bytes / 16) * 16;

/** Writes a column-major 4×4 affine matrix as row-major 3×4 at `out[at]`. */
function writeAffineRows(out: Float64Array, at: number, m: Float64Array): void {
  for (let row = 0; row < 3; row++) {
    for (let col = 0; col < 4; col++) out[at + row * 4 + col] = m[col * 4 + row];
  }
}

/**
 * The scale of an affine matrix that only rotates, translates and scales uniformly (its columns
 * orthogonal and of one length), or 0 for any other.
 */
function uniformScale(m: Float64Array): number {
  const length = Math.sqrt(columnDot(m, 0, 0));
  const tolerance = 1e-12 * length * length;
  const same = Math.abs(columnDot(m, 1, 1) - length * length) <= tolerance && Math.abs(columnDot(m, 2, 2) - length * length) <= tolerance;
  const orthogonal =
    Math.abs(columnDot(m, 0, 1)) <= tolerance && Math.abs(columnDot(m, 1, 2)) <= tolerance && Math.abs(columnDot(m, 0, 2)) <= tolerance;
  return same && orthogonal ? length : 0;
}

/** The dot product of columns a and b of a column-major 4×4 matrix (their xyz parts). */
function columnDot(m: Float64Array, a: number, b: number): number {
  return m[a * 4] * m[b * 4] + m[a * 4 + 1] * m[b * 4 + 1] + m[a * 4 + 2] * m[b * 4 + 2];
}

/** Bits 0, 1, 2 set where the item's limits cut the x, y, z axis (min < max). */
function limitAxes(item: SceneItem): number {
  let axes = 0;
  for (let axis = 0; axis < 3; axis++) if (item.limits[axis * 2] < item.limits[axis * 2 + 1]) axes |= 1 << axis;
  return axes;
}

/** Scratch for `worldBox`: the object box, [min, max] per axis. */
const objectBox = new Float64Array(6);

/**
 * Writes the world box of `item` (min xyz, max xyz) into `out` and returns true, or returns false
 * when the item is unbounded: its object box's eight corners go through worldFromObject.
 */
function worldBox(item: SceneItem, out: Float64Array): boolean {
  const r = item.radius;
  const box = objectBox;
  // The shape's own extent per axis, Infinity where it has none.
  const flat = item.shape === 'plane' || item.shape === 'portal';
  const round = item.shape === 'sphere' || item.shape === 'cylinder';
  const reachX = round ? r : item.shape === 'portal' ? r : Infinity;
  const reachY = round ? r : item.shape === 'portal' ? r / Math.SQRT2 : Infinity;
  const reachZ = item.shape === 'sphere' ? r : flat ? 0 : Infinity;
  box[0] = -reachX; box[1] = reachX;
  box[2] = -reachY; box[3] = reachY;
  box[4] = -reachZ; box[5] = reachZ;
  // Limits cut the extent; for a cone, cut z bounds its radius too (√k·|z|).
  const limits = item.limits;
  for (let axis = 0; axis < 3; axis++) {
    const min = limits[axis * 2], max = limits[axis * 2 + 1];
    if (!(min < max)) continue;
    if (min > box[axis * 2]) box[axis * 2] = min;
    if (max < box[axis * 2 + 1]) box[axis * 2 + 1] = max;
  }
  if (item.shape === 'cone' && Number.isFinite(box[4]) && Number.isFinite(box[5])) {
    const reach = Math.sqrt(Math.max(0, r)) * Math.max(Math.abs(box[4]), Math.abs(box[5]));
    box[0] = Math.max(box[0], -reach);
    box[1] = Math.min(box[1], reach);
    box[2] = Math.max(box[2], -reach);
    box[3] = Math.min(box[3], reach);
  }
  for (let k = 0; k < 6; k++) if (!Number.isFinite(box[k])) return false;
  const m = item.worldFromObject;
  for (let axis = 0; axis < 3; axis++) {
    out[axis] = Infinity;
    out[axis + 3] = -Infinity;
  }
  for (let corner = 0; corner < 8; corner++) {
    const x = box[corner & 1 ? 1 : 0];
    const y = box[corner & 2 ? 3 : 2];
    const z = box[corner & 4 ? 5 : 4];
    for (let row = 0; row < 3; row++) {
      const v = m[row] * x + m[4 + row] * y + m[8 + row] * z + m[12 + row];
      if (v < out[row]) out[row] = v;
      if (v > out[row + 3]) out[row + 3] = v;
    }
  }
  // Widen by a hair so that hits exactly on a box face (a flat portal, say) are never culled.
  for (let axis = 0; axis < 3; axis++) {
    const pad = 1e-7 * Math.max(1, Math.abs(out[axis]), Math.abs(out[axis + 3]));
    out[axis] -= pad;
    out[axis + 3] += pad;
  }
  return true;
}

/**
 * A texture as the tracer sees it for one item: the item's colour key, when it has one, is baked
 * in as alpha 0, so items sharing an image but not a key get copies of their own.
 */
interface TextureVariant {
  readonly image: Scene['textures'][number]['image'];
  readonly colourKey: SceneItem['colourKey'];
}

const sameKey = (a: SceneItem['colourKey'], b: SceneItem['colourKey']) =>
  a === b || (a !== null && b !== null && a.every((c, i) => c === b[i]));

export function packScene(scene: Scene, options: PackOptions = {}): PackedScene {
  const items = scene.items;
  const { allocate = newBuffer, hierarchy = true } = options;
  let bvh = buildBvh(items.length, hierarchy ? (i, out) => worldBox(items[i], out) : () => false);
  // A hierarchy of one leaf (a few bounded items) saves less than its box test costs every ray:
  // its items join the unbounded ones, where the kernel pairs them. Which list holds an item
  // changes no hit, only the order of the tests.
  if (bvh.nodes.length === NODE_STRIDE) bvh = buildBvh(items.length, () => false);

  // One texture variant per (image, colour key) pair actually used.
  const variants: TextureVariant[] = [];
  const variantOf = new Int32Array(items.length).fill(-1);
  items.forEach((item, i) => {
    if (item.texture < 0) return;
    const image = scene.textures[item.texture].image;
    let found = variants.findIndex((v) => v.image === image && sameKey(v.colourKey, item.colourKey));
    if (found < 0) found = variants.push({ image, colourKey: item.colourKey }) - 1;
    variantOf[i] = found;
  });
  let texelCount = 0;
  for (const v of variants) texelCount += v.image.width * v.image.height;
  const variantHasHoles = variants.map(textureHasHoles);
  const holesOf = (i: number) => variantOf[i] >= 0 && variantHasHoles[variantOf[i]];
  const { pairs, unpaired } = pairUnbounded(items, bvh.unbounded, holesOf);

  // Section offsets, in bytes from the scene's start.
  const lightsAt = HEADER_FIELDS * 8;
  const itemsAt = lightsAt + scene.lights.length * LIGHT_STRIDE * 8;
  const nodesAt = itemsAt + items.length * ITEM_STRIDE * 8;
  const leavesAt = nodesAt + bvh.nodes.length * 8;
  const unboundedAt = align8(leavesAt + bvh.leaves.length * 4);
  const pairsAt = align16(unboundedAt + bvh.unbounded.length * 4);
  const unpairedAt = pairsAt + pairs.length * PAIR_STRIDE * 8;
  const texturesAt = align8(unpairedAt + unpaired.length * 4);
  const latticeAt = texturesAt + variants.length * TEXTURE_STRIDE * 8;
  const texelsAt = latticeAt + LATTICE_BYTES;
  const byteLength = align8(texelsAt + texelCount * 4);

  const { buffer, byteOffset } = allocate(byteLength);
  const f64 = (at: number, count: number) => new Float64Array(buffer, byteOffset + at, count);
  const i32 = (at: number, count: number) => new Int32Array(buffer, byteOffset + at, count);

  const header = f64(0, HEADER_FIELDS);
  const size = bufferSize(scene);
  header[Header.Width] = scene.width;
  header[Header.Height] = scene.height;
  header[Header.BufferWidth] = size.width;
  header[Header.BufferHeight] = size.height;
  header[Header.Supersample] = scene.supersample;
  header[Header.RandomRays] = scene.randomRays;
  header[Header.Distscreen] = scene.distscreen;
  header[Header.MaxBounces] = scene.maxBounces;
  header.set(scene.ambient, Header.Ambient);
  header.set(scene.eye.position, Header.EyePosition);
  const rotation = scene.eye.worldFromCamera;
  for (let row = 0; row < 3; row++) {
    for (let col = 0; col < 3; col++) header[Header.EyeRotation + row * 3 + col] = rotation[col * 4 + row];
  }
  header[Header.Seed] = scene.seed;
  header[Header.LightCount] = scene.lights.length;
  header[Header.ItemCount] = items.length;
  header[Header.NodeCount] = bvh.nodes.length / NODE_STRIDE;
  header[Header.LeafItemCount] = bvh.leaves.length;
  header[Header.UnboundedCount] = bvh.unbounded.length;
  header[Header.TextureCount] = variants.length;
  header[Header.TexelBytes] = texelCount * 4;
  header[Header.LightsAt] = lightsAt;
  header[Header.ItemsAt] = itemsAt;
  header[Header.NodesAt] = nodesAt;
  header[Header.LeavesAt] = leavesAt;
  header[Header.UnboundedAt] = unboundedAt;
  header[Header.TexturesAt] = texturesAt;
  header[Header.LatticeAt] = latticeAt;
  header[Header.TexelsAt] = texelsAt;
  header[Header.ByteLength] = byteLength;
  header[Header.RayTreeLimit] = MAX_TREE_RAYS;
  header[Header.PairCount] = pairs.length;
  header[Header.UnpairedCount] = unpaired.length;
  header[Header.PairsAt] = pairsAt;
  header[Header.UnpairedAt] = unpairedAt;

  const lights = f64(lightsAt, scene.lights.length * LIGHT_STRIDE);
  scene.lights.forEach((light, i) => {
    lights.set(light.position, i * LIGHT_STRIDE + LightField.Position);
    lights.set(light.color, i * LIGHT_STRIDE + LightField.Color);
  });

  f64(nodesAt, bvh.nodes.length).set(bvh.nodes);
  i32(leavesAt, bvh.leaves.length).set(bvh.leaves);
  i32(unboundedAt, bvh.unbounded.length).set(bvh.unbounded);
  new Uint8Array(buffer, byteOffset + latticeAt, LATTICE_BYTES).set(LATTICE_HASH);

  const texels = new Uint8Array(buffer, byteOffset + texelsAt, texelCount * 4);
  const textureRecords = f64(texturesAt, variants.length * TEXTURE_STRIDE);
  let firstTexel = 0;
  variants.forEach(({ image, colourKey }, i) => {
    const count = image.width * image.height;
    texels.set(image.rgba.subarray(0, count * 4), firstTexel * 4);
    for (let t = firstTexel * 4; t < (firstTexel + count) * 4; t += 4) {
      if (colourKey && texels[t] === colourKey[0] && texels[t + 1] === colourKey[1] && texels[t + 2] === colourKey[2]) {
        texels[t + 3] = 0;
      }
    }
    textureRecords[i * TEXTURE_STRIDE + TextureField.FirstTexel] = firstTexel;
    textureRecords[i * TEXTURE_STRIDE + TextureField.Width] = image.width;
    textureRecords[i * TEXTURE_STRIDE + TextureField.Height] = image.height;
    firstTexel += count;
  });

  const records = f64(itemsAt, items.length * ITEM_STRIDE);
  for (let i = 0; i < items.length; i++) {
    const item = items[i];
    const at = i * ITEM_STRIDE;
    const shape = TAG_OF_SHAPE[item.shape];
    const axes = limitAxes(item);
    const variant = variantOf[i];
    const holes = holesOf(i);
    records[at + ItemField.Shape] = shape;
    writeAffineRows(records, at + ItemField.ObjectFromWorld, item.objectFromWorld);
    records[at + ItemField.RadiusSquared] = item.radius * item.radius;
    records[at + ItemField.Radius] = item.radius;
    records[at + ItemField.LimitAxes] = axes;
    for (let k = 0; k < 6; k++) records[at + ItemField.Limits + k] = item.limits[k];
    records[at + ItemField.TextureHasHoles] = holes ? 1 : 0;
    const scale = shape === ShapeTag.Sphere && axes === 0 && !holes ? uniformScale(item.worldFromObject) : 0;
    if (scale > 0) {
      const m = item.worldFromObject;
      records[at + ItemField.WorldSphere] = 1;
      records[at + ItemField.WorldCentre] = m[12];
      records[at + ItemField.WorldCentre + 1] = m[13];
      records[at + ItemField.WorldCentre + 2] = m[14];
      records[at + ItemField.WorldRadiusSquared] = (item.radius * scale) ** 2;
    }
    writeAffineRows(records, at + ItemField.WorldFromObject, item.worldFromObject);
    records[at + ItemField.Color] = item.color[0];
    records[at + ItemField.Color + 1] = item.color[1];
    records[at + ItemField.Color + 2] = item.color[2];
    records[at + ItemField.Color2] = item.color2[0];
    records[at + ItemField.Color2 + 1] = item.color2[1];
    records[at + ItemField.Color2 + 2] = item.color2[2];
    records[at + ItemField.Reflect] = item.reflect;
    records[at + ItemField.Opacity] = item.opacity;
    records[at + ItemField.Brightness] = item.brightness;
    records[at + ItemField.Intensity] = item.intensity;
    records[at + ItemField.CheckerSize] = item.checkerSize;
    records[at + ItemField.Texture] = variant;
    records[at + ItemField.TextureRepeat] = item.textureRepeat ? 1 : 0;
    records[at + ItemField.TextureScale] = item.textureScale;
    records[at + ItemField.NoiseMode] = item.noise.mode;
    records[at + ItemField.NoiseFrequency] = item.noise.frequency;
    records[at + ItemField.NoiseOctaves] = item.noise.octaves;
    records[at + ItemField.NoisePersistence] = item.noise.persistence;
    records[at + ItemField.PortalPartner] = item.portalPartner;
  }

  const pairRecords = f64(pairsAt, pairs.length * PAIR_STRIDE);
  pairs.forEach(({ kind, first, second }, p) => {
    const at = p * PAIR_STRIDE;
    [first, second].forEach((item, lane) => {
      const record = item * ITEM_STRIDE;
      const field = (f: PairField, offset = 0) => at + (f + offset) * 2 + lane;
      pairRecords[field(PairField.Kind)] = kind;
      pairRecords[field(PairField.Item)] = item;
      for (let k = 0; k < 12; k++) pairRecords[field(PairField.ObjectFromWorld, k)] = records[record + ItemField.ObjectFromWorld + k];
      const radiusSquared = kind === PairKind.WorldSphere ? ItemField.WorldRadiusSquared : ItemField.RadiusSquared;
      pairRecords[field(PairField.RadiusSquared)] = records[record + radiusSquared];
      for (let k = 0; k < 3; k++) pairRecords[field(PairField.WorldCentre, k)] = records[record + ItemField.WorldCentre + k];
    });
  });
  i32(unpairedAt, unpaired.length).set(unpaired);
  return { buffer, byteOffset, byteLength };
}

/** Whether a texture variant has a texel of alpha 0, its colour key counted as alpha 0. */
function textureHasHoles({ image, colourKey }: TextureVariant): boolean {
  const rgba = image.rgba;
  for (let t = 0; t < image.width * image.height * 4; t += 4) {
    if (rgba[t + 3] === 0) return true;
    if (colourKey && rgba[t] === colourKey[0] && rgba[t + 1] === colourKey[1] && rgba[t + 2] === colourKey[2]) return true;
  }
  return false;
}

interface UnboundedPair {
  readonly kind: PairKind;
  readonly first: number;
  readonly second: number;
}

/**
 * Splits the unbounded items into pairs of one kind, which the kernel tests two at a time, and
 * the rest (other shapes, items with limits or texture holes, a kind's odd one out), in drawn
 * order. A nearest hit is the nearest root with ties to the first drawn, and an any-hit query a
 * yes or no, whatever order the items are tested in: so items may be regrouped freely.
 */
function pairUnbounded(
  items: readonly SceneItem[],
  unbounded: Int32Array,
  holesOf: (i: number) => boolean,
): { pairs: UnboundedPair[]; unpaired: Int32Array } {
  const byKind = new Map<PairKind, number[]>();
  const unpaired: number[] = [];
  for (const i of unbounded) {
    const item = items[i];
    let kind: PairKind | null = null;
    if (limitAxes(item) === 0 && !holesOf(i)) {
      if (item.shape === 'plane') kind = PairKind.Plane;
      else if (item.shape === 'cylinder') kind = PairKind.Cylinder;
      else if (item.shape === 'sphere' && uniformScale(item.worldFromObject) > 0) kind = PairKind.WorldSphere;
    }
    if (kind === null) unpaired.push(i);
    else if (byKind.has(kind)) byKind.get(kind)!.push(i);
    else byKind.set(kind, [i]);
  }
  const pairs: UnboundedPair[] = [];
  for (const [kind, members] of byKind) {
    for (let k = 0; k + 1 < members.length; k += 2) pairs.push({ kind, first: members[k], second: members[k + 1] });
    if (members.length % 2 === 1) unpaired.push(members[members.length - 1]);
  }
  unpaired.sort((a, b) => a - b);
  return { pairs, unpaired: Int32Array.from(unpaired) };
}
