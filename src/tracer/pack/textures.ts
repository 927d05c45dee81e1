/**
 * The textures as packed: one variant per image and colour key the items use (the key baked in
 * as alpha 0), which variants have holes, their records and texels, and whether two revisions
 * use the same ones.
 */

import type { Scene, Texture } from '../../scene-lang/index.ts';
import { TEXTURE_STRIDE, TextureField } from '../layout.ts';
import type { SceneViews } from './packed-scene.ts';

/**
 * A texture as the tracer sees it for one item: the item's colour key, when it has one, is baked
 * in as alpha 0, so items sharing an image but not a key get copies of their own.
 */
interface TextureVariant {
  readonly image: Texture;
  /** The key as 0xRRGGBB, or -1 for none. */
  readonly colourKey: number;
}

/** The texture variants of a scene, each item's, and their texels' count. */
export interface TexturePlan {
  /** One variant per (image, colour key) pair actually used, in order of first use. */
  readonly variants: readonly TextureVariant[];
  /** Each item's variant, or -1. */
  readonly variantOf: Int32Array;
  readonly texelCount: number;
}

/** The texture variants the scene's items use, and each item's. */
export function planTextures(scene: Scene): TexturePlan {
  const items = scene.items;
  const variants: TextureVariant[] = [];
  const variantOf = new Int32Array(items.count).fill(-1);
  for (let i = 0; i < items.count; i++) {
    if (items.texture[i] < 0) continue;
    const image = scene.textures[items.texture[i]].image;
    const key = items.hasColourKey[i] ? (items.colourKey[i * 3] << 16) | (items.colourKey[i * 3 + 1] << 8) | items.colourKey[i * 3 + 2] : -1;
    let found = 0;
    while (found < variants.length && !(variants[found].image === image && variants[found].colourKey === key)) found++;
    if (found === variants.length) variants.push({ image, colourKey: key });
    variantOf[i] = found;
  }
  let texelCount = 0;
  for (const v of variants) texelCount += v.image.width * v.image.height;
  return { variants, variantOf, texelCount };
}

/** Whether a texture variant has a texel of alpha 0, its colour key counted as alpha 0. */
export function textureHasHoles({ image, colourKey }: TextureVariant): boolean {
  const rgba = image.rgba;
  const [r, g, b] = [(colourKey >> 16) & 255, (colourKey >> 8) & 255, colourKey & 255];
  for (let t = 0; t < image.width * image.height * 4; t += 4) {
    if (rgba[t + 3] === 0) return true;
    if (colourKey >= 0 && rgba[t] === r && rgba[t + 1] === g && rgba[t + 2] === b) return true;
  }
  return false;
}

/** Writes the texture records and texels of `plan`, each variant's colour key as alpha 0. */
export function writeTextures(views: SceneViews, plan: TexturePlan): void {
  const texels = views.texels;
  const textureRecords = views.textures;
  let firstTexel = 0;
  plan.variants.forEach(({ image, colourKey }, i) => {
    const count = image.width * image.height;
    texels.set(image.rgba.subarray(0, count * 4), firstTexel * 4);
    if (colourKey >= 0) {
      const [r, g, b] = [(colourKey >> 16) & 255, (colourKey >> 8) & 255, colourKey & 255];
      for (let t = firstTexel * 4; t < (firstTexel + count) * 4; t += 4) {
        if (texels[t] === r && texels[t + 1] === g && texels[t + 2] === b) texels[t + 3] = 0;
      }
    }
    textureRecords[i * TEXTURE_STRIDE + TextureField.FirstTexel] = firstTexel;
    textureRecords[i * TEXTURE_STRIDE + TextureField.Width] = image.width;
    textureRecords[i * TEXTURE_STRIDE + TextureField.Height] = image.height;
    firstTexel += count;
  });
}

/** Whether two revisions use the same texture variants in the same order (so their texels are the same bytes). */
export function sameVariants(a: TexturePlan, b: TexturePlan): boolean {
  return (
    a.variants.length === b.variants.length &&
    a.variants.every((variant, i) => variant.image === b.variants[i].image && variant.colourKey === b.variants[i].colourKey)
  );
}
