/**
 * Packs a scene graph into flat typed arrays: the layout the tracer reads per ray, and what
 * crosses to workers (structured-clone or transfer friendly; no classes, no closures).
 */

import type { Scene, SceneItem } from '../scene-lang/scene.ts';
import { ShapeKind, bufferSize } from '../scene-lang/scene.ts';
import { buildBvh } from './bvh.ts';

/** Offsets into one item's record in `PackedScene.items`. */
export const enum ItemField {
  Shape = 0,
  /** objectFromWorld, row-major 3×4 (the last row of an affine matrix is implied). */
  ObjectFromWorld = 1,
  /** worldFromObject, row-major 3×4. */
  WorldFromObject = 13,
  Radius = 25,
  Color = 26,
  Color2 = 29,
  Reflect = 32,
  Opacity = 33,
  Brightness = 34,
  Intensity = 35,
  /** xmin xmax ymin ymax zmin zmax. */
  Limits = 36,
  /** Bit 0, 1, 2: the x, y, z axis is cut by the limits. */
  LimitAxes = 42,
  CheckerSize = 43,
  /** Index into the texture table, or −1. */
  Texture = 44,
  TextureRepeat = 45,
  TextureScale = 46,
  /** 1 when some texel of the item's texture has alpha 0: such hits need a texture lookup. */
  TextureHasHoles = 47,
  NoiseMode = 48,
  NoiseFrequency = 49,
  NoiseOctaves = 50,
  NoisePersistence = 51,
  PortalPartner = 52,
  /** Radius squared, cached (the cone's k is the radius itself; this is r² for the others). */
  RadiusSquared = 53,
  /**
   * 1 for a sphere that can be hit in world space: its transform keeps shapes (rotation,
   * translation, uniform scale) and it has no limits and no texture holes.
   */
  WorldSphere = 54,
  /** Its centre and radius² in world space, when WorldSphere is 1. */
  WorldCentre = 55,
  WorldRadiusSquared = 58,
}
export const ITEM_STRIDE = 59;

/** Offsets into `PackedScene.globals`. */
export const enum GlobalField {
  Width = 0,
  Height = 1,
  BufferWidth = 2,
  BufferHeight = 3,
  Supersample = 4,
  RandomRays = 5,
  Distscreen = 6,
  MaxBounces = 7,
  Ambient = 8,
  EyePosition = 11,
  /** worldFromCamera rotation, row-major 3×3. */
  EyeRotation = 14,
  Seed = 23,
  LightCount = 24,
  ItemCount = 25,
}
export const GLOBAL_COUNT = 26;

/** Offsets into one light's record. */
export const LIGHT_STRIDE = 6;

/** Offsets into one texture's record in `PackedScene.textureInfo`: texel offset, width, height. */
export const TEXTURE_STRIDE = 3;

export interface PackedScene {
  readonly globals: Float64Array;
  /** `LIGHT_STRIDE` numbers per light: position, colour. */
  readonly lights: Float64Array;
  /** `ITEM_STRIDE` numbers per drawn item, fields as in `ItemField`. */
  readonly items: Float64Array;
  /** `TEXTURE_STRIDE` integers per texture: offset into `texels` (in texels), width, height. */
  readonly textureInfo: Int32Array;
  /** Every texture's RGBA texels, one after another. */
  readonly texels: Uint8Array;
  /** The hierarchy over bounded items (see bvh.ts): nodes, leaf item offsets, unbounded item offsets. */
  readonly bvhNodes: Float64Array;
  readonly bvhItems: Int32Array;
  readonly unboundedItems: Int32Array;
}

/** Copies a column-major 4×4 affine matrix into `out` as row-major 3×4. */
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
  const column = (c: number) => [m[c * 4], m[c * 4 + 1], m[c * 4 + 2]];
  const [x, y, z] = [column(0), column(1), column(2)];
  const dot = (a: number[], b: number[]) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const length = Math.sqrt(dot(x, x));
  const tolerance = 1e-12 * length * length;
  const same = Math.abs(dot(y, y) - length * length) <= tolerance && Math.abs(dot(z, z) - length * length) <= tolerance;
  const orthogonal = Math.abs(dot(x, y)) <= tolerance && Math.abs(dot(y, z)) <= tolerance && Math.abs(dot(x, z)) <= tolerance;
  return same && orthogonal ? length : 0;
}

/**
 * A texture as the tracer sees it for one item: the item's colour key, when it has one, is baked
 * in as alpha 0, so items sharing an image but not a key get copies of their own.
 */
interface TextureVariant {
  readonly image: Scene['textures'][number]['image'];
  readonly colourKey: SceneItem['colourKey'];
}

export function packScene(scene: Scene): PackedScene {
  const buffer = bufferSize(scene);
  const globals = new Float64Array(GLOBAL_COUNT);
  globals[GlobalField.Width] = scene.width;
  globals[GlobalField.Height] = scene.height;
  globals[GlobalField.BufferWidth] = buffer.width;
  globals[GlobalField.BufferHeight] = buffer.height;
  globals[GlobalField.Supersample] = scene.supersample;
  globals[GlobalField.RandomRays] = scene.randomRays;
  globals[GlobalField.Distscreen] = scene.distscreen;
  globals[GlobalField.MaxBounces] = scene.maxBounces;
  globals.set(scene.ambient, GlobalField.Ambient);
  globals.set(scene.eye.position, GlobalField.EyePosition);
  const rotation = scene.eye.worldFromCamera;
  for (let row = 0; row < 3; row++) {
    for (let col = 0; col < 3; col++) globals[GlobalField.EyeRotation + row * 3 + col] = rotation[col * 4 + row];
  }
  globals[GlobalField.Seed] = scene.seed;
  globals[GlobalField.LightCount] = scene.lights.length;
  globals[GlobalField.ItemCount] = scene.items.length;

  const lights = new Float64Array(scene.lights.length * LIGHT_STRIDE);
  scene.lights.forEach((light, i) => {
    lights.set(light.position, i * LIGHT_STRIDE);
    lights.set(light.color, i * LIGHT_STRIDE + 3);
  });

  // One texture variant per (image, colour key) pair actually used.
  const variants: TextureVariant[] = [];
  const variantOf = (item: SceneItem): number => {
    if (item.texture < 0) return -1;
    const image = scene.textures[item.texture].image;
    const key = item.colourKey;
    const found = variants.findIndex(
      (v) => v.image === image && (v.colourKey === key || (v.colourKey && key && v.colourKey.every((c, i) => c === key[i]))),
    );
    if (found >= 0) return found;
    variants.push({ image, colourKey: key });
    return variants.length - 1;
  };
  const itemVariants = scene.items.map(variantOf);

  let texelCount = 0;
  for (const v of variants) texelCount += v.image.width * v.image.height;
  const texels = new Uint8Array(texelCount * 4);
  const textureInfo = new Int32Array(variants.length * TEXTURE_STRIDE);
  const variantHasHoles: boolean[] = [];
  let offset = 0;
  variants.forEach((variant, i) => {
    const { image, colourKey } = variant;
    const count = image.width * image.height;
    texels.set(image.rgba.subarray(0, count * 4), offset * 4);
    let holes = false;
    for (let t = offset * 4; t < (offset + count) * 4; t += 4) {
      if (colourKey && texels[t] === colourKey[0] && texels[t + 1] === colourKey[1] && texels[t + 2] === colourKey[2]) {
        texels[t + 3] = 0;
      }
      if (texels[t + 3] === 0) holes = true;
    }
    variantHasHoles.push(holes);
    textureInfo[i * TEXTURE_STRIDE] = offset;
    textureInfo[i * TEXTURE_STRIDE + 1] = image.width;
    textureInfo[i * TEXTURE_STRIDE + 2] = image.height;
    offset += count;
  });

  const items = new Float64Array(scene.items.length * ITEM_STRIDE);
  scene.items.forEach((item, i) => {
    const at = i * ITEM_STRIDE;
    items[at + ItemField.Shape] = item.shape;
    writeAffineRows(items, at + ItemField.ObjectFromWorld, item.objectFromWorld);
    writeAffineRows(items, at + ItemField.WorldFromObject, item.worldFromObject);
    items[at + ItemField.Radius] = item.radius;
    items[at + ItemField.RadiusSquared] = item.radius * item.radius;
    items.set(item.color, at + ItemField.Color);
    items.set(item.color2, at + ItemField.Color2);
    items[at + ItemField.Reflect] = item.reflect;
    items[at + ItemField.Opacity] = item.opacity;
    items[at + ItemField.Brightness] = item.brightness;
    items[at + ItemField.Intensity] = item.intensity;
    let axes = 0;
    for (let axis = 0; axis < 3; axis++) {
      const min = item.limits[axis * 2];
      const max = item.limits[axis * 2 + 1];
      items[at + ItemField.Limits + axis * 2] = min;
      items[at + ItemField.Limits + axis * 2 + 1] = max;
      if (min < max) axes |= 1 << axis;
    }
    items[at + ItemField.LimitAxes] = axes;
    items[at + ItemField.CheckerSize] = item.checkerSize;
    const variant = itemVariants[i];
    items[at + ItemField.Texture] = variant;
    items[at + ItemField.TextureRepeat] = item.textureRepeat ? 1 : 0;
    items[at + ItemField.TextureScale] = item.textureScale;
    items[at + ItemField.TextureHasHoles] = variant >= 0 && variantHasHoles[variant] ? 1 : 0;
    items[at + ItemField.NoiseMode] = item.noise.mode;
    items[at + ItemField.NoiseFrequency] = item.noise.frequency;
    items[at + ItemField.NoiseOctaves] = item.noise.octaves;
    items[at + ItemField.NoisePersistence] = item.noise.persistence;
    items[at + ItemField.PortalPartner] = item.portalPartner;
    const scale = uniformScale(item.worldFromObject);
    if (item.shape === ShapeKind.Sphere && scale > 0 && axes === 0 && items[at + ItemField.TextureHasHoles] === 0) {
      items[at + ItemField.WorldSphere] = 1;
      items.set([item.worldFromObject[12], item.worldFromObject[13], item.worldFromObject[14]], at + ItemField.WorldCentre);
      items[at + ItemField.WorldRadiusSquared] = (item.radius * scale) ** 2;
    }
  });

  const bvh = buildBvh(items, scene.items.length);
  return {
    globals,
    lights,
    items,
    textureInfo,
    texels,
    bvhNodes: bvh.nodes,
    bvhItems: bvh.leafItems,
    unboundedItems: bvh.unbounded,
  };
}
